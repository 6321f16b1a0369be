// quantize_to_palette against a brute-force nearest search written here, Floyd-Steinberg by its
// statistics and by a case worked by hand; resize_image by its corners, its sRGB averaging and
// its limits; encode_tga by its header and by a round trip through stb (decode_image).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <set>

#include "support/helpers.hpp"

namespace {

using Rgb = std::array<uint8_t, 3>;

// The lowest index of the smallest squared distance, by computing every distance.
uint8_t brute_nearest(const md2::Palette& palette, Rgb c) {
  std::array<int, 256> d{};
  for (std::size_t i = 0; i < 256; ++i)
    for (std::size_t k = 0; k < 3; ++k) d[i] += (c[k] - palette[i][k]) * (c[k] - palette[i][k]);
  return static_cast<uint8_t>(std::min_element(d.begin(), d.end()) - d.begin());  // the first minimum
}

md2::RgbaImage image_of(uint32_t w, uint32_t h, const std::vector<std::array<uint8_t, 4>>& colours) {
  md2::RgbaImage img{w, h, {}};
  for (uint32_t i = 0; i < w * h; ++i)
    img.pixels.insert(img.pixels.end(), colours[i % colours.size()].begin(), colours[i % colours.size()].end());
  return img;
}

md2::RgbaImage flat(uint32_t w, uint32_t h, std::array<uint8_t, 4> c) { return image_of(w, h, {c}); }

// A palette of `fill` with some entries set.
md2::Palette palette_of(Rgb fill, std::initializer_list<std::pair<std::size_t, Rgb>> entries) {
  md2::Palette p;
  p.fill(fill);
  for (const auto& [i, c] : entries) p[i] = c;
  return p;
}

bool empty(const md2::IndexedImage& img) { return img.width == 0 && img.height == 0 && img.pixels.empty(); }
bool empty(const md2::RgbaImage& img) { return img.width == 0 && img.height == 0 && img.pixels.empty(); }

}  // namespace

TEST(ImageConvert, EveryPaletteColourMapsToItsLowestIndex) {
  const md2::Palette& pal = md2::quake2_palette();
  md2::RgbaImage img{16, 16, {}};
  for (std::size_t i = 0; i < 256; ++i)  // alpha varies and must not matter
    img.pixels.insert(img.pixels.end(), {pal[i][0], pal[i][1], pal[i][2], static_cast<uint8_t>(255 - i)});
  const md2::IndexedImage out = md2::quantize_to_palette(img, pal, false);
  ASSERT_EQ(out.width, 16u);
  ASSERT_EQ(out.height, 16u);
  ASSERT_EQ(out.pixels.size(), 256u);
  EXPECT_EQ(out.palette, pal);
  for (std::size_t i = 0; i < 256; ++i) {
    std::size_t lowest = 0;
    while (pal[lowest] != pal[i]) ++lowest;
    EXPECT_EQ(out.pixels[i], lowest) << "palette entry " << i;
  }
}

// A palette skin decoded to RGBA comes back as its own indices (the lowest one for a colour the
// palette holds twice).
TEST(ImageConvert, APaletteSkinComesBackAsItsIndices) {
  const md2::IndexedImage skin = md2::make_sample().skin;
  const md2::IndexedImage out = md2::quantize_to_palette(md2::to_rgba(skin), skin.palette, false);
  ASSERT_EQ(out.pixels.size(), skin.pixels.size());
  EXPECT_EQ(out.width, skin.width);
  for (std::size_t i = 0; i < skin.pixels.size(); ++i) {
    std::size_t lowest = 0;
    while (skin.palette[lowest] != skin.palette[skin.pixels[i]]) ++lowest;
    ASSERT_EQ(out.pixels[i], lowest) << "pixel " << i;
  }
}

