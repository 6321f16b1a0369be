// OpenImageIO as the image layer: skins only it reads (TIFF, DDS, EXR; 16-bit PNG through stb),
// previews in its formats, animated GIFs with exact delays, and proof that nothing else loads it.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "gif_timing.hpp"
#include "preview/render_anim.hpp"
#include "support/gltf_reader.hpp"
#include "support/helpers.hpp"
#include "support/oiio_frames.hpp"
#include "support/shell.hpp"

using namespace md2test;
using md2tool::AnimPlan;
namespace fs = std::filesystem;

namespace {

// A 4x2 pattern: distinct colours, one texel half transparent (alpha stays straight).
const std::vector<uint8_t> kPattern = {
    255, 0,  0,  255, 0,  255, 0,   255, 0,  0,   255, 255, 255, 255, 255, 255,
    10,  20, 30, 255, 90, 120, 200, 128, 40, 200, 40,  255, 0,   0,   0,   255,
};

void write_oiio(const fs::path& p, int w, int h, int channels, OIIO::TypeDesc type, OIIO::TypeDesc data_type,
                const void* data) {
  auto out = OIIO::ImageOutput::create(p.string());
  ASSERT_TRUE(out) << OIIO::geterror();
  OIIO::ImageSpec spec(w, h, channels, type);
  spec.attribute("oiio:UnassociatedAlpha", 1);  // the data's alpha is straight, as skins' is
  ASSERT_TRUE(out->open(p.string(), spec)) << out->geterror();
  ASSERT_TRUE(out->write_image(data_type, data)) << out->geterror();
  ASSERT_TRUE(out->close());
}

// An uncompressed 32-bit DDS (DDPF_RGB | DDPF_ALPHAPIXELS, BGRA in memory), built here because
// OpenImageIO 2.4 has no DDS writer.
Bytes dds_bgra(uint32_t w, uint32_t h, const std::vector<uint8_t>& rgba) {
  Bytes b(128);
  std::memcpy(b.data(), "DDS ", 4);
  const uint32_t header[] = {124, 0x100F, h, w, w * 4, 0, 0};
  std::memcpy(b.data() + 4, header, sizeof header);
  const uint32_t pf[] = {32, 0x41, 0, 32, 0x00FF0000, 0x0000FF00, 0x000000FF, 0xFF000000};
  std::memcpy(b.data() + 76, pf, sizeof pf);
  put_i32(b, 108, 0x1000);
  for (std::size_t i = 0; i < rgba.size(); i += 4)
    for (const int c : {2, 1, 0, 3}) b.push_back(std::byte{rgba[i + static_cast<std::size_t>(c)]});
  return b;
}

// The sample beside a skin named like it, converted; the embedded skin's pixels.
md2::RgbaImage converted_skin(const fs::path& dir, const std::string& skin_file) {
  write_bytes(dir / "sample.md2", sample_bytes());
  const CliResult r = run_cli({"convert", (dir / "sample.md2").string(), "--skin", (dir / skin_file).string(), "-o",
                               (dir / "out.glb").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  if (r.code != 0) return {};
  return glb_image(Gltf::from_glb(read_bytes(dir / "out.glb")), 0);
}

void expect_pattern(const md2::RgbaImage& img, const std::vector<uint8_t>& want) {
  ASSERT_EQ(img.width, 4u);
  ASSERT_EQ(img.height, 2u);
  EXPECT_EQ(img.pixels, want);
}

bool have_gl() {
  static const bool ok = [] {
    std::string why;
    return md2::Renderer::create(why) != nullptr;
  }();
  return ok;
}

md2::RgbaImage read_png(const fs::path& p) { return md2::decode_image(read_bytes(p)).image.value_or(md2::RgbaImage{}); }

}  // namespace

TEST(ImageIoSkins, TiffSkinIsEmbeddedWithItsTexels) {
  const fs::path dir = temp_dir();
  write_oiio(dir / "skin.tif", 4, 2, 4, OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT8, kPattern.data());
  expect_pattern(converted_skin(dir, "skin.tif"), kPattern);
}

TEST(ImageIoSkins, DdsSkinIsEmbeddedWithItsTexels) {
  const fs::path dir = temp_dir();
  write_bytes(dir / "skin.dds", dds_bgra(4, 2, kPattern));
  expect_pattern(converted_skin(dir, "skin.dds"), kPattern);
}

TEST(ImageIoSkins, SixteenBitPngBecomesEightBit) {
  const fs::path dir = temp_dir();
  std::vector<uint16_t> wide(kPattern.size());
  for (std::size_t i = 0; i < wide.size(); ++i) wide[i] = static_cast<uint16_t>(kPattern[i] * 257);
  write_oiio(dir / "skin.png", 4, 2, 4, OIIO::TypeDesc::UINT16, OIIO::TypeDesc::UINT16, wide.data());
  ASSERT_EQ(read_bytes(dir / "skin.png")[24], std::byte{16}) << "the PNG is 16 bits a channel";
  // v * 257: the high byte (stb's conversion) and the rounded value (OpenImageIO's) agree.
  expect_pattern(converted_skin(dir, "skin.png"), kPattern);
}

TEST(ImageIoSkins, FloatExrIsEncodedToSrgb) {
  const fs::path dir = temp_dir();
  // Linear 0.5 is sRGB 188; 0.2159 is 128; 1 stays 255 and over 1 clamps; alpha stays linear.
  const std::vector<float> px = {0.5f, 0.2159f, 1.0f, 1.0f, 0.0f, 4.0f, 0.0f, 0.5f};
  write_oiio(dir / "skin.exr", 2, 1, 4, OIIO::TypeDesc::HALF, OIIO::TypeDesc::FLOAT, px.data());
  const md2::RgbaImage img = converted_skin(dir, "skin.exr");
  ASSERT_EQ(img.pixels.size(), 8u);
  EXPECT_EQ(img.pixels, (std::vector<uint8_t>{188, 128, 255, 255, 0, 255, 0, 128}));
}

TEST(ImageIoSkins, GarbageIsUnsupportedByBoth) {
  const fs::path dir = temp_dir();
  Bytes junk(64, std::byte{0x5A});
  std::memcpy(junk.data(), "II*\0", 4);  // a TIFF that is not one
  write_bytes(dir / "skin.tif", junk);
  write_bytes(dir / "sample.md2", sample_bytes());
  const CliResult r = run_cli({"convert", (dir / "sample.md2").string(), "--skin", (dir / "skin.tif").string(), "-o",
                               (dir / "out.glb").string()});
  EXPECT_EQ(r.code, 0) << "a skin that cannot be read is a warning: " << r.err;
  EXPECT_NE(r.err.find("warning[IMAGE_UNSUPPORTED]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("OpenImageIO 2."), std::string::npos) << "names the reader that refused it: " << r.err;
  const Gltf g = Gltf::from_glb(read_bytes(dir / "out.glb"));
  EXPECT_FALSE(g.j.contains("images")) << "converted without the skin";
}

TEST(ImageIoTiming, ThirtyFpsAlternatesDelaysAndKeepsTheLength) {
  const md2::Clip run{"run", 4, 9, 10.0f, true};
  const AnimPlan plan = md2tool::plan_animation(std::span(&run, 1), 30.0);
  ASSERT_EQ(plan.frames.size(), 18u);
  EXPECT_DOUBLE_EQ(plan.length, 0.6);
  const std::vector<uint16_t> d = md2tool::frame_delays(plan);
  EXPECT_EQ(std::accumulate(d.begin(), d.end(), 0), 60);
  EXPECT_EQ((std::vector<uint16_t>(d.begin(), d.begin() + 6)), (std::vector<uint16_t>{3, 3, 4, 3, 3, 4}));
  // Frame 3 is keyframe 5 exactly; frame 17 lerps from the last keyframe back to the first.
  EXPECT_EQ(plan.frames[3].pose.a, 5u);
  EXPECT_EQ(plan.frames[3].pose.t, 0.0f);
  EXPECT_EQ(plan.frames[17].pose.a, 9u);
  EXPECT_EQ(plan.frames[17].pose.b, 4u);
  EXPECT_NEAR(plan.frames[17].pose.t, 2.0 / 3.0, 1e-5);
  EXPECT_TRUE(plan.loop);
}

TEST(ImageIoTiming, AClipThatStopsEndsOnItsLastPoseAndPlaysOnce) {
  const md2::Clip death{"death", 14, 18, 10.0f, false};
  const AnimPlan plan = md2tool::plan_animation(std::span(&death, 1), 0);
  ASSERT_EQ(plan.frames.size(), 5u);  // its own keyframes at its own rate
  for (uint32_t k = 0; k < 5; ++k) EXPECT_EQ(plan.frames[k].pose.a, 14 + k);
  EXPECT_FALSE(plan.loop);
  const std::vector<uint16_t> d = md2tool::frame_delays(plan);
  EXPECT_EQ(d, (std::vector<uint16_t>{10, 10, 10, 10, 10}));
  const md2::Clip two[] = {{"a", 0, 3, 10.0f, true}, death};
  EXPECT_TRUE(md2tool::plan_animation(two, 0).loop);
  EXPECT_EQ(md2tool::plan_animation(two, 0).frames.size(), 9u);
}

TEST(ImageIoTiming, GifBlocksAreWalkedAndChecked) {
  const fs::path dir = temp_dir();
  std::vector<uint8_t> px(8 * 8 * 4, 200);
  auto out = OIIO::ImageOutput::create("x.gif");
  OIIO::ImageSpec spec(8, 8, 4, OIIO::TypeDesc::UINT8);
  ASSERT_TRUE(out->open((dir / "x.gif").string(), spec));
  out->write_image(OIIO::TypeDesc::UINT8, px.data());
  ASSERT_TRUE(out->open((dir / "x.gif").string(), spec, OIIO::ImageOutput::AppendSubimage));
  out->write_image(OIIO::TypeDesc::UINT8, px.data());
  out->close();
  const Bytes b = read_bytes(dir / "x.gif");
  std::vector<uint8_t> gif(b.size());
  std::memcpy(gif.data(), b.data(), b.size());
  std::vector<uint8_t> g = gif;
  EXPECT_EQ(md2io::set_gif_timing(g, std::vector<uint16_t>{7, 9}, false), "");
  EXPECT_LT(g.size(), gif.size());  // the looping block is gone
  std::vector<uint8_t> copy = gif;
  EXPECT_NE(md2io::set_gif_timing(copy, std::vector<uint16_t>{7}, true), "");  // two frames, one delay
  std::vector<uint8_t> cut(gif.begin(), gif.begin() + static_cast<std::ptrdiff_t>(gif.size() / 2));
  EXPECT_NE(md2io::set_gif_timing(cut, std::vector<uint16_t>{7, 9}, true).find("truncated"), std::string::npos);
  write_bytes(dir / "y.gif", Bytes(reinterpret_cast<const std::byte*>(g.data()),
                                   reinterpret_cast<const std::byte*>(g.data()) + g.size()));
  const Frames f = read_frames(dir / "y.gif");
  EXPECT_EQ(f.delays, (std::vector<int>{7, 9}));
  EXPECT_EQ(f.loop_count, -1);
}

TEST(ImageIoRender, AnimatedGifOfTheRunClipMatchesStills) {
  if (!have_gl()) GTEST_SKIP() << "no OpenGL context";
  const fs::path dir = temp_dir();
  write_sample(dir);
  const CliResult r = run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--animate", "--clip", "run",
                               "--rate", "30", "--size", "96", "-o", (dir / "run.gif").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const Frames f = read_frames(dir / "run.gif");
  ASSERT_EQ(f.images.size(), 18u);
  EXPECT_EQ(std::accumulate(f.delays.begin(), f.delays.end(), 0), 60);
  EXPECT_EQ(f.loop_count, 0) << "loops forever";
  for (const int k : {0, 1, 5, 17}) {
    const fs::path still = dir / ("still" + std::to_string(k) + ".png");
    const CliResult s = run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--clip", "run", "--time",
                                 std::to_string(k / 30.0), "--size", "96", "-o", still.string()});
    ASSERT_EQ(s.code, 0) << s.err;
    EXPECT_LT(mean_diff(f.images[static_cast<std::size_t>(k)], read_png(still)), 4.0) << "frame " << k;
  }
  EXPECT_GT(mean_diff(f.images[0], f.images[5]), 1.0) << "the frames move";
}

TEST(ImageIoRender, DeathPlaysOnceAndAllClipsLoop) {
  if (!have_gl()) GTEST_SKIP() << "no OpenGL context";
  const fs::path dir = temp_dir();
  write_sample(dir);
  ASSERT_EQ(run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--animate", "--clip", "death", "--size", "32",
                     "-o", (dir / "death.gif").string()})
                .code,
            0);
  const Frames once = read_frames(dir / "death.gif");
  EXPECT_EQ(once.images.size(), 5u);
  EXPECT_EQ(once.loop_count, -1);
  ASSERT_EQ(run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--animate", "--all-clips", "--size", "32",
                     "--out-dir", (dir / "all").string()})
                .code,
            0);
  const Frames all = read_frames(dir / "all" / "sample.gif");
  EXPECT_EQ(all.images.size(), 4u + 6u + 4u + 5u);
  EXPECT_EQ(all.loop_count, 0);
  EXPECT_EQ(std::accumulate(all.delays.begin(), all.delays.end(), 0), 40 + 60 + 40 + 50);
  // A grouping that finds no clip animates every frame as one looping clip.
  ASSERT_EQ(run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--clips", "q2player", "--animate",
                     "--all-clips", "--size", "32", "-o", (dir / "frames.gif").string()})
                .code,
            0);
  EXPECT_EQ(read_frames(dir / "frames.gif").images.size(), 19u);
}

