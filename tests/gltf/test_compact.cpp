// Compact glTF (--quantize, --compress meshopt): the output is decoded independently — the
// EXT_meshopt_compression views with meshoptimizer's own decoder, the accessors with the test
// reader — and every frame's every vertex is checked against the MD2 within its error budget
// (half of that frame's scale per axis).
#include <gtest/gtest.h>
#include <draco/compression/decode.h>
#include <meshoptimizer.h>

#include <glm/common.hpp>

#include <cmath>
#include <filesystem>
#include <map>

#include "support/gltf_reader.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

// Replaces every EXT_meshopt_compression view by its decoded bytes, appended to the binary
// chunk, as a client that supports the extension would see it.
Gltf decompress(Gltf g) {
  std::vector<std::byte> bin = g.bin;
  const std::vector<std::byte> compressed = g.bin;
  for (auto& bv : g.j["bufferViews"]) {
    if (!bv.contains("extensions") || !bv["extensions"].contains("EXT_meshopt_compression")) continue;
    const auto& e = bv["extensions"]["EXT_meshopt_compression"];
    const std::size_t count = e["count"], stride = e["byteStride"], offset = e.value("byteOffset", std::size_t{0});
    const std::size_t length = e["byteLength"];
    EXPECT_EQ(e["buffer"], 0);
    EXPECT_EQ(bv["buffer"], 1) << "the view's own place is the fallback buffer";
    EXPECT_EQ(bv["byteLength"].get<std::size_t>(), count * stride);
    std::vector<unsigned char> out(count * stride);
    const auto* src = reinterpret_cast<const unsigned char*>(compressed.data() + offset);
    int rc = 0;
    if (e["mode"] == "TRIANGLES") {
      rc = meshopt_decodeIndexBuffer(out.data(), count, stride, src, length);
    } else {
      EXPECT_EQ(e["mode"], "ATTRIBUTES");
      rc = meshopt_decodeVertexBuffer(out.data(), count, stride, src, length);
      if (e.value("filter", std::string("NONE")) == "OCTAHEDRAL") meshopt_decodeFilterOct(out.data(), count, stride);
    }
    EXPECT_EQ(rc, 0) << "meshopt decode failed";
    while (bin.size() % 4) bin.push_back(std::byte{0});
    bv["buffer"] = 0;
    bv["byteOffset"] = bin.size();
    bv.erase("extensions");
    const auto* o = reinterpret_cast<const std::byte*>(out.data());
    bin.insert(bin.end(), o, o + out.size());
  }
  g.bin = std::move(bin);
  return g;
}

struct Check {
  std::size_t vertices = 0, frames_checked = 0;
  double worst_ratio = 0;  // the largest error over its budget
};

// Every glTF vertex follows one MD2 vertex through every frame within the budget: base plus
// the frame's target, through the node's dequantisation, against byte * scale + translate.
Check check_against_md2(const Gltf& g, const md2::Model& m, float scale) {
  Check c;
  const auto& node = g.j["nodes"][0];
  std::array<double, 3> t{0, 0, 0}, s{1, 1, 1};
  if (node.contains("translation"))
    for (int k = 0; k < 3; ++k) t[k] = node["translation"][k];
  if (node.contains("scale"))
    for (int k = 0; k < 3; ++k) s[k] = node["scale"][k];
  const auto& prim = g.j["meshes"][0]["primitives"][0];
  const std::vector<double> base = g.read(prim["attributes"]["POSITION"]);
  const std::size_t nv = base.size() / 3;
  c.vertices = nv;
  // Frame name -> target (the names are unique in the models checked here).
  std::map<std::string, std::size_t> target_of;
  const auto& names = g.j["meshes"][0]["extras"]["targetNames"];
  for (std::size_t i = 0; i < names.size(); ++i) target_of[names[i]] = i;
  std::vector<std::vector<double>> deltas;
  for (const auto& tg : prim["targets"]) deltas.push_back(g.read(tg["POSITION"]));

  const auto decoded = [&](std::size_t frame, std::size_t v) {
    glm::dvec3 p(base[3 * v], base[3 * v + 1], base[3 * v + 2]);
    const auto it = target_of.find(m.frames[frame].name);
    if (frame != 0 && it != target_of.end())
      for (int k = 0; k < 3; ++k) p[k] += deltas[it->second][3 * v + static_cast<std::size_t>(k)];
    return glm::dvec3(t[0] + s[0] * p.x, t[1] + s[1] * p.y, t[2] + s[2] * p.z) / static_cast<double>(scale);
  };
  // The worst error over budget of glTF vertex v against MD2 vertex x, over every frame.
  const auto ratio = [&](std::size_t v, uint32_t x, double stop) {
    double worst = 0;
    for (std::size_t f = 0; f < m.frames.size() && worst <= stop; ++f) {
      const glm::dvec3 exact = glm::dvec3(md2::gltf_direction(md2::position(m.frames[f], x)));
      const glm::dvec3 budget = glm::dvec3(md2::gltf_direction(glm::abs(m.frames[f].scale))) * 0.5;
      const glm::dvec3 got = decoded(f, v);
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(got[k] - exact[k]) / budget[k]);
    }
    return worst;
  };
  for (std::size_t v = 0; v < nv; ++v) {
    double best = 1e30;
    for (uint32_t x = 0; x < m.num_xyz; ++x) best = std::min(best, ratio(v, x, best));
    c.worst_ratio = std::max(c.worst_ratio, best);
  }
  c.frames_checked = m.frames.size();
  return c;
}