TEST(ImageConvert, OffPaletteColoursGoToTheNearest) {
  const md2::Palette& pal = md2::quake2_palette();
  std::vector<std::array<uint8_t, 4>> colours;
  uint32_t state = 777;
  for (int i = 0; i < 4096; ++i) {
    state = state * 1103515245u + 12345u;
    colours.push_back(
        {static_cast<uint8_t>(state >> 8), static_cast<uint8_t>(state >> 16), static_cast<uint8_t>(state >> 24), 255});
  }
  const md2::IndexedImage out = md2::quantize_to_palette(image_of(64, 64, colours), pal, false);
  ASSERT_EQ(out.pixels.size(), colours.size());
  for (std::size_t i = 0; i < colours.size(); ++i)
    ASSERT_EQ(out.pixels[i], brute_nearest(pal, {colours[i][0], colours[i][1], colours[i][2]})) << "pixel " << i;
}

TEST(ImageConvert, TiesGoToTheLowestIndex) {
  const md2::Palette pal =
      palette_of({255, 255, 255}, {{9, {30, 0, 0}}, {5, {10, 0, 0}}, {7, {90, 90, 90}}, {3, {90, 90, 90}}});
  const md2::IndexedImage out =
      md2::quantize_to_palette(image_of(2, 1, {{20, 0, 0, 255}, {90, 90, 90, 255}}), pal, false);
  EXPECT_EQ(out.pixels, (std::vector<uint8_t>{5, 3}));
}

// 140 lies between palette greys 100 and 200, nearer 100: one index without dither; with it, a
// mix of the two whose mean is the source.
TEST(ImageConvert, DitherMixesTheNeighboursToTheSourceColour) {
  const md2::Palette pal = palette_of({0, 0, 0}, {{1, {100, 100, 100}}, {2, {200, 200, 200}}});
  const md2::RgbaImage img = flat(64, 64, {140, 140, 140, 255});
  const md2::IndexedImage plain = md2::quantize_to_palette(img, pal, false);
  EXPECT_EQ(plain.pixels, std::vector<uint8_t>(64 * 64, 1));
  const md2::IndexedImage dithered = md2::quantize_to_palette(img, pal, true);
  ASSERT_EQ(dithered.pixels.size(), 64u * 64);
  EXPECT_EQ(std::set<uint8_t>(dithered.pixels.begin(), dithered.pixels.end()), (std::set<uint8_t>{1, 2}));
  double sum = 0;
  for (const uint8_t i : dithered.pixels) sum += pal[i][0];
  EXPECT_NEAR(sum / static_cast<double>(dithered.pixels.size()), 140.0, 1.0);
}

TEST(ImageConvert, DitherOfAPaletteColourHasNoError) {
  const md2::Palette& pal = md2::quake2_palette();
  const md2::IndexedImage out =
      md2::quantize_to_palette(flat(40, 30, {pal[77][0], pal[77][1], pal[77][2], 0}), pal, true);
  EXPECT_EQ(out.pixels, std::vector<uint8_t>(40 * 30, brute_nearest(pal, pal[77])));
}

// Worked by hand for grey 68 over black (0) and white (1): row 0 left to right gives 0 0 and
// leaves 634/16 below x0, 558/16 below x1. Row 1 right to left: x1 is 68 + 35 -> black, pushing
// 7/16 of 103 onto x0, which becomes 68 + 85 -> white. In raster order it would be 0 1.
TEST(ImageConvert, DitherRunsSerpentine) {
  const md2::Palette pal = palette_of({0, 0, 0}, {{1, {255, 255, 255}}});
  const md2::IndexedImage out = md2::quantize_to_palette(flat(2, 2, {68, 68, 68, 255}), pal, true);
  EXPECT_EQ(out.pixels, (std::vector<uint8_t>{0, 0, 1, 0}));
}

