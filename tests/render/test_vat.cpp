// Vertex animation textures: the layout, the texels against the bake formula,
// and the files of bake-frames --format vat read back independently
// (OpenImageIO for the textures, the tests' own glTF reader for the mesh,
// nlohmann for the JSON).
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <tuple>
#include <glm/geometric.hpp>

#include "support/gl.hpp"
#include "support/gltf_reader.hpp"
#include "support/helpers.hpp"
#include "support/pixels.hpp"
#include "support/shell.hpp"
#include "support/vat_files.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

glm::vec3 texel3(const std::vector<float>& t, std::size_t i) { return {t[i * 4], t[i * 4 + 1], t[i * 4 + 2]}; }

// Half float keeps 11 significant bits: a relative error of 2^-11 at most (and
// subnormals).
float half_tolerance(glm::vec3 p) {
  return std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}) * 0.00049f + 1e-7f;
}

float max_abs(glm::vec3 d) { return std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)}); }

// The bake's normal in glTF axes, or zero where the bake left it zero (repaired
// in the VAT).
glm::vec3 baked_normal(const md2::FloatFrame& f, uint32_t v) { return md2::gltf_direction(f.normals[v]); }

}  // namespace

TEST(Vat, LayoutWrapsAFrameOntoRowsPastTheMaximumWidth) {
  const md2::VatLayout one = md2::vat_layout(48, 55, 8192);
  EXPECT_EQ(one.width, 48u);
  EXPECT_EQ(one.rows_per_frame, 1u);
  EXPECT_EQ(one.height, 55u);
  EXPECT_FLOAT_EQ(one.texcoord(0).x, 0.5f / 48.0f);
  EXPECT_FLOAT_EQ(one.texcoord(47).y, 0.5f / 55.0f);
  const md2::VatLayout wrap = md2::vat_layout(48, 55, 37);
  EXPECT_EQ(wrap.width, 37u);
  EXPECT_EQ(wrap.rows_per_frame, 2u);
  EXPECT_EQ(wrap.height, 110u);
  EXPECT_FLOAT_EQ(wrap.texcoord(40).x, 3.5f / 37.0f);
  EXPECT_FLOAT_EQ(wrap.texcoord(40).y, 1.5f / 110.0f);
  EXPECT_EQ(wrap.texel(2, 40), (2u * 2u + 1u) * 37u + 3u);
}

TEST(Vat, TexelsAreTheBakedPositionsAndNormals) {
  const md2::Model m = md2::make_sample().model;
  const Bake b = bake(m, 30.0);
  for (const md2::VatMode mode : {md2::VatMode::absolute, md2::VatMode::offset}) {
    const md2::Vat vat = md2::make_vat(m, b.frames, {kScale, mode, 37});
    ASSERT_EQ(vat.layout.frames, b.frames.size());
    for (uint32_t f = 0; f < vat.layout.frames; ++f)
      for (uint32_t v = 0; v < m.num_xyz; ++v) {
        glm::vec3 want = vertex_at(b.frames[f], v);
        if (mode == md2::VatMode::offset) want -= vertex_at(b.frames[0], v);
        const std::size_t t = vat.layout.texel(f, v);
        EXPECT_LT(max_abs(texel3(vat.positions, t) - want), 1e-6f) << "frame " << f << " vertex " << v;
        const glm::vec3 n = texel3(vat.normals, t) * 2.0f - 1.0f;
        EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
        if (glm::length(baked_normal(b.frames[f], v)) > 0) {
          EXPECT_LT(max_abs(n - baked_normal(b.frames[f], v)), 1e-5f);
        }
      }
  }
}

