// md2tool library, image part: skins of any format decoded (stb_image), PNG (libpng) and TGA
// encoded, animated GIF (giflib), truecolour quantised to a palette, resized, contact sheets.
// Builds on the core.
#pragma once

#include "md2/core.hpp"

namespace md2 {

// ---------------------------------------------------------------------------------------------
// Images (stb_image, libpng): decoding skins of any format, PNG/TGA encoding, palettes, resizing.
// PCX by its header, else PNG, TGA, JPEG, BMP (stb_image).
ImageResult decode_image(std::span<const std::byte> bytes, const Palette* fallback = nullptr);
// Its width and height from its header alone (pcx_size, or stb's), nothing decoded: what
// decode_image would allocate. Nothing when the header cannot say.
std::optional<std::array<uint32_t, 2>> image_size(std::span<const std::byte> bytes);
// PNG (libpng), exact. smallest: the smallest layout that holds the pixels, an 8-bit palette for
// at most 256 distinct RGBA colours (every PCX skin), else RGB when opaque, else RGBA (for
// pictures). rgba: always 8-bit RGBA (for data, such as a VAT, that loaders must not re-lay).
// Empty when the image is empty or its pixels are not width * height * 4 bytes.
enum class PngLayout : uint8_t { smallest, rgba };
std::vector<std::byte> encode_png(const RgbaImage& image, PngLayout layout = PngLayout::smallest);
// An indexed image (a PCX as decode_pcx_indexed reads it) as the palette PNG that
// encode_png(to_rgba(image)) writes, byte for byte, without the RGBA in between. Empty when the
// image is empty or its pixels are not width * height.
std::vector<std::byte> encode_palette_png(const IndexedImage& image);
// Truecolour to a palette: each pixel the nearest palette colour (squared RGB distance, the
// lowest index on a tie; alpha ignored), or with dither Floyd-Steinberg error diffusion in
// serpentine order. The image's palette is `palette`.
IndexedImage quantize_to_palette(const RgbaImage& image, const Palette& palette, bool dither);
// Resampled to width x height (stb_image_resize, sRGB-aware, clamped edges); the same image when
// the size is unchanged; empty when either side is 0 or over kMaxImageSize.
RgbaImage resize_image(const RgbaImage& image, uint32_t width, uint32_t height);
// Uncompressed 32-bit TGA, top row first (stb_image_write); empty for an empty image.
std::vector<std::byte> encode_tga(const RgbaImage& image);

// An animated GIF (giflib): one palette for all the frames (the median cut of their colours),
// each frame delays[k] hundredths of a second, looping forever or (loop false) playing once.
// Pixels with alpha under 128 are transparent. Empty, with `error` set, when there is no frame,
// a delay is missing, or a frame's size is not the first's.
std::vector<std::byte> encode_gif(std::span<const RgbaImage> frames, std::span<const uint16_t> delays, bool loop,
                                  std::string& error);

// One skin from every material of an imported mesh (glTF's, ImportedMesh::materials): each
// textured material's used region of its texture (repeated where its texcoords tile past 0..1)
// times its baseColorFactor (in linear light), each flat colour a swatch of `swatch` texels,
// COLOR_0 baked in (rasterised over a texture; a triangle of an untextured part gets the mean
// of its corners as its swatch, its vertices split where their triangles differ). Each island
// gets texels in proportion to its material's share of the surface (never more than its
// texture has), `gutter` texels of its repeated edge around it, and stb_rect_pack places them in
// a power-of-two square of at most max_side (its height cut to what is used). The texcoords are
// remapped, mesh.image becomes the atlas (PNG) and the materials are cleared. Nothing changes,
// and nothing is returned, for one texture with a white factor and no vertex colours (it is the
// skin as it is); else IMPORT_ATLAS, a note: how many materials, the size, the density.
struct AtlasOptions {
  uint32_t max_side = 2048;
  uint32_t gutter = 4;
  uint32_t swatch = 4;
  uint32_t max_region = 4096;               // a texture region's largest side in source texels (tiling stops there)
  uint64_t max_texels = uint64_t{1} << 26;  // the textures decoded, in all (256 MB of RGBA); one past it is left out
};
std::vector<Diagnostic> atlas_materials(ImportedMesh& mesh, const AtlasOptions& options = {});

// Cells laid out in rows of `columns`, each labelled in its top-left corner: a frame's number,
// a variant's name (the first kMaxLabel characters; outside printable ASCII shown as '?').
RgbaImage contact_sheet(std::span<const RgbaImage> cells, uint32_t columns, std::span<const std::string> labels,
                        std::array<uint8_t, 4> background);
inline constexpr std::size_t kMaxLabel = 32;
// White text on a dark box with its top-left corner at x0, y0 (clipped to the image): digits in
// a 3x5 pixel font, other text in stb_easy_font's, both at twice their size. text.cpp.
void draw_label(RgbaImage& img, uint32_t x0, uint32_t y0, std::string_view text);

}  // namespace md2
