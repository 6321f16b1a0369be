// Baking in-between frames: the rate rule, the engine's lerp, and the OBJ / flipbook / MD2
// outputs of bake-frames and convert -o x.obj.
#include <gtest/gtest.h>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <sstream>

#include <glm/vec2.hpp>

#include "support/gltf_reader.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {
std::size_t count_files(const fs::path& dir, const std::string& ext) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ext;
  return n;
}
struct Obj {
  std::vector<glm::vec3> v, vn;
  std::vector<glm::vec2> vt;
  std::vector<std::array<glm::ivec3, 3>> f;
  std::string mtllib;
};
Obj parse_obj(const std::string& text) {
  Obj o;
  std::istringstream in(text);
  std::string tag;
  for (std::string line; std::getline(in, line);) {
    std::istringstream l(line);
    l >> tag;
    if (tag == "v") {
      glm::vec3 p;
      l >> p.x >> p.y >> p.z;
      o.v.push_back(p);
    } else if (tag == "vn") {
      glm::vec3 p;
      l >> p.x >> p.y >> p.z;
      o.vn.push_back(p);
    } else if (tag == "vt") {
      glm::vec2 p;
      l >> p.x >> p.y;
      o.vt.push_back(p);
    } else if (tag == "mtllib")
      l >> o.mtllib;
    else if (tag == "f") {
      std::array<glm::ivec3, 3> face;
      for (auto& c : face) {
        char slash;
        l >> c.x >> slash >> c.y >> slash >> c.z;
      }
      o.f.push_back(face);
    }
  }
  return o;
}
}  // namespace

TEST(Bake, RateRule) {
  EXPECT_EQ(md2::steps_per_interval(500, 33), 15u);  // the classic example
  EXPECT_EQ(md2::steps_per_interval(100, 1000.0 / 30), 3u);
  EXPECT_EQ(md2::steps_per_interval(100, 1000.0 / 60), 6u);
  EXPECT_EQ(md2::steps_per_interval(100, 40), 3u);   // 2.5 rounds half away from zero
  EXPECT_EQ(md2::steps_per_interval(100, 300), 1u);  // never fewer than the keyframes
  EXPECT_EQ(md2::steps_per_interval(100, 0), 1u);
}

TEST(Bake, LoopingClipRunsBackToItsFirstFrameAndOnceEndsOnItsLast) {
  const md2::BakedClip loop = md2::bake_clip({"run", 4, 9, 10, true}, 3);
  ASSERT_EQ(loop.samples.size(), 18u);
  EXPECT_EQ(loop.samples[0].a, 4u);
  EXPECT_EQ(loop.samples[0].t, 0.0f);
  EXPECT_EQ(loop.samples[1].a, 4u);
  EXPECT_EQ(loop.samples[1].b, 5u);
  EXPECT_FLOAT_EQ(loop.samples[1].t, 1.0f / 3);
  EXPECT_EQ(loop.samples.back().a, 9u);
  EXPECT_EQ(loop.samples.back().b, 4u);  // the last interval runs back to the first frame
  const md2::BakedClip once = md2::bake_clip({"death", 14, 18, 10, false}, 3);
  ASSERT_EQ(once.samples.size(), 13u);
  EXPECT_EQ(once.samples.back().a, 18u);
  EXPECT_EQ(once.samples.back().t, 0.0f);
  EXPECT_EQ(md2::bake_clip({"still", 2, 2, 10, true}, 3).samples.size(), 3u);
}

TEST(Bake, FramesAreTheEnginesLerp) {
  const md2::Model m = md2::make_sample().model;
  const md2::FloatFrame f = md2::bake_frame(m, {4, 5, 0.25f});
  for (uint32_t v = 0; v < m.num_xyz; ++v) {
    const glm::vec3 a = md2::position(m.frames[4], v), b = md2::position(m.frames[5], v);
    EXPECT_LE(glm::length(f.positions[v] - (a + (b - a) * 0.25f)), 1e-5f);
    EXPECT_NEAR(glm::length(f.normals[v]), 1.0f, 1e-5f);
  }
  const md2::FloatFrame k = md2::bake_frame(m, {7, 8, 0.0f});
  EXPECT_EQ(k.positions, md2::decode_frame(m.frames[7]).positions);
}

