// Image decode in memory (PNG encode is png_encode.cpp's). stb (Debian's libstb) covers the common formats
// without OpenImageIO's start-up cost (261 shared libraries, ~0.45 s a process).
#include <algorithm>
#include <cstring>
#include <string>

#include <stb_image.h>

#include "md2/image.hpp"

namespace md2 {

ImageResult decode_image(std::span<const std::byte> bytes, const Palette* fallback) {
  if (!bytes.empty() && bytes[0] == std::byte{0x0A}) return decode_pcx(bytes, fallback);
  ImageResult res;
  const auto fail = [&](std::string why) {
    res.error = diagnostic(Code::IMAGE_UNSUPPORTED, 0, {std::move(why)});
    return res;
  };
  if (bytes.size() > static_cast<std::size_t>(INT32_MAX)) return fail("file too large");
  const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int len = static_cast<int>(bytes.size());
  int w = 0, h = 0, channels = 0;
  // Check the size before decoding so a hostile header cannot make stb allocate gigabytes.
  if (!stbi_info_from_memory(data, len, &w, &h, &channels)) return fail(stbi_failure_reason());
  if (w <= 0 || h <= 0 || static_cast<uint32_t>(w) > kMaxImageSize || static_cast<uint32_t>(h) > kMaxImageSize)
    return fail("size " + std::to_string(w) + "x" + std::to_string(h) + " is outside 1..16384");
  stbi_uc* pixels = stbi_load_from_memory(data, len, &w, &h, &channels, 4);
  if (!pixels) return fail(stbi_failure_reason());
  RgbaImage img;
  img.width = static_cast<uint32_t>(w);
  img.height = static_cast<uint32_t>(h);
  img.pixels.assign(pixels, pixels + static_cast<std::size_t>(w) * h * 4);
  stbi_image_free(pixels);
  res.image = std::move(img);
  return res;
}

}  // namespace md2

namespace md2 {
namespace {

// A 3x5 pixel font for frame numbers on contact sheets: each digit is five rows of 3 bits.
constexpr uint8_t kDigits[10][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7},
};

void put(RgbaImage& img, uint32_t x, uint32_t y, std::array<uint8_t, 4> c) {
  if (x >= img.width || y >= img.height) return;
  std::memcpy(&img.pixels[(static_cast<std::size_t>(y) * img.width + x) * 4], c.data(), 4);
}

void label(RgbaImage& img, uint32_t x0, uint32_t y0, uint32_t number) {
  const std::string text = std::to_string(number);
  constexpr uint32_t kScale = 2, kPad = 2;
  const uint32_t w = static_cast<uint32_t>(text.size()) * 4 * kScale + kPad * 2 - kScale, h = 5 * kScale + kPad * 2;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) put(img, x0 + x, y0 + y, {0, 0, 0, 200});
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto& glyph = kDigits[text[i] - '0'];
    for (uint32_t row = 0; row < 5; ++row)
      for (uint32_t col = 0; col < 3; ++col)
        if (glyph[row] & (4u >> col))
          for (uint32_t dy = 0; dy < kScale; ++dy)
            for (uint32_t dx = 0; dx < kScale; ++dx)
              put(img, x0 + kPad + static_cast<uint32_t>(i) * 4 * kScale + col * kScale + dx,
                  y0 + kPad + row * kScale + dy, {255, 255, 255, 255});
  }
}

}  // namespace

RgbaImage contact_sheet(std::span<const RgbaImage> cells, uint32_t columns, std::span<const uint32_t> labels,
                        std::array<uint8_t, 4> background) {
  RgbaImage sheet;
  if (cells.empty() || columns == 0) return sheet;
  const uint32_t cw = cells[0].width, ch = cells[0].height;
  const auto n = static_cast<uint32_t>(cells.size());
  const uint32_t cols = std::min(columns, n), rows = (n + cols - 1) / cols;
  sheet.width = cols * cw;
  sheet.height = rows * ch;
  sheet.pixels.resize(static_cast<std::size_t>(sheet.width) * sheet.height * 4);
  for (std::size_t i = 0; i < sheet.pixels.size(); i += 4) std::memcpy(&sheet.pixels[i], background.data(), 4);
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t x0 = (i % cols) * cw, y0 = (i / cols) * ch;
    for (uint32_t y = 0; y < ch && y < cells[i].height; ++y)
      std::memcpy(&sheet.pixels[(static_cast<std::size_t>(y0 + y) * sheet.width + x0) * 4],
                  &cells[i].pixels[static_cast<std::size_t>(y) * cells[i].width * 4], std::min(cw, cells[i].width) * 4);
    if (i < labels.size()) label(sheet, x0 + 2, y0 + 2, labels[i]);
  }
  return sheet;
}

}  // namespace md2
