// Offscreen rendering, asserted on pixels. Skipped with a message only when no GL context can
// be made (no EGL or driver); in CI it runs on Mesa's llvmpipe.
#include <gtest/gtest.h>

#include "helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

md2::Renderer* renderer() {
  static std::string why;
  static std::unique_ptr<md2::Renderer> r = md2::Renderer::create(why);
  return r.get();
}
const std::string& why_not() {
  static std::string why;
  if (!renderer()) md2::Renderer::create(why);
  return why;
}
#define NEED_GL() \
  if (!renderer()) GTEST_SKIP() << "no OpenGL context, render tests skipped: " << why_not()

std::array<uint8_t, 4> at(const md2::RgbaImage& img, uint32_t x, uint32_t y) {
  const std::size_t i = (static_cast<std::size_t>(y) * img.width + x) * 4;
  return {img.pixels[i], img.pixels[i + 1], img.pixels[i + 2], img.pixels[i + 3]};
}

struct Scene {
  md2::Sample s = md2::make_sample();
  md2::RgbaImage skin = md2::to_rgba(s.skin);
  md2::FloatFrame frame = md2::decode_frame(s.model.frames[0]);
  md2::Bounds fit = md2::frame_bounds(s.model.frames[0]);
};

}  // namespace

TEST(Render, FrontViewShowsTheTexturedFigureOnTheBackground) {
  NEED_GL();
  Scene sc;
  md2::RenderOptions o;
  o.width = o.height = 128;
  o.yaw = 0;
  o.pitch = 0;
  o.background = {0, 1, 0, 1};  // pure green: the sample's skin has none
  const md2::RgbaImage img = renderer()->render(sc.s.model, sc.frame, sc.fit, &sc.skin, o);
  ASSERT_EQ(img.width, 128u);
  ASSERT_EQ(img.pixels.size(), 128u * 128u * 4u);
  EXPECT_EQ(at(img, 0, 0), (std::array<uint8_t, 4>{0, 255, 0, 255}));
  EXPECT_EQ(at(img, 127, 127), (std::array<uint8_t, 4>{0, 255, 0, 255}));
  // The torso (blue skin tile) is at the centre; the head (plate colour) above it.
  const auto torso = at(img, 64, 64);
  EXPECT_GT(torso[2], torso[0] + 60) << "blue torso expected";
  int blue = 0, plate = 0, covered = 0;
  for (uint32_t y = 0; y < 128; ++y)
    for (uint32_t x = 0; x < 128; ++x) {
      const auto p = at(img, x, y);
      if (p[0] == 0 && p[1] == 255 && p[2] == 0) continue;
      ++covered;
      blue += p[2] > p[0] + 60;
      plate += y < 40 && p[0] > p[2] + 40;  // the head: warm plate, above the torso
    }
  EXPECT_GT(covered, 128 * 128 / 10);  // fitted: the figure fills a good part of the view
  EXPECT_LT(covered, 128 * 128 * 3 / 4);
  EXPECT_GT(blue, 200);
  EXPECT_GT(plate, 50);
}

TEST(Render, TransparentBackgroundAndUntexturedGrey) {
  NEED_GL();
  Scene sc;
  md2::RenderOptions o;
  o.width = o.height = 96;
  o.background = {0, 0, 0, 0};
  o.textured = false;
  const md2::RgbaImage img = renderer()->render(sc.s.model, sc.frame, sc.fit, &sc.skin, o);
  EXPECT_EQ(at(img, 0, 0)[3], 0);
  const auto centre = at(img, 48, 48);
  EXPECT_EQ(centre[3], 255);
  EXPECT_EQ(centre[0], centre[1]);  // grey: r = g = b
  EXPECT_EQ(centre[1], centre[2]);
}

TEST(Render, IsDeterministicAndFollowsTheFrame) {
  NEED_GL();
  Scene sc;
  md2::RenderOptions o;
  o.width = o.height = 64;
  const md2::Bounds all = md2::model_bounds(sc.s.model);
  const md2::RgbaImage a = renderer()->render(sc.s.model, sc.frame, all, &sc.skin, o);
  const md2::RgbaImage b = renderer()->render(sc.s.model, sc.frame, all, &sc.skin, o);
  EXPECT_EQ(a, b);
  const md2::RgbaImage dead = renderer()->render(sc.s.model, md2::decode_frame(sc.s.model.frames[18]), all, &sc.skin, o);
  EXPECT_NE(a, dead);  // the last death frame lies on the ground
}