// Draco's decoder over a KHR_draco_mesh_compression view: the positions (by attribute unique
// id) and the face count.
std::unique_ptr<draco::Mesh> draco_decode(const std::byte* data, std::size_t size) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data), size);
  draco::Decoder decoder;
  auto r = decoder.DecodeMeshFromBuffer(&buffer);
  EXPECT_TRUE(r.ok()) << r.status().error_msg_string();
  return r.ok() ? std::move(r).value() : nullptr;
}
std::vector<double> decode_draco_positions(const std::byte* data, std::size_t size, int unique_id) {
  const auto mesh = draco_decode(data, size);
  std::vector<double> out;
  if (!mesh) return out;
  const draco::PointAttribute* a = mesh->GetAttributeByUniqueId(static_cast<uint32_t>(unique_id));
  EXPECT_NE(a, nullptr);
  if (!a) return out;
  for (draco::PointIndex p(0); p < mesh->num_points(); ++p) {
    float v[3];
    a->GetMappedValue(p, v);
    out.insert(out.end(), {v[0], v[1], v[2]});
  }
  return out;
}
std::size_t draco_face_count(const std::byte* data, std::size_t size) {
  const auto mesh = draco_decode(data, size);
  return mesh ? mesh->num_faces() : 0;
}

md2::Model frames_with_unique_names(md2::Model m) {
  for (std::size_t f = 0; f < m.frames.size(); ++f) m.frames[f].name = "f" + std::to_string(f);
  return m;
}

}  // namespace

TEST(Compact, MeshoptOutputDecodesWithinTheBudget) {
  const auto dir = temp_dir();
  write_sample(dir);
  for (const char* mode : {"--quantize", "meshopt"}) {
    SCOPED_TRACE(mode);
    const fs::path out = dir / (std::string(mode[0] == '-' ? "q" : "m") + ".glb");
    std::vector<std::string> args = {"convert", (dir / "sample.md2").string(), "-o", out.string()};
    if (mode[0] == '-')
      args.push_back(mode);
    else
      args.insert(args.end(), {"--compress", mode});
    const CliResult r = run_cli(args);
    ASSERT_EQ(r.code, 0) << r.err;
    Gltf g = Gltf::from_glb(read_bytes(out));
    const auto& req = g.j["extensionsRequired"];
    EXPECT_NE(std::find(req.begin(), req.end(), "KHR_mesh_quantization"), req.end());
    if (mode[0] != '-') {
      EXPECT_NE(std::find(req.begin(), req.end(), "EXT_meshopt_compression"), req.end());
      ASSERT_EQ(g.j["buffers"].size(), 2u);
      EXPECT_FALSE(g.j["buffers"][1].contains("uri"));
      EXPECT_EQ(g.j["buffers"][1]["extensions"]["EXT_meshopt_compression"]["fallback"], true);
      g = decompress(std::move(g));
    }
    const auto& prim = g.j["meshes"][0]["primitives"][0];
    EXPECT_EQ(g.j["accessors"][prim["attributes"]["POSITION"].get<int>()]["componentType"], 5122);  // int16
    EXPECT_EQ(g.j["accessors"][prim["attributes"]["NORMAL"].get<int>()]["componentType"], 5120);    // int8
    EXPECT_EQ(g.j["accessors"][prim["attributes"]["TEXCOORD_0"].get<int>()]["componentType"], 5123);
    const md2::Model m = md2::make_sample().model;
    const Check c = check_against_md2(g, m, 1.0f / 32.0f);
    EXPECT_EQ(c.frames_checked, m.frames.size());
    EXPECT_LE(c.worst_ratio, 1.0) << "a decoded position is outside half of its frame's MD2 step";
    // Normals decode to unit length (the octahedral filter included).
    const std::vector<double> n = g.read(prim["attributes"]["NORMAL"]);
    for (std::size_t v = 0; v + 2 < n.size(); v += 3)
      EXPECT_NEAR(std::sqrt(n[v] * n[v] + n[v + 1] * n[v + 1] + n[v + 2] * n[v + 2]), 1.0, 0.02);
  }
}

