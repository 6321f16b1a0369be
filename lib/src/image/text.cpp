// Labels for contact sheets: numbers in a 3x5 pixel font (frame sheets), any other text (the
// variants' names) with stb_easy_font, whose glyphs are axis-aligned quads filled here.
#include <cstring>
#include <string>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

#include "md2/image.hpp"

namespace md2 {
namespace {

constexpr uint32_t kScale = 2, kPad = 2;
constexpr std::array<uint8_t, 4> kBox{0, 0, 0, 200}, kInk{255, 255, 255, 255};

// Each digit is five rows of 3 bits.
constexpr uint8_t kDigits[10][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7},
};

void fill(RgbaImage& img, uint32_t x0, uint32_t y0, uint32_t w, uint32_t h, std::array<uint8_t, 4> c) {
  for (uint32_t y = y0; y < y0 + h && y < img.height; ++y)
    for (uint32_t x = x0; x < x0 + w && x < img.width; ++x)
      std::memcpy(&img.pixels[(static_cast<std::size_t>(y) * img.width + x) * 4], c.data(), 4);
}

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (const char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

void digits_label(RgbaImage& img, uint32_t x0, uint32_t y0, std::string_view text) {
  const uint32_t w = static_cast<uint32_t>(text.size()) * 4 * kScale + kPad * 2 - kScale, h = 5 * kScale + kPad * 2;
  fill(img, x0, y0, w, h, kBox);
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto& glyph = kDigits[text[i] - '0'];
    for (uint32_t row = 0; row < 5; ++row)
      for (uint32_t col = 0; col < 3; ++col)
        if (glyph[row] & (4u >> col))
          fill(img, x0 + kPad + static_cast<uint32_t>(i) * 4 * kScale + col * kScale, y0 + kPad + row * kScale, kScale,
               kScale, kInk);
  }
}

// stb_easy_font's quads: four vertices of x, y, z (floats) and a colour, 16 bytes each.
struct EasyVertex {
  float x, y, z;
  unsigned char color[4];
};

void text_label(RgbaImage& img, uint32_t x0, uint32_t y0, std::string_view text) {
  std::string s(text.substr(0, kMaxLabel));
  for (char& c : s)
    if (c < 32 || c > 126) c = '?';                       // the font's range
  std::vector<EasyVertex> quads(4 * 8 * (s.size() + 1));  // at most ~8 quads a glyph
  const int n = stb_easy_font_print(0, 0, s.data(), nullptr, quads.data(), static_cast<int>(quads.size() * 16));
  const auto w = static_cast<uint32_t>(stb_easy_font_width(s.data())), h = 7u;  // the font's cap height
  fill(img, x0, y0, w * kScale + kPad * 2, h * kScale + kPad * 2, kBox);
  for (int q = 0; q < n; ++q) {
    const EasyVertex& a = quads[4 * static_cast<std::size_t>(q)];
    const EasyVertex& c = quads[4 * static_cast<std::size_t>(q) + 2];
    const auto qx = static_cast<uint32_t>(a.x), qy = static_cast<uint32_t>(a.y);
    const auto qw = static_cast<uint32_t>(c.x - a.x), qh = static_cast<uint32_t>(c.y - a.y);
    fill(img, x0 + kPad + qx * kScale, y0 + kPad + qy * kScale, qw * kScale, qh * kScale, kInk);
  }
}

}  // namespace

void draw_label(RgbaImage& img, uint32_t x0, uint32_t y0, std::string_view text) {
  if (all_digits(text))
    digits_label(img, x0, y0, text);
  else
    text_label(img, x0, y0, text);
}

}  // namespace md2
