// Offscreen rendering, asserted on pixels. Skipped with a message only when no GL context can
// be made (no EGL or driver); in CI it runs on Mesa's llvmpipe.
#include <gtest/gtest.h>

#include <glm/common.hpp>

#include "support/gl.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

using md2test::renderer;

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

// A skin of one colour: under any shading its pixels keep that hue.
md2::RgbaImage flat_skin(uint8_t r, uint8_t g, uint8_t b) {
  md2::RgbaImage img;
  img.width = img.height = 4;
  for (int i = 0; i < 16; ++i) img.pixels.insert(img.pixels.end(), {r, g, b, 255});
  return img;
}

// Pixels whose channel c (0 red, 1 green) is above both others by 40, and their mean x.
struct Hue {
  int count = 0;
  double mean_x = 0;
};
Hue hue(const md2::RgbaImage& img, int c) {
  Hue h;
  for (uint32_t y = 0; y < img.height; ++y)
    for (uint32_t x = 0; x < img.width; ++x) {
      const auto p = at(img, x, y);
      if (p[c] > p[(c + 1) % 3] + 40 && p[c] > p[(c + 2) % 3] + 40) ++h.count, h.mean_x += x;
    }
  if (h.count > 0) h.mean_x /= h.count;
  return h;
}

md2::FloatFrame moved(md2::FloatFrame f, glm::vec3 by) {
  for (glm::vec3& p : f.positions) p += by;
  return f;
}

md2::Bounds merged(const md2::Bounds& a, const md2::Bounds& b) {
  return {glm::min(a.min, b.min), glm::max(a.max, b.max)};
}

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

// Mesa gives every caller the same surfaceless EGLDisplay: a Renderer that goes away must not
// end the display (and the contexts) of the others in the process.
TEST(Render, ARendererOutlivesAnotherOne) {
  NEED_GL();
  Scene sc;
  md2::RenderOptions o;
  o.width = o.height = 64;
  std::string why;
  auto first = md2::Renderer::create(why);
  auto second = md2::Renderer::create(why);
  ASSERT_TRUE(first && second) << why;
  first.reset();
  const md2::RgbaImage img = second->render(sc.s.model, sc.frame, sc.fit, &sc.skin, o);
  ASSERT_EQ(img.pixels.size(), 64u * 64u * 4u) << "the second renderer still draws";
  const md2::RgbaImage shared = renderer()->render(sc.s.model, sc.frame, sc.fit, &sc.skin, o);
  EXPECT_EQ(img.pixels, shared.pixels) << "and so does the suite's own";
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
  const md2::RgbaImage dead =
      renderer()->render(sc.s.model, md2::decode_frame(sc.s.model.frames[18]), all, &sc.skin, o);
  EXPECT_NE(a, dead);  // the last death frame lies on the ground
}

// The renderer remembers the cameras it fitted (an animation fits each frame to the same
// points): a fit to other points, or to the same points in another view, is fitted anew, and
// the first fit asked again draws what it drew.
TEST(Render, ARememberedCameraIsOnlyTheSameFit) {
  NEED_GL();
  Scene sc;
  md2::RenderOptions o;
  o.width = o.height = 64;
  const md2::Bounds near = sc.fit;
  const md2::Bounds far{near.min * 3.0f, near.max * 3.0f};  // the figure a third as large
  const auto drawn = [](const md2::RgbaImage& img) {
    int n = 0;
    for (uint32_t y = 0; y < img.height; ++y)
      for (uint32_t x = 0; x < img.width; ++x) n += at(img, x, y) != at(img, 0, 0);
    return n;
  };
  const md2::RgbaImage first = renderer()->render(sc.s.model, sc.frame, near, &sc.skin, o);
  const md2::RgbaImage small = renderer()->render(sc.s.model, sc.frame, far, &sc.skin, o);
  EXPECT_LT(drawn(small) * 4, drawn(first)) << drawn(small) << " " << drawn(first);
  md2::RenderOptions side = o;
  side.yaw = 90.0f;
  EXPECT_NE(renderer()->render(sc.s.model, sc.frame, near, &sc.skin, side), first);
  EXPECT_EQ(renderer()->render(sc.s.model, sc.frame, near, &sc.skin, o), first);
}

