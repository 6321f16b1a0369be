// Every MD2 md2tool writes is one that every engine draws: the sample, convert from a textured
// and an untextured glTF and from an OBJ sequence, and bake-frames --format md2, each judged
// `loads` (drawn as the file says, not registered empty) by every renderer's table.
#include <filesystem>

#include <gtest/gtest.h>

#include "support/helpers.hpp"

namespace {

namespace fs = std::filesystem;
using md2test::run_cli;

void expect_every_engine_draws(const fs::path& md2_file) {
  SCOPED_TRACE(md2_file.string());
  const md2::DecodeResult d = md2::decode(md2test::read_bytes(md2_file));
  ASSERT_TRUE(d.ok());
  ASSERT_FALSE(d.engines.empty());
  for (const md2::EngineVerdict& e : d.engines)
    EXPECT_EQ(e.outcome, md2::EngineOutcome::loads) << e.engine << " " << e.renderer << ": " << e.reason;
  EXPECT_GE(d.header.num_st, 3);     // q2pro registers fewer as an empty model
  EXPECT_GE(d.header.num_skins, 1);  // the software renderers draw nothing without a skin
}

TEST(EngineOutputs, TheSample) {
  const fs::path dir = md2test::temp_dir();
  ASSERT_EQ(run_cli({"make-sample", "-q", "-o", dir.string()}).code, 0);
  expect_every_engine_draws(dir / "sample.md2");
  ASSERT_EQ(run_cli({"make-sample", "-q", "--player", "-o", dir.string()}).code, 0);
  for (const char* part : {"tris.md2", "weapon.md2"}) expect_every_engine_draws(dir / "players" / "robot" / part);
}

TEST(EngineOutputs, ConvertFromTexturedAndUntexturedGltf) {
  const fs::path dir = md2test::temp_dir();
  md2test::write_sample(dir);
  ASSERT_EQ(run_cli({"convert", "-q", (dir / "sample.md2").string(), "-o", (dir / "textured.glb").string()}).code, 0);
  md2test::CliResult r = run_cli({"convert", (dir / "textured.glb").string(), "-o", (dir / "textured.md2").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_every_engine_draws(dir / "textured.md2");

  // No texture and no texture coordinates: every corner shares one st pair. The material's flat
  // base colour (md2tool's writer gives an untextured model 0.8 grey) is the skin, one swatch of
  // it, and st is padded to three pairs.
  const md2::Model tiny = md2test::tiny_model();
  md2test::write_bytes(dir / "plain.glb",
                       md2::write_gltf(tiny, md2::make_clips(tiny, md2::ClipMode::automatic), {}, {}).glb());
  r = run_cli({"convert", (dir / "plain.glb").string(), "-o", (dir / "plain.md2").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("note[IMPORT_ATLAS]: 1 material is packed into one "), std::string::npos) << r.err;
  expect_every_engine_draws(dir / "plain.md2");
  const md2::ImageResult skin = md2::decode_image(md2test::read_bytes(dir / "plain.pcx"));
  ASSERT_TRUE(skin.image);
  const md2::RgbaImage grey{1, 1, {231, 231, 231, 255}};  // 0.8 in linear light, as sRGB
  const md2::RgbaImage want = md2::to_rgba(md2::quantize_to_palette(grey, md2::quake2_palette(), false));
  const md2::Model m = *md2::decode(md2test::read_bytes(dir / "plain.md2")).model;
  const md2::St st = m.st[m.tris[0].st[0]];
  const std::size_t at = (static_cast<std::size_t>(st.t) * skin.image->width + static_cast<std::size_t>(st.s)) * 4;
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(skin.image->pixels[at + static_cast<std::size_t>(k)], want.pixels[static_cast<std::size_t>(k)]);
}

TEST(EngineOutputs, ConvertFromAnObjSequenceAndBakeFramesMd2) {
  const fs::path dir = md2test::temp_dir();
  md2test::write_sample(dir);
  ASSERT_EQ(run_cli({"bake-frames", "-q", (dir / "sample.md2").string(), "--out-dir", (dir / "obj").string()}).code, 0);
  const md2test::CliResult r =
      run_cli({"convert", (dir / "obj" / "sample_attack_0000.obj").string(), "-o", (dir / "obj.md2").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_every_engine_draws(dir / "obj.md2");
  ASSERT_EQ(run_cli({"bake-frames", "-q", (dir / "sample.md2").string(), "--format", "md2", "-o",
                     (dir / "baked.md2").string()})
                .code,
            0);
  expect_every_engine_draws(dir / "baked.md2");
}

}  // namespace
