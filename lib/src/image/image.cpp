// Image decode in memory (PNG encode is png_encode.cpp's). stb (Debian's libstb) covers the common formats
// without OpenImageIO's start-up cost (261 shared libraries, ~0.45 s a process).
#include <algorithm>
#include <cstring>
#include <string>

#include <stb_image.h>

#include "md2/image.hpp"

namespace md2 {

std::optional<std::array<uint32_t, 2>> image_size(std::span<const std::byte> bytes) {
  if (is_pcx(bytes)) return pcx_size(bytes);
  int w = 0, h = 0, channels = 0;
  if (bytes.empty() || bytes.size() > static_cast<std::size_t>(INT32_MAX) ||
      !stbi_info_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()), static_cast<int>(bytes.size()), &w, &h,
                             &channels) ||
      w <= 0 || h <= 0)
    return std::nullopt;
  return std::array{static_cast<uint32_t>(w), static_cast<uint32_t>(h)};
}

ImageResult decode_image(std::span<const std::byte> bytes, const Palette* fallback) {
  if (is_pcx(bytes)) return decode_pcx(bytes, fallback);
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

RgbaImage contact_sheet(std::span<const RgbaImage> cells, uint32_t columns, std::span<const std::string> labels,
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
    if (i < labels.size()) draw_label(sheet, x0 + 2, y0 + 2, labels[i]);
  }
  return sheet;
}

}  // namespace md2