TEST(Vat, BoundsAreTheStoredValuesExtremes) {
  const md2::Model m = md2::make_sample().model;
  const Bake b = bake(m, 30.0);
  for (const md2::VatMode mode : {md2::VatMode::absolute, md2::VatMode::offset}) {
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const md2::FloatFrame& f : b.frames)
      for (uint32_t v = 0; v < m.num_xyz; ++v) {
        const glm::vec3 p =
            vertex_at(f, v) - (mode == md2::VatMode::offset ? vertex_at(b.frames[0], v) : glm::vec3(0.0f));
        lo = glm::min(lo, p), hi = glm::max(hi, p);
      }
    const md2::Vat vat = md2::make_vat(m, b.frames, {kScale, mode, 8192});
    EXPECT_LT(max_abs(vat.min - lo), 1e-6f);
    EXPECT_LT(max_abs(vat.max - hi), 1e-6f);
  }
}

TEST(Vat, ALayoutPastTheLimitSaturatesAndHasNoTexels) {
  const md2::VatLayout huge = md2::vat_layout(4096, 3000000, 2);  // 2048 rows a frame
  EXPECT_EQ(huge.height, UINT32_MAX);
  const md2::Model m = md2::make_sample().model;
  const std::vector<md2::FloatFrame> frames(400, md2::decode_frame(m.frames[0]));
  const md2::Vat vat = md2::make_vat(m, frames, {kScale, md2::VatMode::absolute, 1});  // 48 x 400 rows
  EXPECT_GT(vat.layout.height, md2::kVatMaxSide);
  EXPECT_TRUE(vat.positions.empty());
  EXPECT_TRUE(vat.normals.empty());
}

TEST(Vat, QuantizedTexelsAreWithinHalfAStep) {
  const md2::Model m = md2::make_sample().model;
  const md2::Vat vat = md2::make_vat(m, bake(m, 30.0).frames, {});
  for (const uint32_t levels : {255u, 65535u}) {
    const std::vector<uint16_t> q = md2::vat_quantize(vat.positions, vat.min, vat.max, levels);
    const glm::vec3 step = (vat.max - vat.min) / static_cast<float>(levels);
    for (std::size_t i = 0; i < q.size(); ++i) {
      const int c = static_cast<int>(i % 4);
      if (c == 3) {
        EXPECT_EQ(q[i], levels);
        continue;
      }
      const float back = vat.min[c] + static_cast<float>(q[i]) * step[c];
      EXPECT_LE(std::fabs(back - vat.positions[i]), step[c] * 0.5f + 1e-6f) << i;
    }
  }
}

TEST(VatFiles, ExrHoldsEveryBakedFrameAndNormal) {
  const fs::path dir = temp_dir();
  const VatFiles vf = bake_vat(dir, {});
  ASSERT_TRUE(vf.ok) << vf.err;
  EXPECT_EQ(file_tree(dir / "out"), (std::vector<std::string>{"s.glb", "s_nrm.png", "s_pos.exr", "s_vat.json"}));
  const md2::Model m = md2::make_sample().model;
  const Bake b = bake(m, 30.0);
  const Texels pos = read_texels(dir / "out" / "s_pos.exr"), nrm = read_texels(dir / "out" / "s_nrm.png");
  const md2::VatLayout l = md2::vat_layout(m.num_xyz, static_cast<uint32_t>(b.frames.size()), 8192);
  ASSERT_EQ(pos.width, l.width);
  ASSERT_EQ(pos.height, l.height);
  for (uint32_t f = 0; f < l.frames; ++f)
    for (uint32_t v = 0; v < m.num_xyz; ++v) {
      const glm::vec3 want = vertex_at(b.frames[f], v);
      EXPECT_LE(max_abs(texel3(pos.texels, l.texel(f, v)) - want), half_tolerance(want)) << f << "/" << v;
      const glm::vec3 n = texel3(nrm.texels, l.texel(f, v)) * 2.0f - 1.0f;
      if (glm::length(baked_normal(b.frames[f], v)) > 0) {
        EXPECT_LE(max_abs(n - baked_normal(b.frames[f], v)), 1.0f / 127.0f);
      }
    }
}

