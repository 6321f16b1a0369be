// glTF -> MD2 fitting (issue 26): a character over every engine's limits (3,120 vertices, 6,136
// triangles, a 1024x1024 texture, a UV seam, an animation that bends it) converts by default
// into an MD2 every engine draws; the reported error bounds what moved; --no-fit refuses it and
// --strict turns the fitting into errors.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "import/import_fit.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

constexpr int kRings = 60, kSegments = 52, kFrames = 8;
constexpr float kRadius = 12.0f, kHeight = 64.0f, kBend = 20.0f;

// Ring r, segment s (0..kSegments: the last column repeats the first's positions with s = 1,
// the UV seam) in frame f: a tube that bends sideways more the higher it is.
glm::vec3 tube_point(int r, int s, int f) {
  const float a = 2.0f * 3.14159265f * static_cast<float>(s % kSegments) / kSegments;
  const float z = kHeight * static_cast<float>(r) / (kRings - 1);
  const float bend =
      kBend * std::sin(3.14159265f * static_cast<float>(f) / (kFrames - 1)) * (z / kHeight) * (z / kHeight);
  return {kRadius * std::cos(a) + bend, kRadius * std::sin(a), z};
}

// The tube as an MD2-shaped model (one xyz per ring and segment, st on both sides of the seam)
// with float frames, written as glTF by md2tool's own writer: 1024x1024 skin, one clip.
Bytes tube_glb() {
  md2::Model m;
  m.skinwidth = m.skinheight = 1024;
  m.num_xyz = kRings * kSegments;
  for (int r = 0; r < kRings; ++r)
    for (int s = 0; s <= kSegments; ++s)
      m.st.push_back({static_cast<int16_t>(1024 * s / kSegments), static_cast<int16_t>(1023 * r / (kRings - 1))});
  const auto xyz = [](int r, int s) { return static_cast<uint16_t>(r * kSegments + s % kSegments); };
  const auto st = [](int r, int s) { return static_cast<uint16_t>(r * (kSegments + 1) + s); };
  for (int r = 0; r + 1 < kRings; ++r)
    for (int s = 0; s < kSegments; ++s) {
      m.tris.push_back({{xyz(r, s), xyz(r + 1, s), xyz(r, s + 1)}, {st(r, s), st(r + 1, s), st(r, s + 1)}});
      m.tris.push_back(
          {{xyz(r, s + 1), xyz(r + 1, s), xyz(r + 1, s + 1)}, {st(r, s + 1), st(r + 1, s), st(r + 1, s + 1)}});
    }
  std::vector<md2::FloatFrame> frames(kFrames);
  for (int f = 0; f < kFrames; ++f) {
    frames[f].name = "bend" + std::to_string(f + 1);
    for (int r = 0; r < kRings; ++r)
      for (int s = 0; s < kSegments; ++s) {
        frames[f].positions.push_back(tube_point(r, s, f));
        const float a = 2.0f * 3.14159265f * static_cast<float>(s) / kSegments;
        frames[f].normals.push_back({std::cos(a), std::sin(a), 0.0f});  // outward (the bend aside)
      }
  }
  md2::RgbaImage skin{1024, 1024, std::vector<uint8_t>(1024 * 1024 * 4, 200)};
  const std::vector<md2::Clip> clips = {{"bend", 0, kFrames - 1, 10.0f, true}};
  const std::vector<md2::GltfSkin> skins = {{"tube", md2::encode_png(skin)}};
  return md2::write_gltf_frames(m, frames, clips, skins, {}).glb();
}

const md2::EngineVerdict* not_drawn(const md2::DecodeResult& r) {
  for (const md2::EngineVerdict& e : r.engines)
    if (!e.draws()) return &e;
  return nullptr;
}

double reported_error(const std::string& err) {
  const std::string key = "the surface moved at most ";
  const std::size_t at = err.find(key);
  return at == std::string::npos ? -1.0 : std::stod(err.substr(at + key.size()));
}

// A character of many parts that share no position (garments, plates): kStrips strips of
// 2 x kStripLen vertices around a cylinder, each its own UV island, so every vertex is on an
// open border and the border-locked simplifier can remove none; the strips sway over the frames.
constexpr int kStrips = 120, kStripLen = 14, kSwayFrames = 6;

glm::vec3 strip_point(int strip, int k, int side, int f) {
  const float a = 2.0f * 3.14159265f * (static_cast<float>(strip) + 0.6f * static_cast<float>(side)) / kStrips;
  const float z = 4.0f * static_cast<float>(k);
  const float sway = 6.0f * std::sin(static_cast<float>(f)) * (z / 52.0f) * (z / 52.0f);
  return {20.0f * std::cos(a) + sway, 20.0f * std::sin(a), z};
}

