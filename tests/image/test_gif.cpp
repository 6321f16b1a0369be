// encode_gif: an animation with one palette for all its frames, read back with OpenImageIO's GIF
// reader (an independent decoder): the frames, their delays, looping or not, transparency, and
// colours within the palette's error.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/helpers.hpp"
#include "support/oiio_frames.hpp"

namespace {

using namespace md2test;
namespace fs = std::filesystem;

// Solid `rgb`, with the top-left quarter transparent when `hole`.
md2::RgbaImage gif_frame(uint32_t w, uint32_t h, std::array<uint8_t, 3> rgb, bool hole) {
  md2::RgbaImage img{w, h, std::vector<uint8_t>(std::size_t{w} * h * 4)};
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      uint8_t* p = img.pixels.data() + (std::size_t{y} * w + x) * 4;
      p[0] = rgb[0], p[1] = rgb[1], p[2] = rgb[2], p[3] = hole && x < w / 2 && y < h / 2 ? 0 : 255;
    }
  return img;
}

Frames written(const Bytes& gif) {
  const fs::path p = temp_dir() / "a.gif";
  write_bytes(p, gif);
  return read_frames(p);
}

TEST(Gif, FramesDelaysAndLoopingReadBack) {
  const std::vector<md2::RgbaImage> frames = {gif_frame(16, 8, {200, 10, 30}, false),
                                              gif_frame(16, 8, {10, 180, 40}, false),
                                              gif_frame(16, 8, {20, 30, 250}, false)};
  const std::vector<uint16_t> delays = {3, 3, 4};
  std::string error;
  const Bytes loop = md2::encode_gif(frames, delays, true, error);
  ASSERT_TRUE(error.empty()) << error;
  const Frames f = written(loop);
  ASSERT_EQ(f.images.size(), 3u);
  EXPECT_EQ(f.delays, (std::vector<int>{3, 3, 4}));
  EXPECT_EQ(f.loop_count, 0) << "loops forever";
  // Three colours fit the palette exactly: each frame comes back as it was.
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(f.images[k].pixels, frames[k].pixels) << "frame " << k;
  const Bytes once = md2::encode_gif(frames, delays, false, error);
  EXPECT_EQ(written(once).loop_count, -1) << "no NETSCAPE2.0 block: plays once";
}

TEST(Gif, TransparentPixelsStayTransparentInEveryFrame) {
  const std::vector<md2::RgbaImage> frames = {gif_frame(8, 8, {250, 250, 0}, true), gif_frame(8, 8, {0, 0, 250}, true)};
  std::string error;
  const Frames f = written(md2::encode_gif(frames, std::vector<uint16_t>{5, 5}, true, error));
  ASSERT_EQ(f.images.size(), 2u) << error;
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(f.images[k].pixels[3], 0) << "frame " << k << ": the hole";
    const std::size_t last = f.images[k].pixels.size() - 4;
    EXPECT_EQ(f.images[k].pixels[last + 3], 255);
    EXPECT_EQ(f.images[k].pixels[last + 2], frames[k].pixels[last + 2]) << "frame " << k << ": not the last one's";
  }
}

// 4096 colours spread through a 252 x 252 x 96 block of RGB in 256 entries: cells of that volume
// are about 29 a side, whose mean distance from their centre is about 7 a channel; median cut
// must come close. A shaded model is the easy case: two hues in 256 shades each are all but exact.
TEST(Gif, ManyColoursStayCloseToTheirOwn) {
  md2::RgbaImage spread{64, 64, std::vector<uint8_t>(64 * 64 * 4)}, shaded = spread;
  for (uint32_t i = 0; i < 64 * 64; ++i) {
    uint8_t* p = spread.pixels.data() + std::size_t{i} * 4;
    p[0] = static_cast<uint8_t>((i % 64) * 4), p[1] = static_cast<uint8_t>((i / 64) * 4);
    p[2] = static_cast<uint8_t>(128 + (i % 7) * 16), p[3] = 255;
    uint8_t* q = shaded.pixels.data() + std::size_t{i} * 4;
    const auto shade = static_cast<uint8_t>(i % 256);
    const bool red = i / 2048 == 0;
    q[0] = red ? shade : shade / 4, q[1] = red ? shade / 3 : shade / 2, q[2] = red ? shade / 5 : shade, q[3] = 255;
  }
  std::string error;
  for (const auto& [img, bound] : {std::pair{&spread, 8.0}, std::pair{&shaded, 1.0}}) {
    const Frames f =
        written(md2::encode_gif(std::vector<md2::RgbaImage>{*img}, std::vector<uint16_t>{10}, true, error));
    ASSERT_EQ(f.images.size(), 1u) << error;
    EXPECT_LT(mean_diff(f.images[0], *img), bound);
    EXPECT_GT(mean_diff(f.images[0], gif_frame(64, 64, {0, 0, 0}, false)), 30.0) << "not a blank frame";
  }
}

TEST(Gif, FramesOfAnotherSizeOrAMissingDelayAreRefused) {
  std::string error;
  const std::vector<md2::RgbaImage> mixed = {gif_frame(8, 8, {1, 2, 3}, false), gif_frame(8, 4, {1, 2, 3}, false)};
  EXPECT_TRUE(md2::encode_gif(mixed, std::vector<uint16_t>{1, 1}, true, error).empty());
  EXPECT_NE(error.find("size"), std::string::npos) << error;
  EXPECT_TRUE(md2::encode_gif(std::vector<md2::RgbaImage>{mixed[0]}, std::vector<uint16_t>{}, true, error).empty());
  EXPECT_NE(error.find("delay"), std::string::npos) << error;
  EXPECT_TRUE(md2::encode_gif({}, {}, true, error).empty());
}

}  // namespace
// A model moving over a still background: the frames after the first hold only the rectangle
// that changed, its other pixels left as the frame before drew them, and a decoder that
// composites (OpenImageIO's) gets every frame back exactly.
TEST(Gif, OpaqueFramesAfterTheFirstHoldOnlyWhatChanged) {
  std::vector<md2::RgbaImage> frames;
  for (uint32_t k = 0; k < 6; ++k) {
    md2::RgbaImage f = gif_frame(64, 64, {40, 60, 80}, false);
    for (uint32_t y = 20; y < 28; ++y)
      for (uint32_t x = 4 + 8 * k; x < 12 + 8 * k; ++x) {
        uint8_t* p = f.pixels.data() + (std::size_t{y} * 64 + x) * 4;
        p[0] = 250, p[1] = 200, p[2] = 10;
      }
    frames.push_back(std::move(f));
  }
  std::string error;
  const Bytes gif = md2::encode_gif(frames, std::vector<uint16_t>(6, 4), true, error);
  ASSERT_TRUE(error.empty()) << error;
  const Frames f = written(gif);
  ASSERT_EQ(f.images.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(f.images[k].pixels, frames[k].pixels) << "frame " << k;
  const Bytes one = md2::encode_gif(std::span(frames.data(), 1), std::vector<uint16_t>{4}, true, error);
  EXPECT_LT(gif.size(), one.size() * 3) << "five more frames cost less than two whole ones";
}