TEST(VatFiles, PngTexelsAreWithinOneRemapStep) {
  const md2::Model m = md2::make_sample().model;
  const Bake b = bake(m, 30.0);
  for (const auto& [format, levels] : {std::pair{"png16", 65535.0f}, std::pair{"png8", 255.0f}}) {
    const fs::path dir = temp_dir() / format;
    const VatFiles vf = bake_vat(dir, {"--vat-format", format});
    ASSERT_TRUE(vf.ok) << vf.err;
    const Texels pos = read_texels(dir / "out" / "s_pos.png"), nrm = read_texels(dir / "out" / "s_nrm.png");
    const glm::vec3 min = json_bound(vf.json, "Min"), max = json_bound(vf.json, "Max");
    EXPECT_TRUE(vf.json["md2tool"]["remapped"].get<bool>());
    const md2::VatLayout l = md2::vat_layout(m.num_xyz, static_cast<uint32_t>(b.frames.size()), 8192);
    ASSERT_EQ(pos.height, l.height);
    const glm::vec3 step = (max - min) / levels;
    for (uint32_t f = 0; f < l.frames; ++f)
      for (uint32_t v = 0; v < m.num_xyz; ++v) {
        const glm::vec3 back = min + texel3(pos.texels, l.texel(f, v)) * (max - min);
        const glm::vec3 err = glm::abs(back - vertex_at(b.frames[f], v));
        EXPECT_TRUE(err.x <= step.x + 1e-6f && err.y <= step.y + 1e-6f && err.z <= step.z + 1e-6f)
            << format << " " << f << "/" << v;
        const glm::vec3 n = texel3(nrm.texels, l.texel(f, v)) * 2.0f - 1.0f;
        if (glm::length(baked_normal(b.frames[f], v)) > 0) {
          EXPECT_LE(max_abs(n - baked_normal(b.frames[f], v)), 1.0f / 127.0f);
        }
      }
  }
}

// Each vertex of the .glb finds its own texel through TEXCOORD_1: its frame-0
// texel is where the mesh has it (absolute) or zero (offset), also when frames
// wrap onto two rows.
TEST(VatFiles, MeshTexcoordsPointAtEachVertexsTexel) {
  for (const auto& args : {std::vector<std::string>{}, std::vector<std::string>{"--vat-max-width", "37"},
                           std::vector<std::string>{"--vat-mode", "offset", "--vat-max-width", "37"}}) {
    const fs::path dir = temp_dir() / std::to_string(args.size());
    const VatFiles vf = bake_vat(dir, args);
    ASSERT_TRUE(vf.ok) << vf.err;
    const bool offset = args.size() == 4;
    const Texels pos = read_texels(dir / "out" / "s_pos.exr");
    const VatGlb glb = read_vat_glb(dir / "out" / "s.glb");
    ASSERT_FALSE(glb.uv1.empty());
    EXPECT_EQ(glb.g.j["nodes"][0]["extras"], vf.json) << "the node's extras repeat the JSON";
    EXPECT_FALSE(glb.g.j.contains("animations"));
    EXPECT_FALSE(glb.g.j["meshes"][0]["primitives"][0].contains("targets"));
    const Bake b = bake(md2::make_sample().model, 30.0);
    const md2::FloatFrame& last = b.frames.back();
    const auto rows = vf.json["md2tool"]["rows_per_frame"].get<std::size_t>();
    for (std::size_t v = 0; v < glb.positions.size(); ++v) {
      const float cx = glb.uv1[v].x * static_cast<float>(pos.width), cy = glb.uv1[v].y * static_cast<float>(pos.height);
      EXPECT_NEAR(cx - std::floor(cx), 0.5f, 1e-3f);
      EXPECT_NEAR(cy - std::floor(cy), 0.5f, 1e-3f);
      const std::size_t t = static_cast<std::size_t>(cy) * pos.width + static_cast<std::size_t>(cx);
      const glm::vec3 want = offset ? glm::vec3(0.0f) : glb.positions[v];
      EXPECT_LE(max_abs(texel3(pos.texels, t) - want), half_tolerance(glb.positions[v])) << v;
      // The last frame through the same texel (plus the mesh in offset mode) is that vertex's
      // baked position: the glTF vertex at that column is the MD2 vertex of that column.
      const std::size_t t_last = t + (b.frames.size() - 1) * rows * pos.width;
      const glm::vec3 got = texel3(pos.texels, t_last) + (offset ? glb.positions[v] : glm::vec3(0.0f));
      const uint32_t xyz = (static_cast<uint32_t>(cy) % rows) * pos.width + static_cast<uint32_t>(cx);
      EXPECT_LE(max_abs(got - vertex_at(last, xyz)), 2.0f * half_tolerance(vertex_at(last, xyz))) << v;
    }
  }
}

