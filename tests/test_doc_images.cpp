// The docs' pictures are what md2tool draws today: each line of docs/images/images.txt is run
// again into a temporary folder and compared with the committed file (within a small tolerance:
// another llvmpipe may round an edge differently). `make docs` rewrites them.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <sstream>

#include "doc_images.hpp"
#include "helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

struct Picture {
  std::vector<md2::RgbaImage> frames;
  std::vector<int> delays;  // a GIF frame's hundredths (FramesPerSecond is 100 / delay), else 0
};

Picture read_picture(const fs::path& p) {
  Picture pic;
  auto in = OIIO::ImageInput::open(p.string());
  EXPECT_TRUE(in) << p.string() << ": " << OIIO::geterror();
  if (!in) return pic;
  for (int s = 0; in->seek_subimage(s, 0); ++s) {
    const OIIO::ImageSpec& spec = in->spec();
    md2::RgbaImage img{static_cast<uint32_t>(spec.width), static_cast<uint32_t>(spec.height), {}};
    img.pixels.assign(std::size_t(spec.width) * spec.height * 4, 255);
    EXPECT_TRUE(in->read_image(s, 0, 0, std::min(spec.nchannels, 4), OIIO::TypeDesc::UINT8, img.pixels.data(), 4)) << p.string();
    pic.frames.push_back(std::move(img));
    const OIIO::ParamValue* fps = spec.find_attribute("FramesPerSecond");
    pic.delays.push_back(fps && fps->type() == OIIO::TypeRational ? static_cast<const int*>(fps->data())[1] : 0);
  }
  EXPECT_FALSE(pic.frames.empty()) << p.string();
  return pic;
}

double mean_diff(const md2::RgbaImage& a, const md2::RgbaImage& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) sum += std::abs(int(a.pixels[i]) - int(b.pixels[i]));
  return sum / static_cast<double>(a.pixels.size());
}

}  // namespace

TEST(DocImages, AreWhatMd2toolDrawsToday) {
  std::string why;
  if (!md2::Renderer::create(why)) GTEST_SKIP() << "no OpenGL context: " << why;
  const fs::path src = MD2_SOURCE_DIR, committed = src / "docs" / "images";
  const auto list = md2tool::parse_doc_images(read_text(committed / "images.txt"));
  ASSERT_GE(list.size(), 3u);
  const fs::path dir = temp_dir();
  std::ostringstream log;
  ASSERT_EQ(md2tool::make_doc_images(list, dir, MD2_CORPUS_DIR, log), 0) << log.str();
  for (const md2tool::DocImage& d : list) {
    if (!fs::exists(dir / d.file)) {
      EXPECT_TRUE(d.needs_corpus) << d.file << " was not drawn";
      continue;
    }
    ASSERT_TRUE(fs::exists(committed / d.file)) << "docs/images/" << d.file << " is missing: run make docs";
    const Picture now = read_picture(dir / d.file), then = read_picture(committed / d.file);
    ASSERT_EQ(now.frames.size(), then.frames.size()) << d.file << " is stale: run make docs";
    EXPECT_EQ(now.delays, then.delays) << d.file;
    for (std::size_t k = 0; k < now.frames.size(); ++k) {
      ASSERT_EQ(now.frames[k].width, then.frames[k].width) << d.file << " is stale: run make docs";
      ASSERT_EQ(now.frames[k].height, then.frames[k].height) << d.file;
      EXPECT_LT(mean_diff(now.frames[k], then.frames[k]), 1.5) << d.file << " frame " << k << " is stale: run make docs";
    }
  }
}
