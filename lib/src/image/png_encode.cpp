// PNG encode in the smallest of three layouts that is exact: an 8-bit palette (with tRNS when
// some colour is not opaque) for images of at most 256 distinct RGBA colours, which every PCX
// skin is; else RGB when every pixel is opaque; else RGBA. A palette skin is a quarter of the
// RGBA bytes before compression, which is both the smaller file and the faster deflate. Data
// textures ask for RGBA as it is.
// RGB and RGBA are written with libpng's simplified API. A palette image's rows are never
// filtered, and are deflated with libdeflate at level 1, its chunks (IHDR, sRGB, PLTE, tRNS,
// one IDAT, IEND) framed here as libpng frames them: over the corpus's 46 palette skins that
// is 3.1x faster than libpng's fast setting (zlib level 3) and 0.9% smaller (7.3 ms against
// 22.4 ms, 608 KB against 614 KB; docs/performance.md), and every convert encodes its skins.
#include <libdeflate.h>
#include <png.h>

#include <array>
#include <cstring>
#include <memory>

#include "md2/image.hpp"

namespace md2 {
namespace {

uint32_t rgba_at(const RgbaImage& img, std::size_t i) {
  uint32_t c;
  std::memcpy(&c, img.pixels.data() + 4 * i, 4);
  return c;
}

// The image's colours (RGBA bytes, in first-seen order) and each pixel's index, as PNG rows of
// filter type 0 (a zero byte, then the row's indices); false with more than 256 colours.
// Colours are found in a table of 512 slots (open addressing): at most 256 are ever in it.
bool palette_of(const RgbaImage& img, std::vector<uint8_t>& colormap, std::vector<uint8_t>& rows) {
  constexpr uint32_t kSlots = 512;
  std::array<uint32_t, kSlots> colour{};
  std::array<int16_t, kSlots> slot_index;
  slot_index.fill(-1);
  const std::size_t w = img.width;
  rows.resize((w + 1) * img.height);
  uint32_t last = 0;
  int last_index = -1;
  for (std::size_t y = 0; y < img.height; ++y) {
    uint8_t* row = rows.data() + y * (w + 1);
    *row++ = 0;
    for (std::size_t x = 0; x < w; ++x) {
      const uint32_t c = rgba_at(img, y * w + x);
      if (c != last || last_index < 0) {  // runs of one colour are the common case in skins
        uint32_t h = (c * 0x9E3779B1u) >> 23;
        while (slot_index[h] >= 0 && colour[h] != c) h = (h + 1) % kSlots;
        if (slot_index[h] < 0) {
          if (colormap.size() == 4 * 256) return false;
          colour[h] = c;
          slot_index[h] = static_cast<int16_t>(colormap.size() / 4);
          colormap.insert(colormap.end(), img.pixels.data() + 4 * (y * w + x), img.pixels.data() + 4 * (y * w + x) + 4);
        }
        last = c;
        last_index = slot_index[h];
      }
      row[x] = static_cast<uint8_t>(last_index);
    }
  }
  return true;
}

// An indexed image's rows and colours as palette_of finds them in its RGBA (to_rgba: opaque):
// the colours in first-seen order, indices of one colour sharing its entry. Each index is
// looked up once, on its first pixel.
void indexed_rows(const IndexedImage& img, std::vector<uint8_t>& colormap, std::vector<uint8_t>& rows) {
  std::array<int16_t, 256> entry;
  entry.fill(-1);
  const std::size_t w = img.width;
  rows.resize((w + 1) * img.height);
  for (std::size_t y = 0; y < img.height; ++y) {
    uint8_t* row = rows.data() + y * (w + 1);
    *row++ = 0;
    for (std::size_t x = 0; x < w; ++x) {
      const uint8_t i = img.pixels[y * w + x];
      if (entry[i] < 0) {
        const std::array<uint8_t, 3>& c = img.palette[i];
        std::size_t k = 0;
        while (k < colormap.size() && !(colormap[k] == c[0] && colormap[k + 1] == c[1] && colormap[k + 2] == c[2]))
          k += 4;
        if (k == colormap.size()) colormap.insert(colormap.end(), {c[0], c[1], c[2], 255});
        entry[i] = static_cast<int16_t>(k / 4);
      }
      row[x] = static_cast<uint8_t>(entry[i]);
    }
  }
}

void put_be32(std::vector<std::byte>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::byte>((v >> shift) & 0xFF));
}

// One chunk: its length, type and data, then the CRC of type and data.
void put_chunk(std::vector<std::byte>& out, const char* type, const uint8_t* data, std::size_t size) {
  put_be32(out, static_cast<uint32_t>(size));
  const std::size_t at = out.size();
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::byte>(type[i]));
  const auto* p = reinterpret_cast<const std::byte*>(data);
  if (size) out.insert(out.end(), p, p + size);
  put_be32(out, libdeflate_crc32(0, out.data() + at, 4 + size));
}