TEST(ImageIoRender, PreviewFormatsReadBackWithTheirPixels) {
  if (!have_gl()) GTEST_SKIP() << "no OpenGL context";
  const fs::path dir = temp_dir();
  write_sample(dir);
  const auto render = [&](const std::string& name, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"render-thumbnail",   (dir / "sample.md2").string(), "--size", "64", "-o",
                                     (dir / name).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_cli(args);
  };
  ASSERT_EQ(render("a.png").code, 0);
  const md2::RgbaImage png = read_png(dir / "a.png");
  for (const std::string name : {"a.jpg", "a.webp", "a.tif", "a.exr"}) {
    ASSERT_EQ(render(name).code, 0) << name;
    auto in = OIIO::ImageInput::open((dir / name).string());
    ASSERT_TRUE(in) << name;
    const OIIO::ImageSpec& spec = in->spec();
    EXPECT_EQ(spec.width, 64);
    md2::RgbaImage img{64, 64, std::vector<uint8_t>(64 * 64 * 4, 255)};
    if (name == "a.exr") {
      EXPECT_EQ(spec.format, OIIO::TypeDesc::HALF);
      EXPECT_EQ(spec.nchannels, 4);
      std::vector<float> lin(64 * 64 * 4);
      ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, lin.data()));
      // The background #3b4049 in linear light: 0x3b is sRGB 0.231, linear 0.0437.
      EXPECT_NEAR(lin[0], 0.0437f, 0.002f);
      for (std::size_t i = 0; i < lin.size(); ++i)
        img.pixels[i] =
            i % 4 == 3
                ? 255
                : static_cast<uint8_t>(std::lround(
                      255 * (lin[i] <= 0.0031308f ? lin[i] * 12.92f : 1.055f * std::pow(lin[i], 1 / 2.4f) - 0.055f)));
    } else {
      ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, img.pixels.data(), 4));
    }
    EXPECT_LT(mean_diff(img, png), name == "a.jpg" || name == "a.webp" ? 4.0 : 0.6) << name;
  }
  ASSERT_EQ(render("still.gif").code, 0);
  const Frames still = read_frames(dir / "still.gif");
  ASSERT_EQ(still.images.size(), 1u);
  EXPECT_LT(mean_diff(still.images[0], png), 6.0) << "a GIF still (dithered to 256 colours)";
  const CliResult batch = run_cli({"render-thumbnail", (dir / "sample.md2").string(), "--size", "64", "--format",
                                   "tiff", "--out-dir", (dir / "tifs").string()});
  ASSERT_EQ(batch.code, 0) << batch.err;
  EXPECT_TRUE(fs::exists(dir / "tifs" / "sample.tif")) << "--format names the --out-dir output";
  ASSERT_EQ(render("lo.jpg", {"--quality", "10"}).code, 0);
  EXPECT_LT(fs::file_size(dir / "lo.jpg"), fs::file_size(dir / "a.jpg"));
  EXPECT_EQ(render("t.jpg", {"--background", "transparent"}).code, 1);
  EXPECT_EQ(render("a.bmp").code, 1);
  const CliResult webp = render("a.webp", {"--animate"});
  EXPECT_EQ(webp.code, 3);
  EXPECT_NE(webp.err.find("IMAGEIO_NO_ANIMATED_WEBP"), std::string::npos) << webp.err;
}