md2::ImportedMesh strips_mesh() {
  md2::ImportedMesh m;
  m.frames.resize(kSwayFrames);
  for (int strip = 0; strip < kStrips; ++strip) {
    const auto first = static_cast<uint32_t>(m.texcoords.size());
    for (int k = 0; k < kStripLen; ++k)
      for (int side = 0; side < 2; ++side) {
        m.texcoords.push_back({(static_cast<float>(strip) + 0.8f * static_cast<float>(side)) / kStrips,
                               static_cast<float>(k) / kStripLen});
        for (int f = 0; f < kSwayFrames; ++f) {
          const glm::vec3 p = strip_point(strip, k, side, f);
          m.frames[f].positions.push_back(p);
          m.frames[f].normals.push_back(glm::normalize(glm::vec3(p.x, p.y, 0.0f)));  // outward
        }
      }
    for (uint32_t k = 0; k + 1 < kStripLen; ++k) {
      const uint32_t v = first + 2 * k;
      m.indices.insert(m.indices.end(), {v, v + 1, v + 2, v + 1, v + 3, v + 2});
    }
  }
  for (int f = 0; f < kSwayFrames; ++f) m.frames[f].name = "sway" + std::to_string(f + 1);
  return m;
}

// The mesh as glTF, by md2tool's own writer (an MD2-shaped model with float frames).
Bytes strips_glb() {
  const md2::ImportedMesh src = strips_mesh();
  md2::Model m;
  m.skinwidth = m.skinheight = 256;
  m.num_xyz = static_cast<uint32_t>(src.texcoords.size());
  for (const glm::vec2& uv : src.texcoords)
    m.st.push_back({static_cast<int16_t>(std::lround(uv.x * 256)), static_cast<int16_t>(std::lround(uv.y * 256))});
  for (std::size_t t = 0; t < src.indices.size(); t += 3) {
    const auto i = [&](std::size_t k) { return static_cast<uint16_t>(src.indices[t + k]); };
    m.tris.push_back({{i(0), i(2), i(1)}, {i(0), i(2), i(1)}});  // MD2 winding is clockwise
  }
  md2::RgbaImage skin{256, 256, std::vector<uint8_t>(256 * 256 * 4, 180)};
  const std::vector<md2::Clip> clips = {{"sway", 0, kSwayFrames - 1, 10.0f, true}};
  const std::vector<md2::GltfSkin> skins = {{"strips", md2::encode_png(skin)}};
  return md2::write_gltf_frames(m, src.frames, clips, skins, {}).glb();
}

// The distance from p to triangle abc, computed plainly: the plane when p projects inside,
// else the nearest of the three edges.
float point_triangle(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const auto segment = [&](glm::vec3 u, glm::vec3 v) {
    const float t = glm::clamp(glm::dot(p - u, v - u) / std::max(glm::dot(v - u, v - u), 1e-12f), 0.0f, 1.0f);
    return glm::distance(p, u + t * (v - u));
  };
  const glm::vec3 n = glm::cross(b - a, c - a);
  const float len = glm::length(n);
  if (len > 1e-9f) {
    const glm::vec3 q = p - glm::dot(p - a, n / len) * (n / len);
    const bool inside = glm::dot(glm::cross(b - a, q - a), n) >= 0 && glm::dot(glm::cross(c - b, q - b), n) >= 0 &&
                        glm::dot(glm::cross(a - c, q - c), n) >= 0;
    if (inside) return glm::distance(p, q);
  }
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

}  // namespace

