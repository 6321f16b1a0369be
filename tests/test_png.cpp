// encode_png: exact in every layout, and the smallest one that holds the pixels (IHDR's colour
// type: 3 palette, 2 RGB, 6 RGBA), read back with stb (decode_image) independently of libpng.
#include <gtest/gtest.h>

#include <cstdint>

#include "helpers.hpp"

namespace {

// An image of `colours` distinct colours, each pixel a pseudo-random one of them; alpha 255
// unless `alpha` (then colour k has alpha k % 256).
md2::RgbaImage image_of(uint32_t colours, bool alpha, uint32_t w = 61, uint32_t h = 37) {
  md2::RgbaImage img{w, h, {}};
  uint32_t state = 12345;
  for (uint32_t i = 0; i < w * h; ++i) {
    state = state * 1103515245u + 12345u;
    const uint32_t k = i < colours ? i : (state >> 8) % colours;  // every colour at least once
    img.pixels.insert(img.pixels.end(), {static_cast<uint8_t>(k), static_cast<uint8_t>(k >> 8),
                                         static_cast<uint8_t>(k * 7), static_cast<uint8_t>(alpha ? k % 256 : 255)});
  }
  return img;
}

int colour_type(const std::vector<std::byte>& png) { return png.size() > 25 ? std::to_integer<int>(png[25]) : -1; }

void expect_exact(const md2::RgbaImage& img, const std::vector<std::byte>& png) {
  const md2::ImageResult r = md2::decode_image(png);
  ASSERT_TRUE(r.image);
  EXPECT_EQ(r.image->width, img.width);
  EXPECT_EQ(r.image->height, img.height);
  EXPECT_EQ(r.image->pixels, img.pixels);
}

}  // namespace

TEST(Png, AtMost256ColoursIsAPalettePng) {
  for (const uint32_t colours : {1u, 2u, 200u, 256u}) {
    const md2::RgbaImage img = image_of(colours, false);
    const std::vector<std::byte> png = md2::encode_png(img);
    EXPECT_EQ(colour_type(png), 3) << colours << " colours";
    expect_exact(img, png);
  }
}

TEST(Png, APaletteKeepsTranslucentColours) {
  const md2::RgbaImage img = image_of(180, true);
  const std::vector<std::byte> png = md2::encode_png(img);
  EXPECT_EQ(colour_type(png), 3);
  const std::string text(reinterpret_cast<const char*>(png.data()), png.size());
  EXPECT_NE(text.find("tRNS"), std::string::npos);
  expect_exact(img, png);
}

TEST(Png, MoreColoursAreRgbWhenOpaqueElseRgba) {
  const md2::RgbaImage opaque = image_of(257, false), translucent = image_of(300, true);
  const std::vector<std::byte> rgb = md2::encode_png(opaque), rgba = md2::encode_png(translucent);
  EXPECT_EQ(colour_type(rgb), 2);
  EXPECT_EQ(colour_type(rgba), 6);
  expect_exact(opaque, rgb);
  expect_exact(translucent, rgba);
}

// The sample's PCX skin (its own 256-colour palette): a palette PNG, a fraction of the raw RGBA.
TEST(Png, APcxSkinIsAFractionOfItsRgba) {
  const md2::RgbaImage skin = md2::to_rgba(md2::make_sample().skin);
  const std::vector<std::byte> png = md2::encode_png(skin);
  EXPECT_EQ(colour_type(png), 3);
  EXPECT_LT(png.size(), skin.pixels.size() / 8);
  expect_exact(skin, png);
}

TEST(Png, DataAskedForAsRgbaStaysRgba) {
  const md2::RgbaImage img = image_of(3, false);
  const std::vector<std::byte> png = md2::encode_png(img, md2::PngLayout::rgba);
  EXPECT_EQ(colour_type(png), 6);
  expect_exact(img, png);
}

TEST(Png, AnImageWithoutItsPixelsIsNotEncoded) {
  EXPECT_TRUE(md2::encode_png({}).empty());
  EXPECT_TRUE(md2::encode_png({4, 4, std::vector<uint8_t>(15)}).empty());
}