TEST(VatFiles, JsonDescribesTheLayoutAndEveryClip) {
  const fs::path dir = temp_dir();
  const VatFiles vf = bake_vat(dir, {"--vat-max-width", "37"});
  ASSERT_TRUE(vf.ok) << vf.err;
  const Bake b = bake(md2::make_sample().model, 30.0);
  const nlohmann::json& j = vf.json;
  EXPECT_EQ(j["Frame Count"], b.frames.size());
  EXPECT_EQ(j["Houdini FPS"], 30.0);
  const nlohmann::json& m = j["md2tool"];
  EXPECT_EQ(m["schema"], "md2tool.vat/1");
  EXPECT_EQ(m["rows_per_frame"], 2);
  EXPECT_EQ(m["width"], 37);
  EXPECT_EQ(m["height"], 2 * b.frames.size());
  EXPECT_EQ(m["position_min"][1], j["Bound Min Y"]);
  EXPECT_EQ(m["files"]["position"], "s_pos.exr");
  ASSERT_EQ(m["clips"].size(), b.clips.size());
  std::size_t first = 0;
  for (std::size_t c = 0; c < b.clips.size(); ++c) {
    const nlohmann::json& jc = m["clips"][c];
    EXPECT_EQ(jc["name"], b.clips[c].name);
    EXPECT_EQ(jc["first_frame"], first);
    EXPECT_EQ(jc["first_row"], 2 * first);
    EXPECT_EQ(jc["frames"], b.clips[c].samples.size());
    EXPECT_EQ(jc["loop"], b.clips[c].loop);
    first += b.clips[c].samples.size();
  }
}

TEST(VatFiles, ATextureNoGpuSamplesIsRefusedAndNothingWritten) {
  const fs::path dir = temp_dir();
  const VatFiles vf = bake_vat(dir, {"--vat-max-width", "1"}, "300");  // 541 frames x 48 rows
  EXPECT_EQ(vf.code, 1);
  EXPECT_NE(vf.err.find("error[VAT_TOO_LARGE]"), std::string::npos) << vf.err;
  EXPECT_FALSE(fs::exists(dir / "out")) << "no folder left behind either";
  // Usage errors: -o a .glb, a folder, a prefix ending like a texture; --vat-* without vat.
  const std::string md2 = (dir / "sample.md2").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--format", "vat", "-o", (dir / "x.glb").string()},
        std::vector<std::string>{"--format", "vat", "-o", (dir / "out" / "").string()},
        std::vector<std::string>{"--format", "vat", "-o", (dir / "out" / "x.exr").string()},
        std::vector<std::string>{"--vat-format", "png8", "-o", (dir / "x.glb").string()}}) {
    std::vector<std::string> all = {"bake-frames", md2};
    all.insert(all.end(), args.begin(), args.end());
    const CliResult r = run_cli(all);
    EXPECT_EQ(r.code, 1) << args.back() << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_FALSE(fs::exists(dir / "x.glb"));
}

// png8 is written with libpng: no OpenImageIO, so it works without the module; EXR
// does not.
TEST(VatFiles, Png8NeedsNoModuleAndExrSaysItDoes) {
  const fs::path dir = temp_dir();
  write_sample(dir);
  const std::string tool = "MD2TOOL_IMAGEIO=" + q(dir / "missing.so") + " '" MD2TOOL_BINARY "' bake-frames " +
                           q(dir / "sample.md2") + " --format vat ";
  const Shell png = sh(tool + "--vat-format png8 -o " + q(dir / "png" / "s"));
  EXPECT_EQ(png.code, 0) << png.out;
  EXPECT_EQ(file_tree(dir / "png").size(), 4u);
  const Shell exr = sh(tool + "-o " + q(dir / "exr" / "s"));
  EXPECT_EQ(exr.code, 3) << exr.out;
  EXPECT_NE(exr.out.find("error[IMAGEIO_UNAVAILABLE]"), std::string::npos) << exr.out;
  EXPECT_FALSE(fs::exists(dir / "exr"));
}

