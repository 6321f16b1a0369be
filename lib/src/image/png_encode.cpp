// PNG encode with libpng's simplified API, in the smallest of three layouts that is exact: an
// 8-bit palette (with tRNS when some colour is not opaque) for images of at most 256 distinct
// RGBA colours, which every PCX skin is; else RGB when every pixel is opaque; else RGBA. A
// palette skin is a quarter of the RGBA bytes before compression, which is both the smaller
// file and the faster deflate. Data textures ask for RGBA as it is.
// A palette image is deflated at libpng's fast setting (zlib level 3; palette rows are never
// filtered): over the corpus's 53 palette skins it is 2.0x faster than the default level 6 for
// 5.7% more bytes (0.1% of a float convert's output), and every convert encodes its skin.
#include <png.h>

#include <cstring>
#include <memory>
#include <unordered_map>

#include "md2/image.hpp"

namespace md2 {
namespace {

uint32_t rgba_at(const RgbaImage& img, std::size_t i) {
  uint32_t c;
  std::memcpy(&c, img.pixels.data() + 4 * i, 4);
  return c;
}

// The image's colours (RGBA bytes, in first-seen order) and each pixel's index; false with more
// than 256 colours.
bool palette_of(const RgbaImage& img, std::vector<uint8_t>& colormap, std::vector<uint8_t>& indices) {
  const std::size_t n = std::size_t{img.width} * img.height;
  std::unordered_map<uint32_t, uint8_t> index;
  index.reserve(512);
  indices.resize(n);
  uint32_t last = 0;
  uint8_t last_index = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const uint32_t c = rgba_at(img, i);
    if (i > 0 && c == last) {  // runs of one colour are the common case in skins
      indices[i] = last_index;
      continue;
    }
    auto [it, added] = index.try_emplace(c, static_cast<uint8_t>(index.size() & 0xFF));
    if (added && index.size() > 256) return false;
    if (added) colormap.insert(colormap.end(), img.pixels.data() + 4 * i, img.pixels.data() + 4 * i + 4);
    indices[i] = it->second;
    last = c;
    last_index = it->second;
  }
  return true;
}

bool opaque(const RgbaImage& img) {
  for (std::size_t i = 3; i < img.pixels.size(); i += 4)
    if (img.pixels[i] != 255) return false;
  return true;
}

// Into a buffer of libpng's bound, uninitialised (pages the encoder does not reach are never
// touched), then copied at its real size.
std::vector<std::byte> write(png_image& image, const void* pixels, const void* colormap) {
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(image);
  const auto buffer = std::make_unique_for_overwrite<std::byte[]>(size);
  if (!png_image_write_to_memory(&image, buffer.get(), &size, 0, pixels, 0, colormap)) return {};
  return {buffer.get(), buffer.get() + size};
}

}  // namespace

std::vector<std::byte> encode_png(const RgbaImage& img, PngLayout layout) {
  if (img.width == 0 || img.height == 0 || img.pixels.size() != std::size_t{img.width} * img.height * 4) return {};
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = img.width;
  image.height = img.height;
  std::vector<uint8_t> colormap, indices;
  if (layout == PngLayout::smallest && palette_of(img, colormap, indices)) {
    image.format = PNG_FORMAT_RGBA_COLORMAP;
    image.flags = PNG_IMAGE_FLAG_FAST;
    image.colormap_entries = static_cast<png_uint_32>(colormap.size() / 4);
    return write(image, indices.data(), colormap.data());
  }
  if (layout == PngLayout::smallest && opaque(img)) {
    std::vector<uint8_t> rgb(std::size_t{img.width} * img.height * 3);
    for (std::size_t i = 0, n = rgb.size() / 3; i < n; ++i) std::memcpy(&rgb[3 * i], &img.pixels[4 * i], 3);
    image.format = PNG_FORMAT_RGB;
    return write(image, rgb.data(), nullptr);
  }
  image.format = PNG_FORMAT_RGBA;
  return write(image, img.pixels.data(), nullptr);
}

}  // namespace md2