TEST(Render, ContactSheetLaysOutCellsWithNumbers) {
  md2::RgbaImage cell;
  cell.width = cell.height = 20;
  cell.pixels.assign(20 * 20 * 4, 100);
  const std::vector<md2::RgbaImage> cells(5, cell);
  const std::vector<uint32_t> labels = {0, 1, 2, 3, 14};
  const md2::RgbaImage sheet = md2::contact_sheet(cells, 3, labels, {0, 0, 0, 255});
  EXPECT_EQ(sheet.width, 60u);
  EXPECT_EQ(sheet.height, 40u);
  EXPECT_EQ(at(sheet, 50, 30), (std::array<uint8_t, 4>{0, 0, 0, 255}));  // the empty sixth cell
  EXPECT_EQ(at(sheet, 15, 15)[0], 100);
  int white = 0;  // the label "14" in the fifth cell (x 20..39, y 20..39)
  for (uint32_t y = 20; y < 36; ++y)
    for (uint32_t x = 20; x < 40; ++x) white += at(sheet, x, y)[0] == 255;
  EXPECT_GT(white, 20);
}

TEST(RenderCli, ThumbnailSheetAndFailureCodes) {
  NEED_GL();
  const auto dir = temp_dir();
  write_sample(dir);
  CliResult r = run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--size", "64x48", "-o", (dir / "t.png").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const md2::ImageResult img = md2::decode_image(read_bytes(dir / "t.png"));
  ASSERT_TRUE(img.image.has_value());
  EXPECT_EQ(img.image->width, 64u);
  EXPECT_EQ(img.image->height, 48u);

  r = run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--clip", "run", "--sheet", "--size", "32", "--out-dir",
               (dir / "o").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const md2::ImageResult si = md2::decode_image(read_bytes(dir / "o" / "sample_sheet.png"));
  ASSERT_TRUE(si.image.has_value());
  EXPECT_EQ(si.image->width, 3u * 32u);  // 6 run frames: 3 columns, 2 rows
  EXPECT_EQ(si.image->height, 2u * 32u);

  r = run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--clip", "run", "--time", "0.25", "-o", (dir / "m.png").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--size", "huge"}).code, 1);
  EXPECT_EQ(run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--background", "#12"}).code, 1);
  EXPECT_EQ(run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--clip", "nope", "-o", (dir / "n.png").string()}).code, 1);
  EXPECT_FALSE(fs::exists(dir / "n.png"));
}

// A batch of thumbnails on two worker threads sharing one GL context gives the same PNGs as one
// thread: draws are serialised and each binds the context.
TEST(RenderCli, ThreadsShareOneContextAndChangeNoPixel) {
  NEED_GL();
  const auto dir = temp_dir();
  fs::create_directories(dir / "in");
  for (int i = 0; i < 6; ++i) {
    md2::Sample s = md2::make_sample();
    for (md2::Frame& f : s.model.frames) f.translate[1] += static_cast<float>(i);  // each a little different
    write_bytes(dir / "in" / ("m" + std::to_string(i) + ".md2"), md2::encode(s.model));
    write_bytes(dir / "in" / ("m" + std::to_string(i) + ".pcx"), md2::encode_pcx(s.skin));
  }
  for (const char* jobs : {"1", "2"}) {
    const CliResult r = run_cli({"render-thumbnail", (dir / "in").string(), "-j", jobs, "--size", "64", "--out-dir",
                                 (dir / (std::string("j") + jobs)).string()});
    ASSERT_EQ(r.code, 0) << r.err;
  }
  for (int i = 0; i < 6; ++i) {
    const std::string f = "m" + std::to_string(i) + ".png";
    const Bytes one = read_bytes(dir / "j1" / f);
    ASSERT_FALSE(one.empty()) << f;
    EXPECT_EQ(one, read_bytes(dir / "j2" / f)) << f;
  }
}
