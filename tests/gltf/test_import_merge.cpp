// Several glTF files of one rig into one MD2 (issue 26): `convert idle.glb walk.glb run.glb -o
// tris.md2` gives one clip per file, named after it, whose frames are each file's own; files of
// different meshes are refused with IMPORT_RIG_MISMATCH and nothing is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/helpers.hpp"
#include "support/import_check.hpp"

namespace fs = std::filesystem;

namespace {

// The sample's clip `name` alone, as a file of its own (one animation, every frame a target,
// the sample's skin).
void write_move(const md2::Model& m, const std::string& clip, const fs::path& file) {
  const std::vector<md2::GltfSkin> skin = {{"skin", md2::encode_png(md2::to_rgba(md2::make_sample().skin))}};
  for (const md2::Clip& c : md2::make_clips(m, md2::ClipMode::automatic))
    if (c.name == clip) {
      const std::vector<md2::Clip> one = {c};
      md2test::write_bytes(file, md2::write_gltf(m, one, skin, {}).glb());
      return;
    }
  FAIL() << "the sample has no clip " << clip;
}

// The sample with only the frames of `moves` (its clip names), in that order, renamed as the
// files that hold them are (the first move's frames idle1, idle2, ...).
md2::Model moves_of(const md2::Model& m, const std::vector<std::pair<std::string, std::string>>& moves) {
  md2::Model out = m;
  out.frames.clear();
  const std::vector<md2::Clip> clips = md2::make_clips(m, md2::ClipMode::automatic);
  for (const auto& [clip, file] : moves)
    for (const md2::Clip& c : clips)
      if (c.name == clip)
        for (uint32_t f = c.first; f <= c.last; ++f) {
          out.frames.push_back(m.frames[f]);
          out.frames.back().name = file + std::to_string(f - c.first + 1);
        }
  return out;
}

TEST(ImportMerge, ThreeMovesOfOneRigAreOneMd2WithAClipEach) {
  const fs::path dir = md2test::temp_dir();
  const md2::Model m = md2::make_sample().model;
  write_move(m, "stand", dir / "idle.glb");
  write_move(m, "run", dir / "walk.glb");
  write_move(m, "attack", dir / "run.glb");
  const fs::path out = dir / "tris.md2";
  const md2test::CliResult r = md2test::run_cli({"convert", (dir / "idle.glb").string(), (dir / "walk.glb").string(),
                                                 (dir / "run.glb").string(), "-o", out.string(), "-v"});
  ASSERT_EQ(r.code, 0) << r.err;
  const md2::DecodeResult d = md2::decode(md2test::read_bytes(out));
  ASSERT_TRUE(d.ok());
  const std::vector<md2::Clip> clips = md2::make_clips(*d.model, md2::ClipMode::automatic);
  ASSERT_EQ(clips.size(), 3u);
  EXPECT_EQ(clips[0].name, "idle");
  EXPECT_EQ(clips[1].name, "walk");
  EXPECT_EQ(clips[2].name, "run");
  // Each clip's frames are that file's sample's frames, within the MD2's half steps.
  md2test::expect_same_model(moves_of(m, {{"stand", "idle"}, {"run", "walk"}, {"attack", "run"}}), *d.model, 1.0);
  for (const md2::EngineVerdict& e : d.engines) EXPECT_TRUE(e.draws()) << e.engine << ": " << e.reason;
  EXPECT_NE(r.err.find("3 clips"), std::string::npos) << r.err;
}

TEST(ImportMerge, TwoRigsAreRefusedAndNothingIsWritten) {
  const fs::path dir = md2test::temp_dir();
  const md2::Model m = md2::make_sample().model;
  write_move(m, "stand", dir / "idle.glb");
  const md2::Model other = md2test::tiny_model();
  md2test::write_bytes(dir / "other.glb",
                       md2::write_gltf(other, md2::make_clips(other, md2::ClipMode::automatic), {}, {}).glb());
  const fs::path out = dir / "tris.md2";
  const md2test::CliResult r =
      md2test::run_cli({"convert", (dir / "idle.glb").string(), (dir / "other.glb").string(), "-o", out.string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("error[IMPORT_RIG_MISMATCH]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("other.glb"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir / "tris.pcx"));
  // --out-dir keeps them apart: one MD2 each.
  const md2test::CliResult apart = md2test::run_cli(
      {"convert", (dir / "idle.glb").string(), (dir / "other.glb").string(), "--out-dir", (dir / "o").string()});
  EXPECT_EQ(apart.code, 0) << apart.err;
  EXPECT_TRUE(fs::exists(dir / "o" / "idle.md2"));
  EXPECT_TRUE(fs::exists(dir / "o" / "other.md2"));
}

md2::ImportedMesh quad(int clips) {
  md2::ImportedMesh q;
  q.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  q.indices = {0, 1, 2, 0, 2, 3};
  for (int c = 0; c < clips; ++c) {
    const auto f = static_cast<uint32_t>(q.frames.size());
    for (int k = 0; k < 2; ++k)
      q.frames.push_back({"", {{0, 0, 0}, {1, 0, 0}, {1, 1, static_cast<float>(c + k)}, {0, 1, 0}}, {}});
    q.clips.push_back({"clip" + std::to_string(c), f, f + 1, 10.0f, true});
  }
  return q;
}

TEST(ImportMerge, PartsFollowOneAnotherAndAnyDifferenceInTheMeshIsNamed) {
  std::vector<md2::ImportPart> parts;
  parts.push_back({quad(1), "idle.glb", "idle"});
  parts.push_back({quad(2), "moves.glb", "moves"});
  const md2::ImportResult r = md2::merge_imports(parts);
  ASSERT_TRUE(r.mesh);
  ASSERT_EQ(r.mesh->frames.size(), 6u);
  ASSERT_EQ(r.mesh->clips.size(), 3u);
  EXPECT_EQ(r.mesh->clips[0], (md2::Clip{"idle", 0, 1, 10.0f, true}));   // one clip: the file's stem
  EXPECT_EQ(r.mesh->clips[1], (md2::Clip{"clip0", 2, 3, 10.0f, true}));  // several: their own names
  EXPECT_EQ(r.mesh->clips[2], (md2::Clip{"clip1", 4, 5, 10.0f, true}));
  EXPECT_EQ(r.mesh->frames[5].positions[2].z, 2.0f);
  struct Case {
    const char* what;
    void (*change)(md2::ImportedMesh&);
  };
  const Case cases[] = {
      {"vertex count",
       [](md2::ImportedMesh& m) {
         m.texcoords.push_back({0, 0});
       }},
      {"triangle count", [](md2::ImportedMesh& m) { m.indices.resize(3); }},
      {"triangle 1's corners", [](md2::ImportedMesh& m) { m.indices[5] = 1; }},
      {"vertex 2's texcoord", [](md2::ImportedMesh& m) { m.texcoords[2].x = 0.5f; }},
  };
  for (const Case& c : cases) {
    std::vector<md2::ImportPart> two;
    two.push_back({quad(1), "a.glb", "a"});
    two.push_back({quad(1), "b.glb", "b"});
    c.change(two[1].mesh);
    const md2::ImportResult bad = md2::merge_imports(two);
    EXPECT_FALSE(bad.mesh) << c.what;
    ASSERT_EQ(bad.diagnostics.size(), 1u) << c.what;
    EXPECT_EQ(bad.diagnostics[0].code, md2::Code::IMPORT_RIG_MISMATCH);
    const std::string msg = md2::message(bad.diagnostics[0]);
    EXPECT_NE(msg.find(c.what), std::string::npos) << msg;
    EXPECT_NE(msg.find("b.glb"), std::string::npos) << msg;
  }
}

}  // namespace

namespace {

// Blender 3.4's OBJ animation export names its frames rs1.obj, rs2.obj, ... rs10.obj: no
// separator and no padding. Naming the first reads every following number that exists.
TEST(ImportCli, BlenderUnpaddedObjFramesAreOneSequence) {
  const fs::path dir = md2test::temp_dir();
  for (int f = 1; f <= 11; ++f)
    std::ofstream(dir / ("rs" + std::to_string(f) + ".obj"))
        << "o tri\nv 0 0 0\nv 1 0 0\nv 0 " << f << " 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";
  const fs::path out = dir / "rs.md2";
  const md2test::CliResult r = md2test::run_cli({"convert", (dir / "rs1.obj").string(), "-o", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const md2::DecodeResult d = md2::decode(md2test::read_bytes(out));
  ASSERT_TRUE(d.ok());
  ASSERT_EQ(d.model->frames.size(), 11u);
  EXPECT_EQ(d.model->frames[10].name, "rs11");
  // Frame k's third vertex is at glTF y = k + 1 (Quake z, 32 units a metre).
  const md2::Bounds b = md2::frame_bounds(d.model->frames[10]);
  EXPECT_NEAR(b.max.z, 11 * 32.0f, 0.5f);
}

}  // namespace