// The start-up promise: info and PNG work never load OpenImageIO; a TIFF skin does.
TEST(ImageIoLoading, InfoAndPngNeverLoadOpenImageIo) {
  const fs::path dir = temp_dir();
  write_sample(dir);
  const std::string md2 = q(dir / "sample.md2");
  const auto loads = [](const Shell& s) {
    return s.out.find("OpenImageIO") != std::string::npos || s.out.find("md2tool-oiio") != std::string::npos;
  };
  const Shell info = sh("LD_DEBUG=files '" MD2TOOL_BINARY "' info " + md2);
  ASSERT_EQ(info.code, 0) << info.out;
  ASSERT_NE(info.out.find("file="), std::string::npos) << "LD_DEBUG works here";
  EXPECT_FALSE(loads(info));
  const Shell conv = sh("LD_DEBUG=files '" MD2TOOL_BINARY "' convert " + md2 + " -o " + q(dir / "s.glb"));
  ASSERT_EQ(conv.code, 0) << conv.out;
  EXPECT_FALSE(loads(conv));
  if (have_gl()) {
    const Shell png = sh("LD_DEBUG=files '" MD2TOOL_BINARY "' render-thumbnail " + md2 + " -o " + q(dir / "s.png"));
    ASSERT_EQ(png.code, 0) << png.out;
    EXPECT_FALSE(loads(png));
    const Shell gif = sh("LD_DEBUG=files '" MD2TOOL_BINARY "' render-thumbnail " + md2 + " --animate --size 32 -o " +
                         q(dir / "s.gif"));
    ASSERT_EQ(gif.code, 0) << gif.out;
    EXPECT_FALSE(loads(gif)) << "an animated GIF is encoded without OpenImageIO";
  }
  write_oiio(dir / "skin.tif", 4, 2, 4, OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT8, kPattern.data());
  const Shell tif = sh("LD_DEBUG=files '" MD2TOOL_BINARY "' convert " + md2 + " --skin " + q(dir / "skin.tif") +
                       " -o " + q(dir / "t.glb"));
  ASSERT_EQ(tif.code, 0) << tif.out;
  EXPECT_TRUE(loads(tif)) << "the TIFF skin needs the module";
}

