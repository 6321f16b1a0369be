// The docs' pictures are what md2tool draws today: each line of docs/images/images.txt is run
// again into a temporary folder and compared with the committed file (within a small tolerance:
// another llvmpipe may round an edge differently). `make docs` rewrites them.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "cli/doc_images.hpp"
#include "support/helpers.hpp"
#include "support/oiio_frames.hpp"

using namespace md2test;
namespace fs = std::filesystem;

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
    if (d.intermediate()) continue;  // a step's file, such as a model to draw
    if (!fs::exists(dir / d.file)) {
      EXPECT_TRUE(d.needs_corpus) << d.file << " was not drawn";
      continue;
    }
    ASSERT_TRUE(fs::exists(committed / d.file)) << "docs/images/" << d.file << " is missing: run make docs";
    const Frames now = read_frames(dir / d.file), then = read_frames(committed / d.file);
    ASSERT_EQ(now.images.size(), then.images.size()) << d.file << " is stale: run make docs";
    EXPECT_EQ(now.delays, then.delays) << d.file;
    for (std::size_t k = 0; k < now.images.size(); ++k) {
      ASSERT_EQ(now.images[k].width, then.images[k].width) << d.file << " is stale: run make docs";
      ASSERT_EQ(now.images[k].height, then.images[k].height) << d.file;
      EXPECT_LT(mean_diff(now.images[k], then.images[k]), 1.5)
          << d.file << " frame " << k << " is stale: run make docs";
    }
  }
}
