// Truecolour to palette (nearest colour, or Floyd-Steinberg), resampling, and TGA encode: the
// conversions that make a skin from a picture. The nearest colour is exact, a linear search of
// the 256 entries with the lowest index on a tie, so a palette skin decoded to RGBA comes back as
// its own indices. A cache keyed by the whole RGB value makes that cheap for skins (a few
// hundred distinct colours); a 640x480 of all-distinct colours is 307200 searches, about 0.1 s
// (skipping an entry on its red distance alone measured slower: the branch mispredicts).
// Resampling and TGA are Debian's libstb (stb_image_resize v1, stb_image_write), compiled into
// libstb.so as image.cpp's stb_image is, so no implementation is defined here.
#include <stb_image_resize.h>
#include <stb_image_write.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "md2/image.hpp"

namespace md2 {
namespace {

bool well_formed(const RgbaImage& img) {
  return img.width != 0 && img.height != 0 && img.pixels.size() == std::size_t{img.width} * img.height * 4;
}

// The nearest palette entry to an RGB colour, remembered in a direct-mapped cache of 2^16
// colours. A slot keeps the colour it answers for (bit 24 while empty), so a collision costs a
// search, never a wrong index.
class Nearest {
 public:
  explicit Nearest(const Palette& palette) : palette_(palette) {}

  uint8_t operator()(int r, int g, int b) {
    const uint32_t key = static_cast<uint32_t>(r << 16 | g << 8 | b);
    const uint32_t slot = (key * 0x9E3779B1u) >> 16;  // Fibonacci hashing: neighbouring colours spread
    if (keys_[slot] != key) {
      keys_[slot] = key;
      indices_[slot] = search(r, g, b);
    }
    return indices_[slot];
  }

 private:
  static constexpr std::size_t kSlots = std::size_t{1} << 16;

  uint8_t search(int r, int g, int b) const {
    int best = 0, best_d = INT32_MAX;
    for (int i = 0; i < 256; ++i) {
      const auto& p = palette_[static_cast<std::size_t>(i)];
      const int dr = r - p[0], dg = g - p[1], db = b - p[2];
      const int d = dr * dr + dg * dg + db * db;
      if (d < best_d) {  // strictly less: the lowest index wins a tie
        best = i;
        best_d = d;
        if (d == 0) break;
      }
    }
    return static_cast<uint8_t>(best);
  }

  const Palette& palette_;
  std::vector<uint32_t> keys_ = std::vector<uint32_t>(kSlots, 1u << 24);
  std::vector<uint8_t> indices_ = std::vector<uint8_t>(kSlots);
};

void map_nearest(const RgbaImage& img, Nearest& nearest, std::vector<uint8_t>& out) {
  for (std::size_t i = 0; i < out.size(); ++i) {
    const uint8_t* p = &img.pixels[4 * i];
    out[i] = nearest(p[0], p[1], p[2]);
  }
}

// Floyd-Steinberg in serpentine order: even rows left to right, odd rows right to left, the
// error pushed ahead 7/16 and to the row below 3/16 (behind), 5/16, 1/16 (ahead). Errors are
// kept in sixteenths in two rows, each padded by one pixel at both ends.
void map_dithered(const RgbaImage& img, const Palette& palette, Nearest& nearest, std::vector<uint8_t>& out) {
  const int w = static_cast<int>(img.width), h = static_cast<int>(img.height);
  std::vector<std::array<int, 3>> cur(static_cast<std::size_t>(w) + 2), next(cur.size());
  for (int y = 0; y < h; ++y) {
    const int dir = y % 2 == 0 ? 1 : -1;
    for (int step = 0, x = dir > 0 ? 0 : w - 1; step < w; ++step, x += dir) {
      const std::size_t i = static_cast<std::size_t>(y) * img.width + static_cast<std::size_t>(x);
      const auto at = [&](int dx) { return static_cast<std::size_t>(x + dx + 1); };
      std::array<int, 3> c{};
      for (std::size_t k = 0; k < 3; ++k) c[k] = std::clamp(img.pixels[4 * i + k] + ((cur[at(0)][k] + 8) >> 4), 0, 255);
      out[i] = nearest(c[0], c[1], c[2]);
      for (std::size_t k = 0; k < 3; ++k) {
        const int e = c[k] - palette[out[i]][k];
        cur[at(dir)][k] += 7 * e;
        next[at(-dir)][k] += 3 * e;
        next[at(0)][k] += 5 * e;
        next[at(dir)][k] += e;
      }
    }
    std::swap(cur, next);
    std::fill(next.begin(), next.end(), std::array<int, 3>{});
  }
}

void append(void* context, void* data, int size) {
  auto& out = *static_cast<std::vector<std::byte>*>(context);
  const auto* bytes = static_cast<const std::byte*>(data);
  out.insert(out.end(), bytes, bytes + size);
}

}  // namespace

IndexedImage quantize_to_palette(const RgbaImage& image, const Palette& palette, bool dither) {
  IndexedImage out;
  if (!well_formed(image)) return out;
  out.width = image.width;
  out.height = image.height;
  out.palette = palette;
  out.pixels.resize(std::size_t{image.width} * image.height);
  Nearest nearest(palette);
  if (dither)
    map_dithered(image, palette, nearest, out.pixels);
  else
    map_nearest(image, nearest, out.pixels);
  return out;
}

RgbaImage resize_image(const RgbaImage& image, uint32_t width, uint32_t height) {
  if (!well_formed(image) || width == 0 || height == 0 || width > kMaxImageSize || height > kMaxImageSize) return {};
  if (width == image.width && height == image.height) return image;
  RgbaImage out{width, height, std::vector<uint8_t>(std::size_t{width} * height * 4)};
  // Alpha is channel 3 and not premultiplied: stb weights colours by alpha, so the colour of a
  // transparent texel does not bleed into its neighbours.
  if (!stbir_resize_uint8_srgb_edgemode(image.pixels.data(), static_cast<int>(image.width),
                                        static_cast<int>(image.height), 0, out.pixels.data(), static_cast<int>(width),
                                        static_cast<int>(height), 0, 4, 3, 0, STBIR_EDGE_CLAMP))
    return {};
  return out;
}

std::vector<std::byte> encode_tga(const RgbaImage& image) {
  std::vector<std::byte> out;
  if (!well_formed(image) || image.width > 0xFFFF || image.height > 0xFFFF) return out;  // 16-bit header fields
  // stb's writer settings are process globals (in libstb): set both on every call. Unflipped,
  // stb writes the rows bottom up under a bottom-left origin, which readers show top row first.
  stbi_write_tga_with_rle = 0;
  stbi_flip_vertically_on_write(0);
  out.reserve(18 + image.pixels.size() + 26);
  if (!stbi_write_tga_to_func(append, &out, static_cast<int>(image.width), static_cast<int>(image.height), 4,
                              image.pixels.data()))
    return {};
  return out;
}

}  // namespace md2