TEST(ImageConvert, AnImageWithoutItsPixelsIsNotConverted) {
  const md2::Palette& pal = md2::quake2_palette();
  const md2::RgbaImage none{}, short_of_pixels{4, 4, std::vector<uint8_t>(4 * 4 * 4 - 1)};
  for (const md2::RgbaImage& img : {none, short_of_pixels}) {
    EXPECT_TRUE(empty(md2::quantize_to_palette(img, pal, false)));
    EXPECT_TRUE(empty(md2::quantize_to_palette(img, pal, true)));
    EXPECT_TRUE(empty(md2::resize_image(img, 8, 8)));
    EXPECT_TRUE(md2::encode_tga(img).empty());
  }
}

// Each corner of a 2x2 upscaled to 4x4 stays near its source, and nearer it than any other
// corner. (The upscaling filter, Catmull-Rom, overshoots at the edges: a channel of 100 next to
// one of 200 comes out at about 65.)
TEST(ImageConvert, ResizeKeepsTheCornerColours) {
  const std::vector<std::array<uint8_t, 4>> src = {
      {200, 100, 100, 255}, {100, 200, 100, 255}, {100, 100, 200, 255}, {220, 220, 220, 255}};
  const md2::RgbaImage out = md2::resize_image(image_of(2, 2, src), 4, 4);
  ASSERT_EQ(out.width, 4u);
  ASSERT_EQ(out.height, 4u);
  ASSERT_EQ(out.pixels.size(), 4u * 4 * 4);
  const std::array<std::size_t, 4> corners = {0, 3, 12, 15};
  const auto dist = [](const uint8_t* a, const std::array<uint8_t, 4>& b) {
    int d = 0;
    for (std::size_t k = 0; k < 4; ++k) d += (a[k] - b[k]) * (a[k] - b[k]);
    return d;
  };
  for (std::size_t c = 0; c < 4; ++c) {
    const uint8_t* px = &out.pixels[4 * corners[c]];
    EXPECT_EQ(px[3], 255);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(px[k], src[c][k], 40) << "corner " << c << " channel " << k;
    for (std::size_t other = 0; other < 4; ++other) {
      if (other == c) continue;
      EXPECT_LT(dist(px, src[c]), dist(px, src[other])) << "corner " << c;
    }
  }
}

TEST(ImageConvert, ResizeOfAFlatImageIsFlat) {
  const md2::RgbaImage out = md2::resize_image(flat(5, 3, {90, 160, 30, 200}), 13, 7);
  ASSERT_EQ(out.pixels.size(), 13u * 7 * 4);
  const std::array<int, 4> want = {90, 160, 30, 200};
  for (std::size_t i = 0; i < out.pixels.size(); ++i) ASSERT_NEAR(out.pixels[i], want[i % 4], 1) << "byte " << i;
}

