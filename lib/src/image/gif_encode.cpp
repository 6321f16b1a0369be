// Animated GIF (giflib, the only file that uses it): one palette for every frame, from the median
// cut of all their colours, and each pixel's index from a lookup table, so a frame costs a table
// lookup a pixel and giflib's LZW (OpenImageIO's writer quantised each frame on its own, 48 ms
// for 256x256). Each frame has its own delay; the NETSCAPE2.0 block makes it loop.
#include <gif_lib.h>

#include <cstring>

#include "md2/image.hpp"
#include "median_cut.hpp"

namespace md2 {

namespace {

int append(GifFileType* gif, const GifByteType* data, int size) {
  auto* out = static_cast<std::vector<std::byte>*>(gif->UserData);
  const auto* p = reinterpret_cast<const std::byte*>(data);
  out->insert(out->end(), p, p + size);
  return size;
}

// The frames' palette as giflib's colour map (256 entries: a GIF's table is a power of two);
// `transparent`, when any pixel is, is the last used index.
struct GifPalette {
  detail::ColourHistogram::Result cut;
  int transparent = -1;
};

GifPalette frames_palette(std::span<const RgbaImage> frames) {
  detail::ColourHistogram h;
  for (const RgbaImage& f : frames) h.add(f);
  GifPalette p;
  p.cut = h.palette(h.any_transparent() ? 255 : 256);
  if (h.any_transparent()) p.transparent = static_cast<int>(p.cut.colours.size());
  return p;
}

bool put_loop(GifFileType* gif) {
  static const GifByteType kApp[] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
  static const GifByteType kForever[] = {1, 0, 0};
  return EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_OK &&
         EGifPutExtensionBlock(gif, sizeof kApp, kApp) == GIF_OK &&
         EGifPutExtensionBlock(gif, sizeof kForever, kForever) == GIF_OK && EGifPutExtensionTrailer(gif) == GIF_OK;
}

bool put_frame(GifFileType* gif, const RgbaImage& f, uint16_t delay, const GifPalette& p,
               std::vector<GifPixelType>& row) {
  // A transparent background is cleared before the next frame; an opaque frame covers the last.
  GraphicsControlBlock gcb{p.transparent >= 0 ? DISPOSE_BACKGROUND : DISPOSE_DO_NOT, false, delay, p.transparent};
  GifByteType ext[4];
  const auto n = static_cast<int>(EGifGCBToExtension(&gcb, ext));
  if (EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, n, ext) != GIF_OK) return false;
  const int w = static_cast<int>(f.width), h = static_cast<int>(f.height);
  if (EGifPutImageDesc(gif, 0, 0, w, h, false, nullptr) != GIF_OK) return false;
  for (int y = 0; y < h; ++y) {
    const uint8_t* px = f.pixels.data() + static_cast<std::size_t>(y) * f.width * 4;
    for (int x = 0; x < w; ++x, px += 4)
      row[static_cast<std::size_t>(x)] =
          px[3] < 128 ? static_cast<GifPixelType>(p.transparent) : p.cut.index[detail::ColourHistogram::key(px)];
    if (EGifPutLine(gif, row.data(), w) != GIF_OK) return false;
  }
  return true;
}

std::vector<std::byte> failed(std::string& error, std::string why) {
  error = std::move(why);
  return {};
}

std::string gif_error(int code) {
  const char* s = GifErrorString(code);
  return std::string("GIF: ") + (s ? s : "error " + std::to_string(code));
}

}  // namespace

std::vector<std::byte> encode_gif(std::span<const RgbaImage> frames, std::span<const uint16_t> delays, bool loop,
                                  std::string& error) {
  error.clear();
  if (frames.empty() || frames.size() != delays.size())
    return failed(error, "GIF: a delay for each of one or more frames");
  const uint32_t w = frames[0].width, h = frames[0].height;
  for (const RgbaImage& f : frames)
    if (f.width != w || f.height != h || w == 0 || h == 0 || w > 65535 || h > 65535 ||
        f.pixels.size() != std::size_t{w} * h * 4)
      return failed(error, "GIF: every frame must have the first's size, 1..65535 pixels a side");
  const GifPalette p = frames_palette(frames);
  GifColorType colours[256] = {};
  for (std::size_t i = 0; i < p.cut.colours.size(); ++i)
    colours[i] = {p.cut.colours[i][0], p.cut.colours[i][1], p.cut.colours[i][2]};
  ColorMapObject* map = GifMakeMapObject(256, colours);
  std::vector<std::byte> out;
  int code = 0;
  GifFileType* gif = map ? EGifOpen(&out, append, &code) : nullptr;
  bool ok = gif != nullptr;
  if (ok) {
    EGifSetGifVersion(gif, true);
    ok = EGifPutScreenDesc(gif, static_cast<int>(w), static_cast<int>(h), 8, 0, map) == GIF_OK &&
         (!loop || put_loop(gif));
    std::vector<GifPixelType> row(w);
    for (std::size_t k = 0; ok && k < frames.size(); ++k) ok = put_frame(gif, frames[k], delays[k], p, row);
    if (!ok) code = gif->Error;
    if (EGifCloseFile(gif, &code) != GIF_OK) ok = false;
  }
  GifFreeMapObject(map);
  if (!ok) return failed(error, gif_error(code));
  return out;
}

}  // namespace md2