TEST(VatFiles, APlayersWeaponGetsItsOwnSetFrameForFrame) {
  const fs::path dir = temp_dir();
  ASSERT_EQ(run_cli({"make-sample", "-q", "--player", "-o", dir.string()}).code, 0);
  const CliResult r = run_cli({"bake-frames", (dir / "players" / "robot").string(), "--format", "vat", "--vat-format",
                               "png8", "-o", (dir / "out" / "robot").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(
      file_tree(dir / "out"),
      (std::vector<std::string>{"robot.glb", "robot_nrm.png", "robot_pos.png", "robot_vat.json", "robot_weapon.glb",
                                "robot_weapon_nrm.png", "robot_weapon_pos.png", "robot_weapon_vat.json"}));
  const auto body = nlohmann::json::parse(read_text(dir / "out" / "robot_vat.json"))[0];
  const auto weapon = nlohmann::json::parse(read_text(dir / "out" / "robot_weapon_vat.json"))[0];
  EXPECT_EQ(body["Frame Count"], weapon["Frame Count"]);
  EXPECT_EQ(body["md2tool"]["clips"], weapon["md2tool"]["clips"]);
  // The sample's gun has the body's frame count, so it follows it frame for frame.
  const md2::Model gun = md2::make_sample().weapon;
  const Bake b = bake(gun, 30.0);
  const Texels pos = read_texels(dir / "out" / "robot_weapon_pos.png");
  const glm::vec3 min = json_bound(weapon, "Min"), max = json_bound(weapon, "Max"), step = (max - min) / 255.0f;
  const md2::VatLayout l = md2::vat_layout(gun.num_xyz, static_cast<uint32_t>(b.frames.size()), 8192);
  ASSERT_EQ(pos.height, l.height);
  for (uint32_t f = 0; f < l.frames; ++f)
    for (uint32_t v = 0; v < gun.num_xyz; ++v) {
      const glm::vec3 err = glm::abs(min + texel3(pos.texels, l.texel(f, v)) * (max - min) - vertex_at(b.frames[f], v));
      EXPECT_TRUE(err.x <= step.x + 1e-6f && err.y <= step.y + 1e-6f && err.z <= step.z + 1e-6f) << f << "/" << v;
    }
}

// ---------------------------------------------------------------------------------------------
// From the written files alone: the .glb (mesh, TEXCOORD_1, skin), the textures and the JSON,
// played through Renderer::render_vat's VAT shader, show what the baked frame shows as
// geometry, for frames and a halfway in-between (lerped in the shader).

namespace {

struct Played {
  VatGlb glb;
  Texels pos, nrm;
  nlohmann::json json;
};

Played read_played(const fs::path& prefix) {
  const nlohmann::json j = nlohmann::json::parse(read_text(prefix.string() + "_vat.json")).at(0);
  const fs::path dir = prefix.parent_path();
  const nlohmann::json& files = j["md2tool"]["files"];
  return {read_vat_glb(dir / files["mesh"].get<std::string>()), read_texels(dir / files["position"].get<std::string>()),
          read_texels(dir / files["normal"].get<std::string>()), j};
}

md2::Renderer::VatMesh vat_mesh(const Played& p, uint32_t a, uint32_t b, float t) {
  const nlohmann::json& m = p.json["md2tool"];
  md2::Renderer::VatMesh v;
  v.positions = p.glb.positions;
  v.normals = p.glb.normals;
  v.uv0 = p.glb.uv0;
  v.uv1 = p.glb.uv1;
  v.indices = p.glb.indices;
  v.skin = &p.glb.skin;
  v.width = m["width"];
  v.height = m["height"];
  v.rows_per_frame = m["rows_per_frame"];
  v.position_texels = p.pos.texels;
  v.normal_texels = p.nrm.texels;
  v.remapped = m["remapped"];
  v.min = json_bound(p.json, "Min");
  v.max = json_bound(p.json, "Max");
  v.offsets = m["mode"] == "offset";
  v.scale = m["units"]["metres_per_quake_unit"];
  v.frame_a = a, v.frame_b = b, v.t = t;
  return v;
}

// Frames 0, the middle and the last, and halfway from the middle to the next: IoU and colour.
void expect_plays_as_geometry(const fs::path& prefix, const md2::Model& m, double min_iou, double max_diff) {
  const Played p = read_played(prefix);
  const Bake b = bake(m, 30.0);
  ASSERT_EQ(p.json["Frame Count"], b.frames.size());
  std::vector<glm::vec3> fit;
  for (const md2::FloatFrame& f : b.frames) fit.insert(fit.end(), f.positions.begin(), f.positions.end());
  md2::RenderOptions o;
  o.width = o.height = 192;
  o.background = {0, 0, 0, 0};
  const auto n = static_cast<uint32_t>(b.frames.size()), mid = n / 2;
  for (const auto& [a, c, t] :
       {std::tuple{0u, 0u, 0.0f}, {mid, mid, 0.0f}, {n - 1, n - 1, 0.0f}, {mid, mid + 1, 0.5f}}) {
    const md2::FloatFrame pose = md2test::lerp_frames(b.frames[a], b.frames[c], t);
    const md2::Renderer::Mesh mesh{&m, &pose, &p.glb.skin};
    const md2::RgbaImage want = md2test::renderer()->render(std::span(&mesh, 1), std::span<const glm::vec3>(fit), o);
    const md2::RgbaImage got = md2test::renderer()->render_vat(vat_mesh(p, a, c, t), fit, o);
    const Match r = compare(got, want);
    std::printf("    %s frames %u..%u t=%.1f: IoU %.4f, mean |diff| %.3f\n", prefix.filename().c_str(), a, c, double(t),
                r.iou, r.mean_diff);
    EXPECT_GT(r.covered, std::size_t{o.width} * o.height / 20) << "the figure is in view";
    EXPECT_GE(r.iou, min_iou) << prefix << " frames " << a << ".." << c;
    EXPECT_LT(r.mean_diff, max_diff) << prefix << " frames " << a << ".." << c;
  }
}

}  // namespace

TEST(RenderVatFiles, TheSamplesFilesPlayTheBakedFrames) {
  if (!md2test::renderer()) GTEST_SKIP() << "no OpenGL context";
  const fs::path dir = temp_dir();
  const md2::Model m = md2::make_sample().model;
  for (const auto& [name, args] : {std::pair{"exr", std::vector<std::string>{}},
                                   std::pair{"png16", std::vector<std::string>{"--vat-format", "png16", "--vat-mode",
                                                                               "offset", "--vat-max-width", "37"}}}) {
    const VatFiles vf = bake_vat(dir / name, args);
    ASSERT_TRUE(vf.ok) << vf.err;
    expect_plays_as_geometry(dir / name / "out" / "s", m, 0.995, 1.0);
  }
}

TEST(RenderVatFiles, ACorpusPlayersFilesPlayTheBakedFrames) {
  const fs::path gekk = fs::path(MD2_CORPUS_DIR) / "adickin__Md2-Viewer/models-3/gekk";
  if (!fs::exists(gekk / "tris.md2")) GTEST_SKIP() << "../shared/corpus is absent: the corpus player is skipped";
  if (!md2test::renderer()) GTEST_SKIP() << "no OpenGL context";
  const fs::path dir = temp_dir();
  const CliResult r = run_cli(
      {"bake-frames", (gekk / "tris.md2").string(), "--format", "vat", "--rate", "30", "-o", (dir / "gekk").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const md2::DecodeResult d = md2::decode(read_bytes(gekk / "tris.md2"));
  ASSERT_TRUE(d.model);
  expect_plays_as_geometry(dir / "gekk", *d.model, 0.995, 1.5);
}