TEST(Compact, BudgetHoldsForFramesOfDifferentScales) {
  // Frames whose scales differ tenfold: the step follows the finest, and every frame stays
  // within its own budget.
  md2::Model m = frames_with_unique_names(md2::make_sample().model);
  for (std::size_t f = 0; f < m.frames.size(); ++f) {
    const float k = f % 3 == 0 ? 0.1f : f % 3 == 1 ? 1.0f : 0.37f;
    m.frames[f].scale *= k;
  }
  md2::GltfOptions o;
  o.compression = md2::GltfCompression::meshopt;
  const md2::GltfOutput out = md2::write_gltf(m, md2::make_clips(m, md2::ClipMode::automatic), {}, o);
  EXPECT_LE(out.stats.max_error_ratio, 1.0);
  EXPECT_EQ(out.stats.over_budget, 0u);
  const Gltf g = decompress(Gltf::from_glb(out.glb()));
  EXPECT_LE(check_against_md2(g, m, o.scale).worst_ratio, 1.0);
}

TEST(Compact, DroppingTargetNormalsKeepsPositions) {
  const md2::Model m = md2::make_sample().model;
  md2::GltfOptions o;
  o.compression = md2::GltfCompression::meshopt;
  const md2::GltfOutput keep = md2::write_gltf(m, md2::make_clips(m, md2::ClipMode::automatic), {}, o);
  o.target_normals = false;
  const md2::GltfOutput drop = md2::write_gltf(m, md2::make_clips(m, md2::ClipMode::automatic), {}, o);
  EXPECT_LT(drop.glb().size(), keep.glb().size());
  const Gltf g = decompress(Gltf::from_glb(drop.glb()));
  for (const auto& t : g.j["meshes"][0]["primitives"][0]["targets"]) EXPECT_FALSE(t.contains("NORMAL"));
  EXPECT_LE(check_against_md2(g, m, o.scale).worst_ratio, 1.0);
}

TEST(Compact, CorpusPlayerWithinBudgetAndSmaller) {
  const fs::path faerie = fs::path(MD2_CORPUS_DIR) / "assimp__assimp/test/models/MD2/faerie.md2";
  if (!fs::exists(faerie)) GTEST_SKIP() << "../shared/corpus is absent: " << faerie << " not checked";
  const md2::DecodeResult r = md2::decode(read_bytes(faerie));
  ASSERT_TRUE(r.ok());
  const md2::Model m = frames_with_unique_names(*r.model);
  md2::GltfOptions o;
  const auto clips = md2::make_clips(m, md2::ClipMode::automatic);
  const std::size_t plain = md2::write_gltf(m, clips, {}, o).glb().size();
  o.compression = md2::GltfCompression::meshopt;
  const md2::GltfOutput out = md2::write_gltf(m, clips, {}, o);
  EXPECT_EQ(out.stats.over_budget, 0u);
  EXPECT_LT(out.glb().size() * 3, plain) << "meshopt output should be under a third of the float output";
  const Check c = check_against_md2(decompress(Gltf::from_glb(out.glb())), m, o.scale);
  EXPECT_EQ(c.frames_checked, 198u);
  EXPECT_LE(c.worst_ratio, 1.0);
}