TEST(ImageIoLoading, WithoutTheModuleOnlyWhatNeedsItFails) {
  const fs::path dir = temp_dir();
  write_sample(dir);
  write_oiio(dir / "skin.tif", 4, 2, 4, OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT8, kPattern.data());
  const std::string env = "MD2TOOL_IMAGEIO=" + q(dir / "missing.so") + " '" MD2TOOL_BINARY "' ";
  const std::string md2 = q(dir / "sample.md2");
  EXPECT_EQ(sh(env + "convert " + md2 + " -o " + q(dir / "ok.glb")).code, 0);
  const Shell tif = sh(env + "convert " + md2 + " --skin " + q(dir / "skin.tif") + " -o " + q(dir / "t.glb"));
  EXPECT_EQ(tif.code, 3) << tif.out;
  EXPECT_NE(tif.out.find("error[IMAGEIO_UNAVAILABLE]"), std::string::npos) << tif.out;
  EXPECT_NE(tif.out.find("missing.so"), std::string::npos) << "says what it looked for: " << tif.out;
  EXPECT_FALSE(fs::exists(dir / "t.glb"));
  if (!have_gl()) return;
  EXPECT_EQ(sh(env + "render-thumbnail " + md2 + " -o " + q(dir / "ok.png")).code, 0);
  EXPECT_EQ(sh(env + "render-thumbnail " + md2 + " --animate --size 32 -o " + q(dir / "ok.gif")).code, 0);
  const Shell jpg = sh(env + "render-thumbnail " + md2 + " -o " + q(dir / "no.jpg"));
  EXPECT_EQ(jpg.code, 3) << jpg.out;
  EXPECT_FALSE(fs::exists(dir / "no.jpg"));
}

// In a batch, a model whose skin needs the missing module fails alone (exit 3); the others are
// converted.
TEST(ImageIoLoading, AMissingModuleFailsOnlyTheModelsThatNeedIt) {
  const fs::path dir = temp_dir();
  fs::create_directories(dir / "in" / "a");
  fs::create_directories(dir / "in" / "b");
  write_bytes(dir / "in" / "a" / "sample.md2", sample_bytes());
  write_oiio(dir / "in" / "a" / "sample.tif", 4, 2, 4, OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT8, kPattern.data());
  write_sample(dir / "in" / "b");
  const Shell r = sh("MD2TOOL_IMAGEIO=" + q(dir / "missing.so") + " '" MD2TOOL_BINARY "' convert -r -j 1 " +
                     q(dir / "in") + " --out-dir " + q(dir / "out"));
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_FALSE(fs::exists(dir / "out" / "a" / "sample.glb"));
  EXPECT_TRUE(fs::exists(dir / "out" / "b" / "sample.glb")) << r.out;
}