// Parts that share no position leave every vertex on a border: fitting frees the borders, and
// the reported error bounds how far every source vertex lies from the MD2's surface in every
// frame; every engine draws the result.
TEST(ImportFit, ACharacterOfManyPartsIsFittedWithItsBordersFree) {
  const fs::path dir = temp_dir();
  write_bytes(dir / "strips.glb", strips_glb());
  const CliResult r = run_cli({"convert", (dir / "strips.glb").string(), "-o", (dir / "tris.md2").string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("(borders locked stopped at "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("; fitted with borders free)"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
  EXPECT_EQ(j["fit"]["fit_steps"], 2);
  EXPECT_GT(j["fit"]["borders_locked_vertices"].get<double>(), 2002);
  const md2::DecodeResult d = md2::decode(read_bytes(dir / "tris.md2"));
  ASSERT_TRUE(d.ok());
  const md2::EngineVerdict* bad = not_drawn(d);
  EXPECT_EQ(bad, nullptr) << (bad ? std::string(bad->engine) + ": " + bad->reason : "");
  const double error = reported_error(r.err);
  ASSERT_GT(error, 0.0) << r.err;
  const md2::Model& m = *d.model;
  ASSERT_EQ(m.frames.size(), static_cast<std::size_t>(kSwayFrames));
  for (int f = 0; f < kSwayFrames; ++f) {
    const md2::Frame& fr = m.frames[static_cast<std::size_t>(f)];
    const float step = std::max({fr.scale[0], fr.scale[1], fr.scale[2]});  // the MD2's own rounding
    struct Tri {
      glm::vec3 a, b, c, lo, hi;
    };
    std::vector<Tri> tris;
    for (const md2::Triangle& t : m.tris) {
      const glm::vec3 a = md2::position(fr, t.xyz[0]), b = md2::position(fr, t.xyz[1]), c = md2::position(fr, t.xyz[2]);
      tris.push_back({a, b, c, glm::min(a, glm::min(b, c)), glm::max(a, glm::max(b, c))});
    }
    double worst = 0;
    for (int strip = 0; strip < kStrips; strip += 5)  // a sample of the strips, every vertex of each
      for (int k = 0; k < kStripLen; ++k)
        for (int side = 0; side < 2; ++side) {
          const glm::vec3 p = strip_point(strip, k, side, f);
          float nearest = INFINITY;
          for (const Tri& t : tris)  // a triangle whose box is farther than the nearest cannot be nearer
            if (glm::distance(p, glm::clamp(p, t.lo, t.hi)) < nearest)
              nearest = std::min(nearest, point_triangle(p, t.a, t.b, t.c));
          worst = std::max<double>(worst, nearest);
        }
    EXPECT_LE(worst, error + step) << "frame " << f;
  }
}

// The steps in turn: a target only the sloppy simplifier reaches is reached by it; one nothing
// reaches is refused with every step's figures.
TEST(ImportFit, EachStepIsTriedOnlyWhenTheOneBeforeCannotFit) {
  const std::vector<std::string> all = {"quake2", "yamagi", "q2pro"};
  md2::EngineLimits l = md2::engine_limits(all);
  md2::ImportedMesh mesh = strips_mesh();
  l.max_xyz = 2;  // not one triangle: every step is tried, and how far each gets is kept
  bool fits = true;
  md2::MeshFit f = md2::fit_mesh(mesh, l, fits);
  EXPECT_FALSE(fits);
  ASSERT_EQ(f.steps.size(), 3u);
  for (const md2::FitStep& s : f.steps) EXPECT_FALSE(s.fitted) << md2::to_string(s.kind);
  const uint32_t locked = f.steps[0].counts.xyz, free = f.steps[1].counts.xyz, sloppy = f.steps[2].counts.xyz;
  EXPECT_EQ(locked, static_cast<uint32_t>(kStrips * kStripLen * 2)) << "every vertex is on a border";
  ASSERT_LT(free, locked);
  ASSERT_GT(sloppy, 0u);
  ASSERT_LT(sloppy, free);
  // A target between the sloppy floor and the free one: only the last step reaches it.
  mesh = strips_mesh();
  l.max_xyz = sloppy;
  f = md2::fit_mesh(mesh, l, fits);
  ASSERT_TRUE(fits);
  ASSERT_EQ(f.steps.size(), 3u);
  EXPECT_EQ(f.steps.back().kind, md2::FitStepKind::sloppy);
  EXPECT_TRUE(f.steps.back().fitted);
  EXPECT_LE(f.after.xyz, l.max_xyz);
  EXPECT_EQ(f.max_error, f.steps.back().max_error);
}

TEST(ImportFit, AModelOverEveryLimitIsFittedForEveryEngine) {
  const fs::path dir = temp_dir();
  write_bytes(dir / "tube.glb", tube_glb());
  const CliResult r = run_cli({"convert", (dir / "tube.glb").string(), "-o", (dir / "tris.md2").string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning[IMPORT_FIT_MESH]: the mesh is simplified from 6136 triangles and 3120 vertices"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("in any frame (fitted with borders locked)"), std::string::npos) << r.err;  // the first step
  EXPECT_NE(r.err.find("warning[IMPORT_FIT_SKIN]: the skin is scaled from 1024x1024 to 480x480"), std::string::npos)
      << r.err;
  const md2::DecodeResult d = md2::decode(read_bytes(dir / "tris.md2"));
  ASSERT_TRUE(d.ok());
  const md2::EngineVerdict* bad = not_drawn(d);
  EXPECT_EQ(bad, nullptr) << (bad ? std::string(bad->engine) + ": " + bad->reason : "");
  const md2::Model& m = *d.model;
  EXPECT_EQ(m.skinwidth, 480);
  EXPECT_EQ(m.skinheight, 480);
  EXPECT_LE(m.num_xyz, 2002u);
  EXPECT_EQ(m.frames.size(), static_cast<std::size_t>(kFrames));
  // --json carries the figures the message gives.
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
  EXPECT_EQ(j["fit"]["triangles_before"], 6136);
  EXPECT_EQ(j["fit"]["vertices_after"], m.num_xyz);
  EXPECT_EQ(j["fit"]["skin_width"], 480);
  const double error = reported_error(r.err);
  ASSERT_GT(error, 0.0) << r.err;
  EXPECT_NEAR(j["fit"]["max_error"].get<double>(), error, 0.01);

  // Every frame's vertices are the source's vertices at that frame, within the MD2's step: the
  // simplification keeps vertices, it does not move them.
  for (std::size_t f = 0; f < m.frames.size(); ++f) {
    const md2::Frame& fr = m.frames[f];
    const float step = std::max({fr.scale[0], fr.scale[1], fr.scale[2]});
    for (uint32_t v = 0; v < m.num_xyz; v += 7) {
      const glm::vec3 p = md2::position(fr, v);
      float nearest = INFINITY;
      for (int ring = 0; ring < kRings; ++ring)
        for (int s = 0; s < kSegments; ++s)
          nearest = std::min(nearest, glm::distance(p, tube_point(ring, s, static_cast<int>(f))));
      ASSERT_LE(nearest, step) << "frame " << f << " vertex " << v;
    }
  }
  // The seam is kept: vertices with their st on both sides of it (s = 0 and s = skinwidth).
  std::map<uint16_t, std::set<int16_t>> s_of;
  for (const md2::Triangle& t : m.tris)
    for (int k = 0; k < 3; ++k) s_of[t.xyz[k]].insert(m.st[t.st[k]].s);
  std::size_t seam = 0;
  for (const auto& [xyz, s] : s_of) seam += s.count(0) && s.count(480);
  EXPECT_GT(seam, 10u) << "seam vertices with both st";
}

TEST(ImportFit, NoFitRefusesAndStrictMakesTheFittingAnError) {
  const fs::path dir = temp_dir();
  write_bytes(dir / "tube.glb", tube_glb());
  const CliResult no_fit =
      run_cli({"convert", (dir / "tube.glb").string(), "--no-fit", "-o", (dir / "a.md2").string()});
  EXPECT_EQ(no_fit.code, 2);
  EXPECT_NE(no_fit.err.find("error[IMPORT_ENGINE_REFUSES]"), std::string::npos) << no_fit.err;
  EXPECT_FALSE(fs::exists(dir / "a.md2"));
  const CliResult strict =
      run_cli({"convert", (dir / "tube.glb").string(), "--strict", "-o", (dir / "b.md2").string()});
  EXPECT_EQ(strict.code, 2);
  EXPECT_NE(strict.err.find("error[IMPORT_FIT_MESH]"), std::string::npos) << strict.err;
  EXPECT_NE(strict.err.find("error[IMPORT_FIT_SKIN]"), std::string::npos) << strict.err;
  EXPECT_FALSE(fs::exists(dir / "b.md2"));
}

TEST(ImportFit, TighterTargetsAndOneEngine) {
  const fs::path dir = temp_dir();
  write_bytes(dir / "tube.glb", tube_glb());
  const CliResult r =
      run_cli({"convert", (dir / "tube.glb").string(), "--max-triangles", "1000", "-o", (dir / "light.md2").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const md2::DecodeResult d = md2::decode(read_bytes(dir / "light.md2"));
  ASSERT_TRUE(d.ok());
  EXPECT_LE(d.model->tris.size(), 1000u);
  // q2pro alone takes skins up to 8192: the texture keeps its size; its vertex limit is 2048.
  const CliResult q =
      run_cli({"convert", (dir / "tube.glb").string(), "--engines", "q2pro", "-o", (dir / "q.md2").string()});
  ASSERT_EQ(q.code, 0) << q.err;
  const md2::DecodeResult dq = md2::decode(read_bytes(dir / "q.md2"));
  ASSERT_TRUE(dq.ok());
  EXPECT_EQ(dq.model->skinwidth, 1024);
  EXPECT_GT(dq.model->num_xyz, 2002u) << "as many vertices as q2pro takes, near its 2048";
  EXPECT_LE(dq.model->num_xyz, 2048u);
  EXPECT_EQ(q.err.find("IMPORT_FIT_SKIN"), std::string::npos) << q.err;
}

TEST(ImportFit, TooManyFramesAreRefusedNamingTheWayOut) {
  md2::ImportedMesh mesh;
  mesh.texcoords = {{0, 0}, {1, 0}, {0, 1}};
  mesh.indices = {0, 1, 2};
  mesh.frames.assign(1500, md2::FloatFrame{"f", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}});
  const std::vector<std::string> all = {"quake2", "yamagi", "q2pro"};
  const md2::EngineLimits l = md2::engine_limits(all);
  EXPECT_EQ(l.max_frames, 1024u);
  EXPECT_EQ(l.max_xyz, 2002u);
  EXPECT_EQ(l.max_tris, 6144u);
  EXPECT_EQ(l.max_skin_height, 480);
  const std::vector<std::string> yamagi = {"yamagi"};
  EXPECT_EQ(md2::engine_limits(yamagi).max_xyz, 2048u);
  EXPECT_EQ(md2::engine_limits(yamagi).max_frames, UINT32_MAX);
  bool fits = false;
  const md2::MeshFit f = md2::fit_mesh(mesh, l, fits);
  EXPECT_TRUE(fits);
  EXPECT_FALSE(f.changed);
  // The command refuses before building anything, and says how to sample fewer.
  md2tool::ConvertOptions o;
  const std::optional<md2::Diagnostic> d = md2tool::check_frames(mesh, md2tool::fit_plan(o));
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->code, md2::Code::IMPORT_FIT_FRAMES);
  EXPECT_EQ(d->severity, md2::Severity::error);
  EXPECT_NE(md2::code_info(d->code).repair.find("--fps"), std::string_view::npos);
  o.engines = {"yamagi"};
  EXPECT_FALSE(md2tool::check_frames(mesh, md2tool::fit_plan(o)).has_value()) << "Yamagi has no frame limit";
}

// A flat-shaded export (Blender's default for a box) splits every corner by its normal: four or
// more copies of each position, which meshoptimizer's simplifier would lock. Fitting welds the
// copies that share position and texcoord first, so the model still fits, the normals summed.
TEST(ImportFit, AnExportSplitAtEveryCornerStillFits) {
  const md2::ImportResult r = md2::import_gltf(tube_glb(), nullptr, nullptr, {});
  ASSERT_TRUE(r.mesh);
  const md2::ImportedMesh& welded = *r.mesh;
  md2::ImportedMesh split;
  split.frames.resize(welded.frames.size());
  for (std::size_t t = 0; t < welded.indices.size(); t += 3) {
    for (std::size_t f = 0; f < welded.frames.size(); ++f) {
      const std::vector<glm::vec3>& p = welded.frames[f].positions;
      const uint32_t* c = &welded.indices[t];
      const glm::vec3 n = glm::normalize(glm::cross(p[c[1]] - p[c[0]], p[c[2]] - p[c[0]]));
      for (int k = 0; k < 3; ++k) split.frames[f].positions.push_back(p[c[k]]), split.frames[f].normals.push_back(n);
    }
    for (int k = 0; k < 3; ++k) {
      split.texcoords.push_back(welded.texcoords[welded.indices[t + k]]);
      split.indices.push_back(static_cast<uint32_t>(split.indices.size()));
    }
  }
  const md2::MeshCounts before = md2::mesh_counts(split);
  EXPECT_EQ(before.xyz, md2::mesh_counts(welded).xyz) << "the copies weld back into the same MD2 vertices";
  const std::vector<std::string> all = {"quake2", "yamagi", "q2pro"};
  const md2::EngineLimits l = md2::engine_limits(all);
  bool fits = false;
  const md2::MeshFit f = md2::fit_mesh(split, l, fits);
  ASSERT_TRUE(fits) << "stopped at " << md2::mesh_counts(split).tris << " triangles";
  EXPECT_TRUE(f.changed);
  EXPECT_LE(f.after.xyz, l.max_xyz);
  EXPECT_GT(f.after.xyz, l.max_xyz * 9 / 10) << "as many vertices as fit, not far fewer";
  // One copy is left of each (position, texcoord), with the sum of its copies' normals.
  EXPECT_EQ(split.texcoords.size(), static_cast<std::size_t>(f.after.corners));
}