TEST(Obj, OneFrameWithTheMd2sOwnIndexing) {
  const md2::Model m = md2::make_sample().model;
  const md2::FloatFrame f = md2::decode_frame(m.frames[2]);
  const Obj o = parse_obj(md2::write_obj(m, f, {.scale = 1.0f / 32, .mtl_file = "s.mtl", .material = "skin"}));
  EXPECT_EQ(o.mtllib, "s.mtl");
  ASSERT_EQ(o.v.size(), m.num_xyz);
  ASSERT_EQ(o.vt.size(), m.st.size());
  ASSERT_EQ(o.vn.size(), m.num_xyz);
  ASSERT_EQ(o.f.size(), m.tris.size());
  for (uint32_t i = 0; i < m.num_xyz; ++i) {
    const glm::vec3 q = f.positions[i];
    EXPECT_LE(glm::length(o.v[i] - glm::vec3(q.y, q.z, q.x) / 32.0f), 1e-5f);
  }
  for (std::size_t i = 0; i < m.st.size(); ++i) {
    EXPECT_NEAR(o.vt[i].x, m.st[i].s / 128.0f, 1e-6);
    EXPECT_NEAR(o.vt[i].y, 1.0f - m.st[i].t / 64.0f, 1e-6);  // flipped for OBJ
  }
  // Faces: corners 0, 2, 1 of each MD2 triangle (counter-clockwise), 1-based.
  for (std::size_t t = 0; t < m.tris.size(); ++t) {
    const md2::Triangle& tri = m.tris[t];
    const int order[3] = {0, 2, 1};
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(o.f[t][k].x, tri.xyz[order[k]] + 1);
      EXPECT_EQ(o.f[t][k].y, tri.st[order[k]] + 1);
      EXPECT_EQ(o.f[t][k].z, tri.xyz[order[k]] + 1);
    }
  }
}

