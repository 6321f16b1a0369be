// Images read back with OpenImageIO for the tests: every subimage (a GIF's frames) as RGBA, with
// each GIF frame's delay and the loop count, and a pixel distance to compare renders.
#pragma once

#include <OpenImageIO/imageio.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "md2/md2.hpp"

namespace md2test {

struct Frames {
  std::vector<md2::RgbaImage> images;
  std::vector<int> delays;  // hundredths, from each subimage's FramesPerSecond (100 / delay); -1 without
  int loop_count = -1;      // gif:LoopCount of the first subimage, -1 when absent
};

// Fewer than four channels leave alpha at 255.
inline Frames read_frames(const std::filesystem::path& p) {
  Frames f;
  auto in = OIIO::ImageInput::open(p.string());
  EXPECT_TRUE(in) << p.string() << ": " << OIIO::geterror();
  if (!in) return f;
  f.loop_count = in->spec().get_int_attribute("gif:LoopCount", -1);
  for (int s = 0; in->seek_subimage(s, 0); ++s) {
    const OIIO::ImageSpec& spec = in->spec();
    md2::RgbaImage img{static_cast<uint32_t>(spec.width), static_cast<uint32_t>(spec.height), {}};
    img.pixels.assign(std::size_t(spec.width) * spec.height * 4, 255);
    EXPECT_TRUE(in->read_image(s, 0, 0, std::min(spec.nchannels, 4), OIIO::TypeDesc::UINT8, img.pixels.data(), 4))
        << p.string();
    f.images.push_back(std::move(img));
    const OIIO::ParamValue* fps = spec.find_attribute("FramesPerSecond");
    f.delays.push_back(fps && fps->type() == OIIO::TypeRational ? static_cast<const int*>(fps->data())[1] : -1);
  }
  EXPECT_FALSE(f.images.empty()) << p.string();
  return f;
}

// Mean absolute difference of the colour channels (huge when the sizes differ).
inline double mean_diff(const md2::RgbaImage& a, const md2::RgbaImage& b) {
  if (a.pixels.size() != b.pixels.size() || a.pixels.empty()) return 1e9;
  double sum = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    if (i % 4 != 3) sum += std::abs(int(a.pixels[i]) - int(b.pixels[i]));
  return sum / static_cast<double>(a.pixels.size() / 4 * 3);
}

}  // namespace md2test