// The rows, deflated (zlib format) at libdeflate's level 1; empty when it fails.
std::vector<uint8_t> deflate_rows(const std::vector<uint8_t>& rows) {
  const std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> z(libdeflate_alloc_compressor(1),
                                                                                   libdeflate_free_compressor);
  if (!z) return {};
  std::vector<uint8_t> out(libdeflate_zlib_compress_bound(z.get(), rows.size()));
  out.resize(libdeflate_zlib_compress(z.get(), rows.data(), rows.size(), out.data(), out.size()));
  return out;
}

// IHDR, sRGB, PLTE, tRNS (up to the last colour that is not opaque), IDAT, IEND: the chunks
// libpng's simplified API writes for a palette image (8 bits an index).
std::vector<std::byte> palette_png(uint32_t width, uint32_t height, const std::vector<uint8_t>& colormap,
                                   const std::vector<uint8_t>& rows) {
  const std::vector<uint8_t> idat = deflate_rows(rows);
  if (idat.empty()) return {};
  std::vector<std::byte> out;
  out.reserve(8 + 25 + 13 + (12 + 768) + (12 + 256) + (12 + idat.size()) + 12);
  constexpr std::array<uint8_t, 8> kSignature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  for (const uint8_t b : kSignature) out.push_back(static_cast<std::byte>(b));
  std::array<uint8_t, 13> ihdr{};  // width, height, bit depth 8, colour type 3, the rest 0
  for (int i = 0; i < 4; ++i) {
    ihdr[static_cast<std::size_t>(i)] = static_cast<uint8_t>(width >> (24 - 8 * i));
    ihdr[static_cast<std::size_t>(4 + i)] = static_cast<uint8_t>(height >> (24 - 8 * i));
  }
  ihdr[8] = 8, ihdr[9] = 3;
  put_chunk(out, "IHDR", ihdr.data(), ihdr.size());
  const uint8_t perceptual = 0;
  put_chunk(out, "sRGB", &perceptual, 1);
  const std::size_t entries = colormap.size() / 4;
  std::vector<uint8_t> rgb, alpha;
  for (std::size_t i = 0; i < entries; ++i) {
    rgb.insert(rgb.end(), colormap.begin() + static_cast<std::ptrdiff_t>(4 * i),
               colormap.begin() + static_cast<std::ptrdiff_t>(4 * i + 3));
    alpha.push_back(colormap[4 * i + 3]);
  }
  put_chunk(out, "PLTE", rgb.data(), rgb.size());
  while (!alpha.empty() && alpha.back() == 255) alpha.pop_back();
  if (!alpha.empty()) put_chunk(out, "tRNS", alpha.data(), alpha.size());
  put_chunk(out, "IDAT", idat.data(), idat.size());
  put_chunk(out, "IEND", nullptr, 0);
  return out;
}

bool opaque(const RgbaImage& img) {
  for (std::size_t i = 3; i < img.pixels.size(); i += 4)
    if (img.pixels[i] != 255) return false;
  return true;
}

// Into a buffer of libpng's bound, uninitialised (pages the encoder does not reach are never
// touched), then copied at its real size.
std::vector<std::byte> write(png_image& image, const void* pixels) {
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(image);
  const auto buffer = std::make_unique_for_overwrite<std::byte[]>(size);
  if (!png_image_write_to_memory(&image, buffer.get(), &size, 0, pixels, 0, nullptr)) return {};
  return {buffer.get(), buffer.get() + size};
}

}  // namespace

std::vector<std::byte> encode_png(const RgbaImage& img, PngLayout layout) {
  if (img.width == 0 || img.height == 0 || img.pixels.size() != std::size_t{img.width} * img.height * 4) return {};
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = img.width;
  image.height = img.height;
  std::vector<uint8_t> colormap, rows;
  if (layout == PngLayout::smallest && palette_of(img, colormap, rows))
    return palette_png(img.width, img.height, colormap, rows);
  if (layout == PngLayout::smallest && opaque(img)) {
    std::vector<uint8_t> rgb(std::size_t{img.width} * img.height * 3);
    for (std::size_t i = 0, n = rgb.size() / 3; i < n; ++i) std::memcpy(&rgb[3 * i], &img.pixels[4 * i], 3);
    image.format = PNG_FORMAT_RGB;
    return write(image, rgb.data());
  }
  image.format = PNG_FORMAT_RGBA;
  return write(image, img.pixels.data());
}

std::vector<std::byte> encode_palette_png(const IndexedImage& img) {
  if (img.width == 0 || img.height == 0 || img.pixels.size() != std::size_t{img.width} * img.height) return {};
  std::vector<uint8_t> colormap, rows;
  indexed_rows(img, colormap, rows);
  return palette_png(img.width, img.height, colormap, rows);
}

}  // namespace md2