TEST(BakeCli, ObjSequenceAtThirtyFps) {
  const auto dir = temp_dir();
  write_sample(dir);
  const CliResult r = run_cli(
      {"bake-frames", (dir / "sample.md2").string(), "--rate", "30", "--out-dir", (dir / "o").string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 55);  // stand 4*3 + run 6*3 + attack 4*3 + death 4*3+1
  EXPECT_EQ(j["clips"][3]["frames"], 13);
  EXPECT_EQ(j["clips"][0]["steps"], 3);
  EXPECT_EQ(count_files(dir / "o", ".obj"), 55u);
  EXPECT_TRUE(fs::exists(dir / "o" / "sample.mtl"));
  EXPECT_TRUE(fs::exists(dir / "o" / "sample_skin.png"));
  EXPECT_NE(read_text(dir / "o" / "sample.mtl").find("map_Kd sample_skin.png"), std::string::npos);
  // The frame between run keyframes 1 and 2 (run_0004: 4 = 1 * 3 + 1, t = 1/3).
  const Obj o = parse_obj(read_text(dir / "o" / "sample_run_0004.obj"));
  const md2::Model m = md2::make_sample().model;
  const md2::FloatFrame want = md2::bake_frame(m, {5, 6, 1.0f / 3});
  for (uint32_t i = 0; i < m.num_xyz; ++i)
    EXPECT_LE(glm::length(o.v[i] - glm::vec3(want.positions[i].y, want.positions[i].z, want.positions[i].x) / 32.0f),
              1e-5f);
}

TEST(BakeCli, ClassicRateExampleAndOneClip) {
  const auto dir = temp_dir();
  write_sample(dir);
  const CliResult r = run_cli({"bake-frames", (dir / "sample.md2").string(), "--anim-time", "500ms", "--frame-time",
                               "33ms", "--clip", "run", "--out-dir", (dir / "o").string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["clips"].size(), 1u);
  EXPECT_EQ(j["clips"][0]["steps"], 15);
  EXPECT_EQ(j["clips"][0]["frames"], 90);
  EXPECT_EQ(count_files(dir / "o", ".obj"), 90u);
  EXPECT_EQ(
      run_cli({"bake-frames", (dir / "sample.md2").string(), "--clip", "nope", "--out-dir", (dir / "p").string()}).code,
      1);
  EXPECT_EQ(run_cli({"bake-frames", (dir / "sample.md2").string(), "--rate", "30", "--frame-time", "33ms"}).code, 1);
  EXPECT_EQ(run_cli({"bake-frames", (dir / "sample.md2").string(), "--frame-time", "fast"}).code, 1);
}

TEST(BakeCli, Md2OutputIsValidAndWithinItsQuantisation) {
  const auto dir = temp_dir();
  write_sample(dir);
  const CliResult r =
      run_cli({"bake-frames", (dir / "sample.md2").string(), "--format", "md2", "-o", (dir / "baked.md2").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const md2::DecodeResult d = md2::decode(read_bytes(dir / "baked.md2"));
  ASSERT_TRUE(d.ok());
  const md2::Model& b = *d.model;
  const md2::Model m = md2::make_sample().model;
  ASSERT_EQ(b.frames.size(), 55u);
  EXPECT_EQ(b.tris, m.tris);
  EXPECT_EQ(b.st, m.st);
  EXPECT_EQ(b.skins, m.skins);
  EXPECT_EQ(b.glcmds, m.glcmds);
  for (const md2::EngineVerdict& e : d.engines)
    EXPECT_EQ(e.outcome, md2::EngineOutcome::loads) << e.engine << ": " << e.reason;
  // Frame 13 is run keyframe 0 -> 1 at t = 1/3; each axis within half its quantisation step.
  const md2::FloatFrame want = md2::bake_frame(m, {4, 5, 1.0f / 3});
  for (uint32_t v = 0; v < m.num_xyz; ++v) {
    const glm::vec3 err = glm::abs(md2::position(b.frames[13], v) - want.positions[v]);
    for (int k = 0; k < 3; ++k) EXPECT_LE(err[k], b.frames[13].scale[k] / 2 + 1e-4f);
  }
  // Clips regroup by the baked names.
  const auto clips = md2::clips_by_stem(b);
  ASSERT_EQ(clips.size(), 4u);
  EXPECT_EQ(clips[1].name, "run");
  EXPECT_EQ(clips[1].last - clips[1].first + 1, 18u);
}

TEST(BakeCli, Md2FrameLimitOfTheOriginalEngineUnlessQ2pro) {
  const auto dir = temp_dir();
  write_sample(dir);
  // 55 frames at 30 fps; at 300 fps: 4*30 + 6*30 + 4*30 + 4*30+1 = 541 > 512.
  const std::string in = (dir / "sample.md2").string();
  CliResult r = run_cli({"bake-frames", in, "--format", "md2", "--rate", "300", "-o", (dir / "a.md2").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("error[BAKE_TOO_MANY_FRAMES]: 541 baked frames"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "a.md2"));
  r = run_cli({"bake-frames", in, "--format", "md2", "--rate", "300", "--q2pro", "-o", (dir / "a.md2").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  r = run_cli({"bake-frames", in, "--format", "md2", "--rate", "600", "--q2pro", "-o", (dir / "b.md2").string()});
  EXPECT_EQ(r.code, 1);
}

TEST(BakeCli, GltfFlipbookHasStepWeightsAtTheOutputRate) {
  const auto dir = temp_dir();
  write_sample(dir);
  const CliResult r =
      run_cli({"bake-frames", (dir / "sample.md2").string(), "--format", "gltf", "-o", (dir / "f.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const Gltf g = Gltf::from_glb(read_bytes(dir / "f.glb"));
  EXPECT_EQ(g.j["meshes"][0]["primitives"][0]["targets"].size(), 54u);
  ASSERT_EQ(g.j["animations"].size(), 4u);
  const auto& s = g.j["animations"][1]["samplers"][0];
  EXPECT_EQ(s["interpolation"], "STEP");
  const auto times = g.read(s["input"]);
  EXPECT_NEAR(times[1], 1.0 / 30, 1e-6);
  EXPECT_EQ(times.size(), 19u);  // 18 run frames + the loop's closing key
}

TEST(ConvertObj, OneFrameOrEveryKeyframe) {
  const auto dir = temp_dir();
  write_sample(dir);
  fs::create_directories(dir / "o");
  CliResult r =
      run_cli({"convert", (dir / "sample.md2").string(), "--frame", "3", "-o", (dir / "o" / "robot.obj").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "o" / "robot.mtl"));
  EXPECT_TRUE(fs::exists(dir / "o" / "robot_skin.png"));
  const Obj o = parse_obj(read_text(dir / "o" / "robot.obj"));
  const md2::Model m = md2::make_sample().model;
  ASSERT_EQ(o.v.size(), m.num_xyz);
  const glm::vec3 q = md2::position(m.frames[3], 7);
  EXPECT_LE(glm::length(o.v[7] - glm::vec3(q.y, q.z, q.x) / 32.0f), 1e-5f);

  fs::create_directories(dir / "all");
  r = run_cli({"convert", (dir / "sample.md2").string(), "--all-frames", "-o", (dir / "all" / "robot.obj").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(count_files(dir / "all", ".obj"), 19u);
  EXPECT_TRUE(fs::exists(dir / "all" / "robot_0018.obj"));
  EXPECT_EQ(run_cli({"convert", (dir / "sample.md2").string(), "--frame", "99", "-o", (dir / "x.obj").string()}).code,
            1);
}

TEST(BakeCli, GltfFlipbookFilesAreAllOrNothing) {
  const auto dir = temp_dir();
  write_sample(dir);
  fs::create_directories(dir / "o" / "flip.gltf");  // the last file cannot be renamed into place
  const CliResult r = run_cli(
      {"bake-frames", (dir / "sample.md2").string(), "--format", "gltf", "-o", (dir / "o" / "flip.gltf").string()});
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("error[IO_WRITE]"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "o" / "flip.bin"));  // the side files it wrote are gone again
  EXPECT_FALSE(fs::exists(dir / "o" / "flip_skin0.png"));
}

// -o's extension picks the format, as convert's does; --format is for --out-dir.
TEST(BakeCli, OutputExtensionChoosesTheFormat) {
  const auto dir = temp_dir();
  write_sample(dir);
  const std::string in = (dir / "sample.md2").string();
  CliResult r = run_cli({"bake-frames", in, "-o", (dir / "baked.md2").string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["format"], "md2");
  const md2::DecodeResult d = md2::decode(read_bytes(dir / "baked.md2"));
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.model->frames.size(), 55u);
  EXPECT_EQ(d.model->tris, md2::make_sample().model.tris);

  r = run_cli({"bake-frames", in, "-o", (dir / "flip.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const Bytes glb = read_bytes(dir / "flip.glb");
  ASSERT_GE(glb.size(), 12u);
  EXPECT_EQ(std::memcmp(glb.data(), "glTF", 4), 0);
  const Gltf g = Gltf::from_glb(glb);
  EXPECT_EQ(g.j["meshes"][0]["primitives"][0]["targets"].size(), 54u);  // the 55 baked frames less the base

  r = run_cli({"bake-frames", in, "--clip", "run", "-o", (dir / "g" / "flip.gltf").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "g" / "flip.gltf"));
  EXPECT_TRUE(fs::exists(dir / "g" / "flip.bin"));
  r = run_cli({"bake-frames", in, "--format", "gltf", "-o", (dir / "same.glb").string()});  // agreeing: fine
  EXPECT_EQ(r.code, 0) << r.err;
}

// -o x.obj is the OBJ sequence named after x in x's folder, as convert --all-frames -o x.obj.
TEST(BakeCli, ObjOutputNamesTheSequence) {
  const auto dir = temp_dir();
  write_sample(dir);
  const CliResult r =
      run_cli({"bake-frames", (dir / "sample.md2").string(), "-o", (dir / "seq" / "robot.obj").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(count_files(dir / "seq", ".obj"), 55u);
  EXPECT_TRUE(fs::exists(dir / "seq" / "robot_run_0004.obj"));
  EXPECT_FALSE(fs::exists(dir / "seq" / "robot.obj"));
  EXPECT_NE(read_text(dir / "seq" / "robot.mtl").find("map_Kd robot_skin.png"), std::string::npos);
  EXPECT_EQ(parse_obj(read_text(dir / "seq" / "robot_run_0004.obj")).mtllib, "robot.mtl");
}

TEST(BakeCli, FormatAndOutputThatDisagreeAreUsageErrors) {
  const auto dir = temp_dir();
  write_sample(dir);
  const std::string in = (dir / "sample.md2").string();
  CliResult r = run_cli({"bake-frames", in, "--format", "obj", "-o", (dir / "x.glb").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(
      r.err.find("--format obj conflicts with -o " + (dir / "x.glb").string() + ": its extension means --format gltf"),
      std::string::npos)
      << r.err;
  r = run_cli({"bake-frames", in, "--format", "md2", "-o", (dir / "x.gltf").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--format md2 conflicts with -o"), std::string::npos) << r.err;
  r = run_cli({"bake-frames", in, "--format", "gltf", "-o", (dir / "x.md2").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("its extension means --format md2"), std::string::npos) << r.err;
  for (const char* name : {"x.png", "x", "x.MD2x"}) {
    r = run_cli({"bake-frames", in, "-o", (dir / name).string()});
    EXPECT_EQ(r.code, 1) << name;
    EXPECT_NE(r.err.find("the output must end in .md2, .glb, .gltf or .obj"), std::string::npos) << r.err;
  }
  r = run_cli({"bake-frames", in, "-o", (dir / "x.glb").string(), "--out-dir", (dir / "o").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("excludes"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o"));
  for (const char* name : {"x.glb", "x.gltf", "x.md2", "x.png", "x"}) EXPECT_FALSE(fs::exists(dir / name)) << name;
}