// Black and white average to linear 0.5, sRGB 188, not the 128 of averaging the bytes.
TEST(ImageConvert, ResizeAveragesInLinearLight) {
  const md2::RgbaImage out = md2::resize_image(image_of(2, 1, {{0, 0, 0, 255}, {255, 255, 255, 255}}), 1, 1);
  ASSERT_EQ(out.pixels.size(), 4u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(out.pixels[k], 188, 2);
  EXPECT_EQ(out.pixels[3], 255);
}

TEST(ImageConvert, ResizeToTheSameSizeIsTheSameImage) {
  const md2::RgbaImage img = image_of(3, 2, {{1, 2, 3, 4}, {250, 0, 9, 255}, {7, 7, 7, 0}});
  EXPECT_EQ(md2::resize_image(img, 3, 2), img);
}

TEST(ImageConvert, ResizeToNothingOrTooLargeIsEmpty) {
  const md2::RgbaImage img = flat(2, 2, {10, 20, 30, 255});
  EXPECT_TRUE(empty(md2::resize_image(img, 0, 4)));
  EXPECT_TRUE(empty(md2::resize_image(img, 4, 0)));
  EXPECT_TRUE(empty(md2::resize_image(img, md2::kMaxImageSize + 1, 1)));
  EXPECT_TRUE(empty(md2::resize_image(img, 1, md2::kMaxImageSize + 1)));
  EXPECT_EQ(md2::resize_image(img, md2::kMaxImageSize, 1).width, md2::kMaxImageSize);
}

TEST(ImageConvert, TgaRoundTripsThroughStbExactly) {
  md2::RgbaImage img{7, 5, {}};
  for (uint32_t i = 0; i < 7 * 5; ++i)
    img.pixels.insert(img.pixels.end(),
                      {static_cast<uint8_t>(i * 7), static_cast<uint8_t>(255 - i), static_cast<uint8_t>(i * 31),
                       static_cast<uint8_t>(i * 53 % 256)});  // alpha 0, 53, 106, ...
  const std::vector<std::byte> tga = md2::encode_tga(img);
  const md2::ImageResult r = md2::decode_image(tga);
  ASSERT_TRUE(r.image) << (r.error ? r.error->args.at(0) : "");
  EXPECT_EQ(r.image->width, 7u);
  EXPECT_EQ(r.image->height, 5u);
  EXPECT_EQ(r.image->pixels, img.pixels);
}

// Header: no id, no colour map, type 2 (uncompressed truecolour), the size, 32 bits with 8 of
// alpha and a bottom-left origin, so the file's first row is the image's last, as BGRA. No RLE,
// even where it would pay.
TEST(ImageConvert, TgaIsUncompressed32Bit) {
  md2::RgbaImage img = flat(300, 2, {10, 20, 30, 40});
  std::copy_n(std::array<uint8_t, 4>{1, 2, 3, 4}.begin(), 4, img.pixels.begin() + 300 * 4);  // row 1's first pixel
  const std::vector<std::byte> tga = md2::encode_tga(img);
  ASSERT_EQ(tga.size(), 18u + 300 * 2 * 4);
  const auto at = [&](std::size_t i) { return std::to_integer<int>(tga[i]); };
  EXPECT_EQ(at(0), 0);
  EXPECT_EQ(at(1), 0);
  EXPECT_EQ(at(2), 2);
  EXPECT_EQ(at(12) | at(13) << 8, 300);
  EXPECT_EQ(at(14) | at(15) << 8, 2);
  EXPECT_EQ(at(16), 32);
  EXPECT_EQ(at(17), 8);
  EXPECT_EQ((std::array<int, 4>{at(18), at(19), at(20), at(21)}), (std::array<int, 4>{3, 2, 1, 4}));
}

// A header's size, before decoding: what decode_image gives, for PNG and PCX; nothing for a
// header that cannot say (cut short, or a PCX window decode_pcx refuses).
TEST(ImageSize, TheHeaderSaysWhatTheDecoderGives) {
  const md2::RgbaImage rgba{7, 3, std::vector<uint8_t>(7 * 3 * 4, 200)};
  const std::vector<std::byte> png = md2::encode_png(rgba);
  const md2::IndexedImage indexed{5, 9, std::vector<uint8_t>(45, 3), md2::quake2_palette()};
  std::vector<std::byte> pcx = md2::encode_pcx(indexed);
  for (const std::vector<std::byte>* b : std::array<const std::vector<std::byte>*, 2>{&png, &pcx}) {
    const auto size = md2::image_size(*b);
    const md2::ImageResult img = md2::decode_image(*b);
    ASSERT_TRUE(size && img.image);
    EXPECT_EQ((*size)[0], img.image->width);
    EXPECT_EQ((*size)[1], img.image->height);
  }
  EXPECT_FALSE(md2::image_size(std::span(png.data(), 12)).has_value());
  pcx[8] = std::byte{0}, pcx[9] = std::byte{0}, pcx[4] = std::byte{2};  // xmax below xmin
  EXPECT_FALSE(md2::image_size(pcx).has_value());
  EXPECT_FALSE(md2::pcx_size(pcx).has_value());
}