// Draco, decoded with Draco's own decoder: a static frame, every point within that frame's
// budget of an MD2 vertex, every triangle kept; with morph targets it is refused with a flag.
TEST(Compact, DracoStaticFrameDecodesWithinTheBudget) {
  const md2::Model m = md2::make_sample().model;
  const uint32_t f = 7;
  md2::Model one = m;
  one.frames = {m.frames[f]};
  md2::GltfOptions o;
  o.compression = md2::GltfCompression::draco;
  const md2::GltfOutput out = md2::write_gltf(one, {}, {}, o);
  ASSERT_FALSE(out.stats.draco_skipped);
  const Gltf g = Gltf::from_glb(out.glb());
  const auto& prim = g.j["meshes"][0]["primitives"][0];
  ASSERT_TRUE(prim.contains("extensions"));
  const auto& ext = prim["extensions"]["KHR_draco_mesh_compression"];
  const auto& bv = g.j["bufferViews"][ext["bufferView"].get<std::size_t>()];
  const std::byte* data = g.view_data(ext["bufferView"], 0);
  const std::vector<double> decoded_positions =
      decode_draco_positions(data, bv["byteLength"], ext["attributes"]["POSITION"]);
  const std::size_t points = decoded_positions.size() / 3;
  EXPECT_EQ(points, g.j["accessors"][prim["attributes"]["POSITION"].get<int>()]["count"].get<std::size_t>());
  EXPECT_EQ(draco_face_count(data, bv["byteLength"]) * 3,
            g.j["accessors"][prim["indices"].get<int>()]["count"].get<std::size_t>());
  EXPECT_EQ(draco_face_count(data, bv["byteLength"]), m.tris.size());
  const glm::dvec3 budget = glm::dvec3(md2::gltf_direction(glm::abs(m.frames[f].scale))) * 0.5;
  for (std::size_t p = 0; p < points; ++p) {
    double best = 1e30;
    for (uint32_t x = 0; x < m.num_xyz; ++x) {
      const glm::dvec3 exact(md2::gltf_direction(md2::position(m.frames[f], x)));
      double worst = 0;
      for (int k = 0; k < 3; ++k)
        worst = std::max(
            worst, std::fabs(decoded_positions[3 * p + static_cast<std::size_t>(k)] / o.scale - exact[k]) / budget[k]);
      best = std::min(best, worst);
    }
    EXPECT_LE(best, 1.0) << "point " << p;
  }
  // Animated output cannot use Draco: the writer says so and writes it without.
  const md2::GltfOutput animated = md2::write_gltf(m, md2::make_clips(m, md2::ClipMode::automatic), {}, o);
  EXPECT_TRUE(animated.stats.draco_skipped);
  EXPECT_EQ(Gltf::from_glb(animated.glb()).j.value("extensionsUsed", nlohmann::json::array()).size(), 0u);
}

TEST(Compact, ConvertWarnsWhenDracoMeetsMorphTargets) {
  const auto dir = temp_dir();
  write_sample(dir);
  CliResult r =
      run_cli({"convert", (dir / "sample.md2").string(), "-o", (dir / "a.glb").string(), "--compress", "draco"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.err.find("warning[GLTF_DRACO_SKIPPED]"), std::string::npos) << r.err;
  r = run_cli({"convert", (dir / "sample.md2").string(), "-o", (dir / "s.glb").string(), "--compress", "draco",
               "--frame", "2"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("GLTF_DRACO_SKIPPED"), std::string::npos);
  const Gltf g = Gltf::from_glb(read_bytes(dir / "s.glb"));
  EXPECT_EQ(g.j["extensionsRequired"], nlohmann::json::array({"KHR_draco_mesh_compression"}));
  EXPECT_FALSE(g.j.contains("animations"));
  r = run_cli({"convert", (dir / "sample.md2").string(), "-o", (dir / "x.glb").string(), "--frame", "99"});
  EXPECT_EQ(r.code, 1);
}