TEST(Render, ContactSheetLaysOutCellsWithNumbers) {
  md2::RgbaImage cell;
  cell.width = cell.height = 20;
  cell.pixels.assign(20 * 20 * 4, 100);
  const std::vector<md2::RgbaImage> cells(5, cell);
  const std::vector<std::string> labels = {"0", "1", "2", "3", "14"};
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
  CliResult r =
      run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--size", "64x48", "-o", (dir / "t.png").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const md2::ImageResult img = md2::decode_image(read_bytes(dir / "t.png"));
  ASSERT_TRUE(img.image.has_value());
  EXPECT_EQ(img.image->width, 64u);
  EXPECT_EQ(img.image->height, 48u);

  r = run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--clip", "run", "--sheet", "--size", "32",
               "--out-dir", (dir / "o").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const md2::ImageResult si = md2::decode_image(read_bytes(dir / "o" / "sample_sheet.png"));
  ASSERT_TRUE(si.image.has_value());
  EXPECT_EQ(si.image->width, 3u * 32u);  // 6 run frames: 3 columns, 2 rows
  EXPECT_EQ(si.image->height, 2u * 32u);

  r = run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--clip", "run", "--time", "0.25", "-o",
               (dir / "m.png").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--size", "huge"}).code, 1);
  EXPECT_EQ(run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--background", "#12"}).code, 1);
  EXPECT_EQ(
      run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--clip", "nope", "-o", (dir / "n.png").string()})
          .code,
      1);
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

// A body and its weapon: one camera fitted to both, each mesh with its own skin or grey.
TEST(Render, SeveralMeshesEachWithItsOwnSkin) {
  NEED_GL();
  Scene sc;
  const md2::RgbaImage red = flat_skin(255, 0, 0), green = flat_skin(0, 255, 0);
  const float width = sc.fit.max.y - sc.fit.min.y;
  const md2::FloatFrame right = moved(sc.frame, {0, width * 1.5f, 0});  // Quake +Y: the image's right at yaw 0
  const md2::Bounds fit = merged(sc.fit, md2::float_frame_bounds(right));
  md2::RenderOptions o;
  o.width = o.height = 128;
  o.yaw = o.pitch = 0;
  const md2::Renderer::Mesh both[] = {{&sc.s.model, &sc.frame, &red}, {&sc.s.model, &right, &green}};
  const md2::RgbaImage img = renderer()->render(both, fit, o);
  const Hue r = hue(img, 0), g = hue(img, 1);
  EXPECT_GT(r.count, 200);
  EXPECT_GT(g.count, 200);
  EXPECT_GT(g.mean_x, r.mean_x + 30) << "green drawn at its own place, right of red";

  const md2::RgbaImage first = renderer()->render(std::span(both, 1), fit, o);
  EXPECT_EQ(hue(first, 1).count, 0);
  EXPECT_EQ(hue(first, 0).count, r.count);  // same camera, same place: the red figure is unchanged

  const md2::Renderer::Mesh with_grey[] = {both[0], {&sc.s.model, &right, nullptr}};
  const md2::RgbaImage grey = renderer()->render(with_grey, fit, o);
  EXPECT_EQ(hue(grey, 0).count, r.count);
  EXPECT_EQ(hue(grey, 1).count, 0);
  int grey_right = 0;
  for (uint32_t y = 0; y < 128; ++y)
    for (uint32_t x = 64; x < 128; ++x) {
      const auto p = at(grey, x, y);
      grey_right += p[0] == p[1] && p[1] == p[2] && p != at(grey, 0, 0);
    }
  EXPECT_GT(grey_right, 200);
}

// One figure straight behind the other in an orthographic view has the same outline: with depth
// testing the near one hides the far one completely, whichever is drawn last.
TEST(Render, MeshesAreDepthTestedWhateverTheirOrder) {
  NEED_GL();
  Scene sc;
  const md2::RgbaImage red = flat_skin(255, 0, 0), green = flat_skin(0, 255, 0);
  const float depth = sc.fit.max.x - sc.fit.min.x;
  const md2::FloatFrame near = moved(sc.frame, {depth * 1.5f, 0, 0});  // Quake +X: towards the camera at yaw 0
  const md2::Bounds fit = merged(sc.fit, md2::float_frame_bounds(near));
  md2::RenderOptions o;
  o.width = o.height = 128;
  o.yaw = o.pitch = 0;
  o.ortho = true;
  const md2::Renderer::Mesh far_first[] = {{&sc.s.model, &sc.frame, &red}, {&sc.s.model, &near, &green}};
  const md2::Renderer::Mesh near_first[] = {far_first[1], far_first[0]};
  const md2::RgbaImage a = renderer()->render(far_first, fit, o);
  const md2::RgbaImage b = renderer()->render(near_first, fit, o);
  EXPECT_EQ(a, b);
  EXPECT_EQ(hue(b, 0).count, 0);
  EXPECT_GT(hue(b, 1).count, 200);
}

// The one-mesh call is the span of one: the same pixels, textured, grey and without a skin.
TEST(Render, OneMeshSpanIsTheOneMeshCall) {
  NEED_GL();
  Scene sc;
  for (const bool textured : {true, false})
    for (const md2::RgbaImage* skin :
         {static_cast<const md2::RgbaImage*>(&sc.skin), static_cast<const md2::RgbaImage*>(nullptr)}) {
      md2::RenderOptions o;
      o.width = 80;
      o.height = 64;
      o.textured = textured;
      const md2::Renderer::Mesh mesh{&sc.s.model, &sc.frame, skin};
      const md2::RgbaImage one = renderer()->render(sc.s.model, sc.frame, sc.fit, skin, o);
      EXPECT_EQ(one, renderer()->render(std::span(&mesh, 1), sc.fit, o)) << textured << (skin != nullptr);
    }
}
