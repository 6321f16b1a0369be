// encode_png: exact in every layout, and the smallest one that holds the pixels (IHDR's colour
// type: 3 palette, 2 RGB, 6 RGBA), read back with stb (decode_image) independently of libpng.
#include <gtest/gtest.h>
#include <png.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>

#include "support/helpers.hpp"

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

// Each chunk's type in order, after checking its CRC (zlib's crc32 over type and data).
std::vector<std::string> checked_chunks(const std::vector<std::byte>& png) {
  std::vector<std::string> types;
  const auto* p = reinterpret_cast<const unsigned char*>(png.data());
  auto be32 = [p](std::size_t at) {
    return uint32_t{p[at]} << 24 | uint32_t{p[at + 1]} << 16 | uint32_t{p[at + 2]} << 8 | p[at + 3];
  };
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const uint32_t length = be32(at);
    if (at + 12 + length > png.size()) return {"truncated"};
    const uLong crc = crc32(0, p + at + 4, 4 + length);
    types.emplace_back(reinterpret_cast<const char*>(p + at + 4), 4);
    if (crc != be32(at + 8 + length)) types.back() += " (bad CRC)";
    at += 12 + length;
  }
  return types;
}

// The PNG as libpng reads it (which checks every CRC and the zlib stream), as RGBA.
md2::RgbaImage read_with_libpng(const std::vector<std::byte>& png) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, png.data(), png.size())) return {};
  image.format = PNG_FORMAT_RGBA;
  md2::RgbaImage out{image.width, image.height, std::vector<uint8_t>(PNG_IMAGE_SIZE(image))};
  if (!png_image_finish_read(&image, nullptr, out.pixels.data(), 0, nullptr)) return {};
  return out;
}

}  // namespace

// The palette layout's chunks are framed by encode_png itself (its IDAT deflated by
// libdeflate): libpng, which checks what stb does not, reads them to the same pixels.
TEST(Png, APalettePngIsWhatLibpngReadsAndEveryCrcHolds) {
  md2::RgbaImage one_translucent = image_of(40, false, 7, 5);
  one_translucent.pixels[3] = 0;  // colour 0 alone: tRNS stops after it
  for (const md2::RgbaImage& img :
       {image_of(1, false, 1, 1), image_of(256, false, 333, 17), image_of(180, true), one_translucent}) {
    const std::vector<std::byte> png = md2::encode_png(img);
    ASSERT_EQ(colour_type(png), 3);
    const std::vector<std::string> chunks = checked_chunks(png);
    const bool alpha = img.pixels[3] != 255;
    std::vector<std::string> want = {"IHDR", "sRGB", "PLTE", "tRNS", "IDAT", "IEND"};
    if (!alpha) want.erase(want.begin() + 3);
    EXPECT_EQ(chunks, want) << img.width << "x" << img.height;
    EXPECT_EQ(read_with_libpng(png), img) << img.width << "x" << img.height;
  }
  const std::vector<std::byte> png = md2::encode_png(one_translucent);
  const std::string text(reinterpret_cast<const char*>(png.data()), png.size());
  const std::size_t trns = text.find("tRNS");
  ASSERT_NE(trns, std::string::npos);
  EXPECT_EQ(std::to_integer<int>(png[trns - 1]), 1) << "tRNS holds the entries up to the last translucent one";
}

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

// A PCX skin goes to PNG from its indices: the same bytes as through its RGBA, palette entries
// of one colour merged as the RGBA's colours are.
TEST(Png, AnIndexedImageIsThePngOfItsRgba) {
  md2::IndexedImage img = md2::make_sample().skin;
  EXPECT_EQ(md2::encode_palette_png(img), md2::encode_png(md2::to_rgba(img)));
  img.palette[7] = img.palette[3];  // two indices, one colour
  for (std::size_t i = 0; i < img.pixels.size(); i += 5) img.pixels[i] = static_cast<uint8_t>(i % 2 ? 7 : 3);
  EXPECT_EQ(md2::encode_palette_png(img), md2::encode_png(md2::to_rgba(img)));
  const md2::IndexedImage odd{3, 1, {200, 7, 3}, img.palette};
  EXPECT_EQ(md2::encode_palette_png(odd), md2::encode_png(md2::to_rgba(odd)));
  EXPECT_TRUE(md2::encode_palette_png(md2::IndexedImage{3, 2, {1, 2}, img.palette}).empty())
      << "pixels not width * height";
}

// decode_pcx is decode_pcx_indexed then to_rgba, findings included.
TEST(Png, APcxDecodedAsIndicesIsThePcxDecoded) {
  const std::vector<std::byte> pcx = md2::encode_pcx(md2::make_sample().skin);
  const md2::IndexedResult indexed = md2::decode_pcx_indexed(pcx);
  const md2::ImageResult rgba = md2::decode_pcx(pcx);
  ASSERT_TRUE(indexed.image && rgba.image);
  EXPECT_EQ(md2::to_rgba(*indexed.image), *rgba.image);
  EXPECT_EQ(*indexed.image, md2::make_sample().skin);
  const std::vector<std::byte> cut(pcx.begin(), pcx.end() - 769);  // no palette
  const md2::IndexedResult none = md2::decode_pcx_indexed(cut);
  ASSERT_TRUE(none.error);
  EXPECT_EQ(none.error->code, md2::decode_pcx(cut).error->code);
  const md2::IndexedResult fallback = md2::decode_pcx_indexed(cut, &md2::quake2_palette());
  ASSERT_TRUE(fallback.image);
  EXPECT_TRUE(fallback.used_fallback_palette);
  EXPECT_EQ(fallback.image->palette, md2::quake2_palette());
}
