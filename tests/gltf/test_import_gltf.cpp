// glTF -> MD2: md2tool's own glTF outputs read back (every option set) give the MD2's triangles,
// st, clips and frames within half of each frame's step; a skinned glTF built here gives the
// linear blend skinning formula at each sample; hostile files get their codes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "support/glb_build.hpp"
#include "support/helpers.hpp"
#include "support/import_check.hpp"

namespace {

using md2test::append;
using md2test::Bytes;
using md2test::glb;
using nlohmann::json;

md2::ImportResult import_bytes(const Bytes& b, const md2::ImportOptions& o = {}) {
  return md2::import_gltf(b, nullptr, nullptr, o);
}

// Serves one file: a text glTF's .bin.
struct Served {
  std::string uri;
  std::span<const std::byte> bytes;
  int calls = 0;
};
bool serve(void* user, std::string_view uri, std::vector<std::byte>& bytes, std::string& error) {
  auto* s = static_cast<Served*>(user);
  ++s->calls;
  if (uri != s->uri) return error = "not served", false;
  bytes.assign(s->bytes.begin(), s->bytes.end());
  return true;
}

struct Variant {
  const char* name;
  md2::GltfOptions options;
};

std::vector<Variant> variants() {
  std::vector<Variant> v;
  v.push_back({"float", {}});
  md2::GltfOptions q;
  q.quantize = true;
  v.push_back({"quantize", q});
  md2::GltfOptions mo;
  mo.compression = md2::GltfCompression::meshopt;
  v.push_back({"meshopt", mo});
  md2::GltfOptions st;
  st.interpolation = md2::Interpolation::step;
  st.weights = md2::WeightsLayout::dense;
  st.base_frame = 3;
  v.push_back({"step-dense-base3", st});
  md2::GltfOptions dr;
  dr.target_normals = false;
  dr.binary = false;
  dr.bin_uri = "model.bin";  // a text glTF with its buffer beside it
  v.push_back({"text-no-target-normals", dr});
  md2::GltfOptions sc;
  sc.scale = 0.5f;
  v.push_back({"scale", sc});
  return v;
}

Bytes gltf_bytes(const md2::GltfOutput& out, bool binary) {
  if (binary) return out.glb();
  return Bytes(reinterpret_cast<const std::byte*>(out.json.data()),
               reinterpret_cast<const std::byte*>(out.json.data() + out.json.size()));
}

TEST(ImportGltf, EveryWriterOptionRoundTripsTheSample) {
  const md2::Sample sample = md2::make_sample();
  const md2::Model& m = sample.model;
  const std::vector<md2::Clip> clips = md2::make_clips(m, md2::ClipMode::automatic);
  for (const Variant& v : variants()) {
    SCOPED_TRACE(v.name);
    md2::GltfOptions o = v.options;
    const md2::GltfOutput out = md2::write_gltf(m, clips, {}, o);
    md2::ImportOptions io;
    io.scale = o.scale;
    Served served{"model.bin", out.bin};
    const md2::ImportResult r = md2::import_gltf(gltf_bytes(out, o.binary), &serve, &served, io);
    EXPECT_EQ(served.calls, o.binary ? 0 : 1);
    ASSERT_TRUE(r.mesh) << (r.diagnostics.empty() ? "" : md2::message(r.diagnostics[0]));
    const md2::BuildResult b = md2::build_model(*r.mesh, {m.skinwidth, m.skinheight, "models/x/skin.pcx"});
    ASSERT_TRUE(b.model);
    // Quantised output is within the MD2's half step of the original, and the importer's
    // quantisation adds its own half step of the new frame's range.
    md2test::expect_same_model(m, *b.model, o.quantize || o.compression != md2::GltfCompression::none ? 2.0 : 1.0);
  }
}

TEST(ImportGltf, SampleKeysTakesEachKeyframe) {
  const md2::Model m = md2::make_sample().model;
  const std::vector<md2::Clip> clips = md2::make_clips(m, md2::ClipMode::automatic);
  const md2::GltfOutput out = md2::write_gltf(m, clips, {}, {});
  md2::ImportOptions io;
  io.sample = md2::SampleMode::keys;
  const md2::ImportResult r = import_bytes(out.glb(), io);
  ASSERT_TRUE(r.mesh);
  EXPECT_EQ(r.mesh->frames.size(), m.frames.size());
  ASSERT_EQ(r.mesh->clips.size(), clips.size());
  for (std::size_t c = 0; c < clips.size(); ++c) {
    EXPECT_EQ(r.mesh->clips[c].name, clips[c].name);
    EXPECT_EQ(r.mesh->clips[c].first, clips[c].first);
    EXPECT_EQ(r.mesh->clips[c].last, clips[c].last);
    EXPECT_EQ(r.mesh->clips[c].loop, clips[c].loop);
  }
}

TEST(ImportGltf, AHigherRateInterpolatesLikeTheEngine) {
  const md2::Model m = md2::make_sample().model;
  const std::vector<md2::Clip> clips = md2::make_clips(m, md2::ClipMode::automatic);
  const md2::GltfOutput out = md2::write_gltf(m, clips, {}, {});
  md2::ImportOptions io;
  io.fps = 20.0f;  // one in-between per keyframe interval
  const md2::ImportResult r = import_bytes(out.glb(), io);
  ASSERT_TRUE(r.mesh);
  const md2::Clip& c = clips[0];
  const md2::Clip& got = r.mesh->clips[0];
  const uint32_t n = c.last - c.first + 1;
  ASSERT_EQ(got.last - got.first + 1, c.loop ? 2 * n : 2 * n - 1);
  // Sample 1 lies halfway between keyframes 0 and 1: the lerp of their decoded positions.
  const md2::FloatFrame a = md2::decode_frame(m.frames[c.first]), b = md2::decode_frame(m.frames[c.first + 1]);
  const md2::FloatFrame& mid = r.mesh->frames[got.first + 1];
  const md2::ExpandedMesh e = md2::expand(m);
  for (std::size_t v = 0; v < e.xyz.size(); ++v) {
    const glm::vec3 want = 0.5f * (a.positions[e.xyz[v]] + b.positions[e.xyz[v]]);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(mid.positions[v][k], want[k], 1e-3f);
  }
}

// ---------------------------------------------------------------------------------------------
// A glTF built here: support/glb_build.hpp's glb() and append().

// Two joints: a root at the origin and a child at y = 1 that turns 90 degrees about Z in one
// second. Six vertices in a column: y = 0 on the root, y = 2 on the child, y = 1 half each.
struct SkinnedScene {
  json j;
  std::vector<uint8_t> bin;
  std::vector<glm::vec3> positions{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0}, {1, 2, 0}};
  std::vector<glm::vec4> weights{{1, 0, 0, 0},       {1, 0, 0, 0}, {0.5f, 0.5f, 0, 0},
                                 {0.5f, 0.5f, 0, 0}, {0, 1, 0, 0}, {0, 1, 0, 0}};

  SkinnedScene() {
    std::vector<float> p;
    for (const glm::vec3& v : positions) p.insert(p.end(), {v.x, v.y, v.z});
    std::vector<uint8_t> joints;
    for (int v = 0; v < 6; ++v) joints.insert(joints.end(), {0, 1, 0, 0});
    std::vector<float> w;
    for (const glm::vec4& v : weights) w.insert(w.end(), {v.x, v.y, v.z, v.w});
    const glm::mat4 ibm0(1.0f), ibm1 = glm::translate(glm::mat4(1.0f), glm::vec3(0, -1, 0));
    std::vector<float> ibm(32);
    std::memcpy(ibm.data(), &ibm0[0][0], 64), std::memcpy(ibm.data() + 16, &ibm1[0][0], 64);
    const std::vector<uint16_t> idx{0, 1, 3, 0, 3, 2, 2, 3, 5, 2, 5, 4};
    const std::vector<float> times{0.0f, 1.0f};
    const glm::quat q1 = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1));
    const std::vector<float> rot{0, 0, 0, 1, q1.x, q1.y, q1.z, q1.w};
    const std::size_t o_p = append(bin, p), o_j = append(bin, joints), o_w = append(bin, w), o_ibm = append(bin, ibm),
                      o_i = append(bin, idx), o_t = append(bin, times), o_r = append(bin, rot);
    auto view = [&](std::size_t at, std::size_t len) {
      return json{{"buffer", 0}, {"byteOffset", at}, {"byteLength", len}};
    };
    j = {{"asset", {{"version", "2.0"}}},
         {"scene", 0},
         {"scenes", {{{"nodes", {0, 2}}}}},
         {"nodes",
          {{{"name", "root"}, {"children", {1}}},
           {{"name", "arm"}, {"translation", {0, 1, 0}}},
           {{"name", "body"}, {"mesh", 0}, {"skin", 0}, {"translation", {50, 50, 50}}}}},
         {"skins", {{{"joints", {0, 1}}, {"inverseBindMatrices", 3}}}},
         {"meshes",
          {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"JOINTS_0", 1}, {"WEIGHTS_0", 2}}}, {"indices", 4}}}}}}},
         {"animations",
          {{{"name", "bend"},
            {"channels", {{{"sampler", 0}, {"target", {{"node", 1}, {"path", "rotation"}}}}}},
            {"samplers", {{{"input", 5}, {"output", 6}, {"interpolation", "LINEAR"}}}}}}},
         {"accessors",
          {{{"bufferView", 0},
            {"componentType", 5126},
            {"count", 6},
            {"type", "VEC3"},
            {"min", {0, 0, 0}},
            {"max", {1, 2, 0}}},
           {{"bufferView", 1}, {"componentType", 5121}, {"count", 6}, {"type", "VEC4"}},
           {{"bufferView", 2}, {"componentType", 5126}, {"count", 6}, {"type", "VEC4"}},
           {{"bufferView", 3}, {"componentType", 5126}, {"count", 2}, {"type", "MAT4"}},
           {{"bufferView", 4}, {"componentType", 5123}, {"count", 12}, {"type", "SCALAR"}},
           {{"bufferView", 5}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}, {"min", {0}}, {"max", {1}}},
           {{"bufferView", 6}, {"componentType", 5126}, {"count", 2}, {"type", "VEC4"}}}},
         {"bufferViews",
          {view(o_p, 72), view(o_j, 24), view(o_w, 96), view(o_ibm, 128), view(o_i, 24), view(o_t, 8), view(o_r, 32)}},
         {"buffers", {{{"byteLength", 0}}}}};
    while (bin.size() % 4) bin.push_back(0);
    j["buffers"][0]["byteLength"] = bin.size();
  }
  Bytes bytes() const { return glb(j, bin); }
};

TEST(ImportGltf, SkinnedMeshFollowsLinearBlendSkinning) {
  const SkinnedScene s;
  md2::ImportOptions io;
  io.scale = 1.0f;
  io.fps = 4.0f;
  const md2::ImportResult r = import_bytes(s.bytes(), io);
  ASSERT_TRUE(r.mesh) << md2::message(r.diagnostics.at(0));
  ASSERT_EQ(r.mesh->frames.size(), 5u);  // 0, 0.25, ..., 1 s: the end differs from the start
  ASSERT_EQ(r.mesh->clips.size(), 1u);
  EXPECT_EQ(r.mesh->clips[0].name, "bend");
  EXPECT_FALSE(r.mesh->clips[0].loop);
  for (std::size_t f = 0; f < 5; ++f) {
    const float t = static_cast<float>(f) / 4.0f;
    // The formula: joint matrices world * inverse bind; the mesh node's own transform is
    // ignored for a skinned mesh (glTF 2.0, 3.7.3).
    const glm::mat4 j0(1.0f);
    const glm::mat4 j1 = glm::translate(glm::mat4(1.0f), glm::vec3(0, 1, 0)) *
                         glm::mat4_cast(glm::angleAxis(glm::radians(90.0f * t), glm::vec3(0, 0, 1))) *
                         glm::translate(glm::mat4(1.0f), glm::vec3(0, -1, 0));
    for (std::size_t v = 0; v < s.positions.size(); ++v) {
      const glm::mat4 skin = s.weights[v].x * j0 + s.weights[v].y * j1;
      const glm::vec3 g = glm::vec3(skin * glm::vec4(s.positions[v], 1.0f));
      const glm::vec3 quake(g.z, g.x, g.y);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(r.mesh->frames[f].positions[v][k], quake[k], 1e-5f) << "frame " << f << " vertex " << v;
    }
  }
  const md2::BuildResult b = md2::build_model(*r.mesh, {});
  ASSERT_TRUE(b.model);
  EXPECT_EQ(b.model->frames.size(), 5u);
  EXPECT_EQ(b.model->frames[0].name, "bend1");
  EXPECT_EQ(b.model->num_xyz, 6u);
  EXPECT_EQ(b.model->tris.size(), 4u);
}

// Rigid node animation (issue 40): the same column, unskinned, parented to the arm node that
// turns: every vertex follows the node's animated world transform, as a skinned mesh follows
// its joint, in the same frames.
TEST(ImportGltf, AMeshOnAnAnimatedNodeFollowsItRigidly) {
  SkinnedScene s;
  s.j["nodes"][1]["children"] = {2};
  s.j["nodes"][2].erase("skin");
  s.j["scenes"][0]["nodes"] = {0};
  s.j.erase("skins");
  s.j["meshes"][0]["primitives"][0]["attributes"] = {{"POSITION", 0}};
  md2::ImportOptions io;
  io.scale = 1.0f;
  io.fps = 4.0f;
  const md2::ImportResult r = import_bytes(glb(s.j, s.bin), io);
  ASSERT_TRUE(r.mesh) << (r.diagnostics.empty() ? "" : md2::message(r.diagnostics[0]));
  ASSERT_EQ(r.mesh->frames.size(), 5u);
  for (std::size_t f = 0; f < 5; ++f) {
    const float t = static_cast<float>(f) / 4.0f;
    const glm::mat4 world = glm::translate(glm::mat4(1.0f), glm::vec3(0, 1, 0)) *
                            glm::mat4_cast(glm::angleAxis(glm::radians(90.0f * t), glm::vec3(0, 0, 1))) *
                            glm::translate(glm::mat4(1.0f), glm::vec3(50, 50, 50));
    for (std::size_t v = 0; v < s.positions.size(); ++v) {
      const glm::vec3 g = glm::vec3(world * glm::vec4(s.positions[v], 1.0f));
      const glm::vec3 quake(g.z, g.x, g.y);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(r.mesh->frames[f].positions[v][k], quake[k], 1e-4f) << "frame " << f << " vertex " << v;
    }
  }
}

// --merge-animations over the skinned scene and two more animations: "Root|bend.001" moves the
// root (every vertex with it) while "Armature|bend" turns the arm; "wave" turns it back.
Bytes three_animations() {
  SkinnedScene s;
  const std::vector<float> move{0, 0, 0, 2, 0, 0};
  const std::size_t at = append(s.bin, move);
  while (s.bin.size() % 4) s.bin.push_back(0);
  s.j["buffers"][0]["byteLength"] = s.bin.size();
  s.j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", 24}});
  s.j["accessors"].push_back({{"bufferView", 7}, {"componentType", 5126}, {"count", 2}, {"type", "VEC3"}});
  json bend = s.j["animations"][0];
  bend["name"] = "Armature|bend";
  json root = {{"name", "Root|bend.001"},
               {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}}},
               {"samplers", {{{"input", 5}, {"output", 7}, {"interpolation", "LINEAR"}}}}};
  json wave = s.j["animations"][0];
  wave["name"] = "wave";
  s.j["animations"] = {bend, root, wave};
  return s.bytes();
}

TEST(ImportGltf, MergeAnimationsPlaysThePartsOfAMoveTogether) {
  const Bytes b = three_animations();
  md2::ImportOptions io;
  io.scale = 1.0f;
  io.fps = 4.0f;
  const md2::ImportResult apart = import_bytes(b, io);
  ASSERT_TRUE(apart.mesh);
  ASSERT_EQ(apart.mesh->clips.size(), 3u);
  io.merge_animations = md2::AnimationMerge::stem;
  const md2::ImportResult stem = import_bytes(b, io);
  ASSERT_TRUE(stem.mesh);
  ASSERT_EQ(stem.mesh->clips.size(), 2u);
  EXPECT_EQ(stem.mesh->clips[0].name, "bend");
  EXPECT_EQ(stem.mesh->clips[1].name, "wave");
  ASSERT_EQ(stem.mesh->notes.size(), 1u);
  EXPECT_EQ(stem.mesh->notes[0].code, md2::Code::IMPORT_ANIMATIONS_MERGED);
  EXPECT_NE(md2::message(stem.mesh->notes[0]).find("Armature|bend, Root|bend.001"), std::string::npos);
  // The joined clip is the arm's bend with every vertex moved by the root's translation at the
  // same time: glTF x (Quake y) from 0 to 2 over the second.
  ASSERT_EQ(stem.mesh->clips[0].last, 4u);
  for (uint32_t f = 0; f <= 4; ++f)
    for (std::size_t v = 0; v < 6; ++v) {
      const glm::vec3 want = apart.mesh->frames[f].positions[v] + glm::vec3(0, 2.0f * static_cast<float>(f) / 4, 0);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(stem.mesh->frames[f].positions[v][k], want[k], 1e-5f) << "frame " << f << " vertex " << v;
    }
  io.merge_animations = md2::AnimationMerge::all;
  const md2::ImportResult all = import_bytes(b, io);
  ASSERT_TRUE(all.mesh);
  ASSERT_EQ(all.mesh->clips.size(), 1u);
  EXPECT_EQ(all.mesh->clips[0].name, "Armature|bend");  // the stems differ: the first's name
  EXPECT_EQ(all.mesh->frames.size(), 5u);
}

// ---------------------------------------------------------------------------------------------
// Hostile input: each gets its code and no mesh, and no file is asked for.
struct Asked {
  int calls = 0;
};
bool count_reads(void* user, std::string_view, std::vector<std::byte>&, std::string& error) {
  ++static_cast<Asked*>(user)->calls;
  error = "refused in the test";
  return false;
}

md2::Code code_of(const Bytes& b, int* calls = nullptr) {
  Asked asked;
  const md2::ImportResult r = md2::import_gltf(b, &count_reads, &asked, {});
  if (calls) *calls = asked.calls;
  EXPECT_FALSE(r.mesh);
  return r.diagnostics.empty() ? md2::Code::MD2_BAD_IDENT : r.diagnostics[0].code;
}

TEST(ImportGltf, UriEscapesAreRefusedBeforeAnyRead) {
  for (const char* uri : {"../outside.bin", "/etc/passwd", "sub/../../outside.bin", "%2e%2e/outside.bin",
                          "file:///etc/passwd", "http://example.com/x.bin", "C:\\x.bin"}) {
    SCOPED_TRACE(uri);
    SkinnedScene s;
    s.j["buffers"][0]["uri"] = uri;
    const std::string text = s.j.dump();
    int calls = -1;
    EXPECT_EQ(code_of(Bytes(reinterpret_cast<const std::byte*>(text.data()),
                            reinterpret_cast<const std::byte*>(text.data() + text.size())),
                      &calls),
              md2::Code::IMPORT_URI_REFUSED);
    EXPECT_EQ(calls, 0);
  }
}

TEST(ImportGltf, AMissingBufferIsAskedForAndReported) {
  SkinnedScene s;
  s.j["buffers"][0]["uri"] = "model.bin";
  const std::string text = s.j.dump();
  int calls = 0;
  EXPECT_EQ(code_of(Bytes(reinterpret_cast<const std::byte*>(text.data()),
                          reinterpret_cast<const std::byte*>(text.data() + text.size())),
                    &calls),
            md2::Code::IMPORT_RESOURCE_MISSING);
  EXPECT_EQ(calls, 1);
}

TEST(ImportGltf, AHugeCountIsRefused) {
  SkinnedScene s;
  s.j["accessors"][0]["count"] = 1000000000;
  EXPECT_EQ(code_of(s.bytes()), md2::Code::IMPORT_ACCESSOR_OUT_OF_BOUNDS);
  s.j["accessors"][0]["count"] = 7;  // one past its view
  EXPECT_EQ(code_of(s.bytes()), md2::Code::IMPORT_ACCESSOR_OUT_OF_BOUNDS);
}

TEST(ImportGltf, AStridePastTheBufferIsRefused) {
  SkinnedScene s;
  s.j["bufferViews"][0]["byteStride"] = 64;
  EXPECT_EQ(code_of(s.bytes()), md2::Code::IMPORT_ACCESSOR_OUT_OF_BOUNDS);
  s.j["bufferViews"][0]["byteStride"] = 8;  // smaller than a VEC3 of floats
  EXPECT_EQ(code_of(s.bytes()), md2::Code::IMPORT_ACCESSOR_BAD);
  SkinnedScene t;
  t.j["bufferViews"][0]["byteLength"] = 1 << 20;  // a view past its buffer
  EXPECT_EQ(code_of(t.bytes()), md2::Code::IMPORT_ACCESSOR_OUT_OF_BOUNDS);
}

TEST(ImportGltf, NodeCyclesAreRefused) {
  SkinnedScene s;
  s.j["nodes"][1]["children"] = {0};  // root -> arm -> root
  EXPECT_EQ(code_of(s.bytes()), md2::Code::IMPORT_NODE_CYCLE);
  SkinnedScene self;
  self.j["nodes"][1]["children"] = {1};
  EXPECT_EQ(code_of(self.bytes()), md2::Code::IMPORT_NODE_CYCLE);
  SkinnedScene two;
  two.j["nodes"][2]["children"] = {1};  // arm has two parents
  EXPECT_EQ(code_of(two.bytes()), md2::Code::IMPORT_NODE_CYCLE);
}

TEST(ImportGltf, IndicesPastTheVerticesAndBadFilesAreRefused) {
  SkinnedScene s;
  s.j["accessors"][4]["componentType"] = 5122;  // signed indices
  EXPECT_EQ(code_of(s.bytes()), md2::Code::IMPORT_ACCESSOR_BAD);
  SkinnedScene joints;
  joints.j["skins"][0]["joints"] = {0};  // JOINTS_0 names joint 1 of a one-joint skin
  EXPECT_EQ(code_of(joints.bytes()), md2::Code::IMPORT_ACCESSOR_BAD);
  const Bytes junk = md2test::sample_bytes();
  EXPECT_EQ(code_of(junk), md2::Code::IMPORT_PARSE);
  Bytes truncated = SkinnedScene().bytes();
  truncated.resize(truncated.size() / 2);
  EXPECT_EQ(code_of(truncated), md2::Code::IMPORT_PARSE);
  Bytes short_length = SkinnedScene().bytes();
  md2test::put_i32(short_length, 8, 12);  // a GLB length below its own header (a fuzz_gltf find)
  EXPECT_EQ(code_of(short_length), md2::Code::IMPORT_PARSE);
  SkinnedScene basis;  // a required extension this reader does not implement
  basis.j["extensionsRequired"] = {"KHR_texture_basisu"};
  EXPECT_EQ(code_of(basis.bytes()), md2::Code::IMPORT_UNSUPPORTED);
}

TEST(ImportGltf, AnImagePastItsBufferIsRefused) {
  // tinygltf would hand the image loader bytes past the buffer (a fuzz_gltf find).
  SkinnedScene s;
  s.j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 16}, {"byteLength", 1 << 20}});
  s.j["images"] = {{{"bufferView", 7}, {"mimeType", "image/png"}}};
  EXPECT_EQ(code_of(s.bytes()), md2::Code::IMPORT_ACCESSOR_OUT_OF_BOUNDS);
  s.j["bufferViews"][7]["byteLength"] = 8;  // inside: read, and the skin is those bytes
  const md2::ImportResult r = import_bytes(s.bytes());
  ASSERT_TRUE(r.mesh);
}

TEST(ImportGltf, EveryTruncationIsRefusedOrRead) {
  const md2::Model m = md2::make_sample().model;
  const Bytes whole = md2::write_gltf(m, md2::make_clips(m, md2::ClipMode::automatic), {}, {}).glb();
  for (std::size_t n = 0; n < whole.size(); n += 97) {
    const md2::ImportResult r = import_bytes(Bytes(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(n)));
    EXPECT_FALSE(r.mesh) << n;
    EXPECT_EQ(r.diagnostics.size(), 1u) << n;
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The command line: convert model.glb -o tris.md2.
namespace {

namespace fs = std::filesystem;

TEST(ImportCli, GlbToMd2WritesTheModelAndItsSkinThatEveryEngineLoads) {
  const fs::path dir = md2test::temp_dir();
  md2test::write_sample(dir);
  ASSERT_EQ(md2test::run_cli({"convert", (dir / "sample.md2").string(), "-o", (dir / "s.glb").string()}).code, 0);
  const fs::path out = dir / "baseq2" / "models" / "robot" / "tris.md2";
  fs::create_directories(out.parent_path());
  const md2test::CliResult r = md2test::run_cli({"convert", (dir / "s.glb").string(), "-o", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const md2::DecodeResult d = md2::decode(md2test::read_bytes(out));
  ASSERT_TRUE(d.ok());
  for (const md2::EngineVerdict& e : d.engines)
    EXPECT_EQ(e.outcome, md2::EngineOutcome::loads) << e.engine << ": " << e.reason;
  ASSERT_EQ(d.model->skins.size(), 1u);
  EXPECT_EQ(d.model->skins[0], "models/robot/tris.pcx");
  const md2::ImageResult skin = md2::decode_image(md2test::read_bytes(out.parent_path() / "tris.pcx"));
  ASSERT_TRUE(skin.image);
  EXPECT_EQ(static_cast<int32_t>(skin.image->width), d.model->skinwidth);
  const md2::Model original = *md2::decode(md2test::read_bytes(dir / "sample.md2")).model;
  md2test::expect_same_model(original, *d.model, 1.0);
  // The skin's colours are the nearest palette colours of the sample's own skin.
  const md2::RgbaImage want =
      md2::to_rgba(md2::quantize_to_palette(md2::to_rgba(md2::make_sample().skin), md2::quake2_palette(), false));
  EXPECT_EQ(skin.image->pixels, want.pixels);
}

// -o names a game path: a folder that is not there yet is made for the MD2 and its skin; one
// that cannot be made (a file in its place) is an IO_WRITE error that leaves nothing behind.
TEST(ImportCli, TheOutputsMissingFoldersAreMade) {
  const fs::path dir = md2test::temp_dir();
  md2test::write_sample(dir);
  ASSERT_EQ(md2test::run_cli({"convert", (dir / "sample.md2").string(), "-o", (dir / "s.glb").string()}).code, 0);
  const fs::path out = dir / "new" / "baseq2" / "models" / "robot" / "tris.md2";
  ASSERT_FALSE(fs::exists(out.parent_path()));
  const md2test::CliResult r = md2test::run_cli({"convert", (dir / "s.glb").string(), "-o", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(md2::decode(md2test::read_bytes(out)).ok());
  EXPECT_TRUE(fs::is_regular_file(out.parent_path() / "tris.pcx"));
  EXPECT_EQ(std::distance(fs::directory_iterator(out.parent_path()), fs::directory_iterator()), 2);
  md2test::write_bytes(dir / "blocked", Bytes{});
  const fs::path stuck = dir / "blocked" / "models" / "tris.md2";
  const md2test::CliResult f = md2test::run_cli({"convert", (dir / "s.glb").string(), "-o", stuck.string()});
  EXPECT_EQ(f.code, 4) << f.err;
  EXPECT_NE(f.err.find("error[IO_WRITE]"), std::string::npos) << f.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "blocked"));
}

TEST(ImportCli, SkinFormatsSizesAndPaths) {
  const fs::path dir = md2test::temp_dir();
  md2test::write_sample(dir);
  ASSERT_EQ(md2test::run_cli({"convert", (dir / "sample.md2").string(), "-o", (dir / "s.glb").string()}).code, 0);
  fs::create_directories(dir / "out");
  const md2test::CliResult r =
      md2test::run_cli({"convert", (dir / "s.glb").string(), "-o", (dir / "out" / "m.md2").string(), "--skin-format",
                        "png", "--skin-size", "64x32", "--skin-path", "models/x/skin.png"});
  ASSERT_EQ(r.code, 0) << r.err;
  const md2::Model m = *md2::decode(md2test::read_bytes(dir / "out" / "m.md2")).model;
  EXPECT_EQ(m.skins.at(0), "models/x/skin.png");
  EXPECT_EQ(m.skinwidth, 64);
  EXPECT_EQ(m.skinheight, 32);
  const md2::ImageResult png = md2::decode_image(md2test::read_bytes(dir / "out" / "skin.png"));
  ASSERT_TRUE(png.image);
  EXPECT_EQ(png.image->width, 64u);
  EXPECT_EQ(
      md2test::run_cli({"convert", (dir / "s.glb").string(), "-o", (dir / "t.md2").string(), "--skin-size", "0x3"})
          .code,
      1);
  for (const char* bad : {"../skin.pcx", "/abs/skin.pcx", "models/..", "models/x/"})
    EXPECT_EQ(
        md2test::run_cli({"convert", (dir / "s.glb").string(), "-o", (dir / "t.md2").string(), "--skin-path", bad})
            .code,
        1)
        << bad;
  EXPECT_FALSE(fs::exists(dir / "t.md2"));
  EXPECT_EQ(md2test::run_cli({"convert", (dir / "sample.md2").string(), "-o", (dir / "t.md2").string()}).code, 1);
}

TEST(ImportCli, ALinkOutOfTheFolderIsRefusedAndNothingIsWritten) {
  const fs::path dir = md2test::temp_dir(), outside = md2test::temp_dir();
  md2test::write_sample(dir);
  md2::GltfOptions g;
  g.binary = false;
  g.bin_uri = "model.bin";
  const md2::Model m = *md2::decode(md2test::read_bytes(dir / "sample.md2")).model;
  const md2::GltfOutput out = md2::write_gltf(m, md2::make_clips(m, md2::ClipMode::automatic), {}, g);
  fs::create_directories(dir / "in");
  std::ofstream(dir / "in" / "model.gltf") << out.json;
  md2test::write_bytes(outside / "model.bin", out.bin);
  fs::create_symlink(outside / "model.bin", dir / "in" / "model.bin");
  const md2test::CliResult r =
      md2test::run_cli({"convert", (dir / "in" / "model.gltf").string(), "-o", (dir / "m.md2").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("error[IMPORT_URI_REFUSED]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "m.md2"));
  // The same file beside it is read.
  fs::remove(dir / "in" / "model.bin");
  md2test::write_bytes(dir / "in" / "model.bin", out.bin);
  EXPECT_EQ(md2test::run_cli({"convert", (dir / "in" / "model.gltf").string(), "-o", (dir / "m.md2").string()}).code,
            0);
}

TEST(ImportCli, ObjSequenceBakesBackToTheSameVertices) {
  const fs::path dir = md2test::temp_dir();
  md2test::write_sample(dir);
  // MD2 -> OBJ sequence -> MD2 -> OBJ sequence at the keyframe rate: the same vertices.
  fs::create_directories(dir / "a");
  ASSERT_EQ(
      md2test::run_cli({"convert", (dir / "sample.md2").string(), "--all-frames", "-o", (dir / "a" / "m.obj").string()})
          .code,
      0);
  const md2test::CliResult r =
      md2test::run_cli({"convert", (dir / "a" / "m_0000.obj").string(), "-o", (dir / "m.md2").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const md2::Model back = *md2::decode(md2test::read_bytes(dir / "m.md2")).model;
  const md2::Model original = *md2::decode(md2test::read_bytes(dir / "sample.md2")).model;
  ASSERT_EQ(back.frames.size(), original.frames.size());
  ASSERT_EQ(md2test::run_cli({"bake-frames", (dir / "m.md2").string(), "--rate", "10", "--clips", "none", "--out-dir",
                              (dir / "b").string()})
                .code,
            0);
  std::vector<fs::path> objs;
  for (const auto& e : fs::recursive_directory_iterator(dir / "b"))
    if (e.path().extension() == ".obj") objs.push_back(e.path());
  std::sort(objs.begin(), objs.end());
  ASSERT_GE(objs.size(), original.frames.size());
  // Frame f's OBJ vertices: the original's positions within the two quantisations' half steps.
  for (std::size_t f = 0; f < original.frames.size(); ++f) {
    std::ifstream in(objs[f]);
    std::vector<glm::vec3> v;
    for (std::string line; std::getline(in, line);)
      if (line.rfind("v ", 0) == 0) {
        glm::vec3 p;
        std::sscanf(line.c_str(), "v %f %f %f", &p.x, &p.y, &p.z);
        v.push_back(glm::vec3(p.z, p.x, p.y) * 32.0f);
      }
    ASSERT_EQ(v.size(), back.num_xyz) << objs[f];
    for (uint32_t i = 0; i < back.num_xyz; ++i) {
      const glm::vec3 want = md2::position(back.frames[f], i);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(v[i][k], want[k], 1e-3f * (1.0f + std::fabs(want[k])));
    }
  }
  md2test::expect_same_model(original, back, 1.0, false);  // an OBJ sequence is one clip
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Engine limits, judged on the finished MD2 before anything is written.
namespace {

// An n x n grid whose triangles are each listed twice.
md2::Model dense_grid(uint16_t n) {
  md2::Model m;
  m.skinwidth = m.skinheight = 64;
  m.num_xyz = uint32_t{n} * n;
  md2::Frame f;
  f.name = "grid1";
  f.scale = {1, 1, 1};
  for (uint16_t y = 0; y < n; ++y)
    for (uint16_t x = 0; x < n; ++x) {
      f.verts.push_back(
          {{static_cast<uint8_t>(x * 5), static_cast<uint8_t>(y * 5), static_cast<uint8_t>((x * y) % 50)}, 0});
      m.st.push_back({static_cast<int16_t>(x), static_cast<int16_t>(y)});
    }
  m.frames = {f};
  for (int copy = 0; copy < 2; ++copy)
    for (uint16_t y = 0; y + 1 < n; ++y)
      for (uint16_t x = 0; x + 1 < n; ++x) {
        const uint16_t a = static_cast<uint16_t>(y * n + x), b = static_cast<uint16_t>(a + 1),
                       c = static_cast<uint16_t>(a + n), d = static_cast<uint16_t>(c + 1);
        m.tris.push_back({{a, c, b}, {a, c, b}});
        m.tris.push_back({{b, c, d}, {b, c, d}});
      }
  m.glcmds = md2::make_glcmds(m);
  return m;
}

// The skin's palette comes from the one resolver the MD2 direction uses: a game folder's
// pics/colormap.pcx inside its pak0.pak counts (the import had its own copy that looked on disk
// only), a --palette that is not one is an error, and --strict makes a broken colormap.pcx one.
md2::Palette odd_palette() {
  md2::Palette p{};
  for (std::size_t i = 0; i < 256; ++i)
    p[i] = {static_cast<uint8_t>(i), static_cast<uint8_t>(255 - i), static_cast<uint8_t>(i / 2)};
  return p;
}

TEST(ImportCli, TheSkinPaletteIsTheGameFoldersOneFromItsPak) {
  const fs::path dir = md2test::temp_dir();
  md2test::write_sample(dir);
  ASSERT_EQ(md2test::run_cli({"convert", "-q", (dir / "sample.md2").string(), "-o", (dir / "s.glb").string()}).code, 0);
  md2::IndexedImage colormap{2, 2, {0, 1, 2, 3}, odd_palette()};
  fs::create_directories(dir / "game");
  fs::create_directories(dir / "out");
  md2test::write_bytes(dir / "game" / "pak0.pak",
                       md2test::make_pak({{"pics/colormap.pcx", md2::encode_pcx(colormap)}}));
  const md2test::CliResult r =
      md2test::run_cli({"convert", (dir / "s.glb").string(), "-o", (dir / "out" / "tris.md2").string(), "--game-dir",
                        (dir / "game").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  md2test::Bytes pcx = md2test::read_bytes(dir / "out" / "tris.pcx");
  for (std::size_t i = 0; i < 256; ++i)
    for (std::size_t c = 0; c < 3; ++c)
      ASSERT_EQ(static_cast<uint8_t>(pcx[pcx.size() - 768 + 3 * i + c]), odd_palette()[i][c]) << i;
}

TEST(ImportCli, ABadPaletteIsAnErrorAndStrictRefusesABrokenColormap) {
  const fs::path dir = md2test::temp_dir();
  md2test::write_sample(dir);
  ASSERT_EQ(md2test::run_cli({"convert", "-q", (dir / "sample.md2").string(), "-o", (dir / "s.glb").string()}).code, 0);
  std::ofstream(dir / "not.pal") << "not a palette";
  md2test::CliResult r = md2test::run_cli(
      {"convert", (dir / "s.glb").string(), "-o", (dir / "a.md2").string(), "--palette", (dir / "not.pal").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("error[PALETTE_BAD]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "a.md2"));
  fs::create_directories(dir / "game" / "pics");
  std::ofstream(dir / "game" / "pics" / "colormap.pcx") << "broken";
  r = md2test::run_cli(
      {"convert", (dir / "s.glb").string(), "-o", (dir / "b.md2").string(), "--game-dir", (dir / "game").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning[PALETTE_BAD]"), std::string::npos) << r.err;
  r = md2test::run_cli({"convert", (dir / "s.glb").string(), "-o", (dir / "c.md2").string(), "--game-dir",
                        (dir / "game").string(), "--strict"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("error[PALETTE_BAD]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "c.md2"));
}

// Each warning of a glTF -> MD2 conversion is counted once in --json (it was counted twice).
TEST(ImportCli, JsonCountsEachWarningOnce) {
  const fs::path dir = md2test::temp_dir();
  md2test::write_sample(dir);
  ASSERT_EQ(md2test::run_cli({"convert", (dir / "sample.md2").string(), "-o", (dir / "s.glb").string()}).code, 0);
  // A skin taller than id's and Yamagi's loaders take, kept by --no-fit: a warning for each.
  const md2test::CliResult r = md2test::run_cli({"convert", "--json", (dir / "s.glb").string(), "-o",
                                                 (dir / "tall.md2").string(), "--skin-size", "256x512", "--no-fit"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::size_t printed = 0;
  for (std::size_t at = r.err.find("warning["); at != std::string::npos; at = r.err.find("warning[", at + 1)) ++printed;
  ASSERT_GT(printed, 0u) << r.err;
  const json first = json::parse(r.out.substr(0, r.out.find('\n')));
  EXPECT_EQ(first["warnings"], printed) << r.out;
}

// A 512-texel-tall skin: id's and Yamagi's Mod_Load* refuse skins taller than MAX_LBM_HEIGHT
// (480); q2pro's MOD_ValidateMD2 takes up to MAX_TEXTURE_SIZE (8192).
TEST(ImportCli, WhatOnlySomeEnginesDrawIsAWarningAndStrictRefusesIt) {
  const fs::path dir = md2test::temp_dir();
  md2test::write_sample(dir);
  ASSERT_EQ(md2test::run_cli({"convert", (dir / "sample.md2").string(), "-o", (dir / "s.glb").string()}).code, 0);
  // Fitting (the default), the engines it fits to must draw it: a --skin-size they refuse is an error.
  md2test::CliResult fit = md2test::run_cli(
      {"convert", (dir / "s.glb").string(), "-o", (dir / "fit.md2").string(), "--skin-size", "256x512"});
  EXPECT_EQ(fit.code, 2);
  EXPECT_NE(fit.err.find("error[IMPORT_ENGINE_REFUSES]: the engines it is written for would not draw the result: "
                         "quake2: refuses: has a skin taller than 480"),
            std::string::npos)
      << fit.err;
  EXPECT_EQ(md2test::run_cli({"convert", (dir / "s.glb").string(), "-o", (dir / "q.md2").string(), "--skin-size",
                              "256x512", "--engines", "q2pro"})
                .code,
            0);
  md2test::CliResult r = md2test::run_cli(
      {"convert", (dir / "s.glb").string(), "-o", (dir / "tall.md2").string(), "--skin-size", "256x512", "--no-fit"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(
      r.err.find("warning[IMPORT_ENGINE_WARNS]: quake2 would not draw it: quake2: refuses: has a skin taller than 480"),
      std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("warning[IMPORT_ENGINE_WARNS]: yamagi would not draw it"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("q2pro would not"), std::string::npos) << r.err;
  const md2::DecodeResult d = md2::decode(md2test::read_bytes(dir / "tall.md2"));
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.header.skinheight, 512);
  r = md2test::run_cli({"convert", (dir / "s.glb").string(), "-o", (dir / "strict.md2").string(), "--skin-size",
                        "256x512", "--strict", "--no-fit"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("error[IMPORT_ENGINE_WARNS]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "strict.md2"));
}

// 50 x 50 = 2500 vertices: past MAX_VERTS (2048) in id's and Yamagi's loaders; its 9604
// triangles are past q2pro's TESS_MAX_INDICES / 3 (6144), which MOD_ValidateMD2 checks first.
// With --no-fit (fitting would simplify it: test_import_fit.cpp).
TEST(ImportCli, WhatNoEngineDrawsIsRefusedAndNothingIsWritten) {
  const fs::path dir = md2test::temp_dir();
  const md2::Model grid = dense_grid(50);
  md2test::write_bytes(dir / "grid.glb",
                       md2::write_gltf(grid, md2::make_clips(grid, md2::ClipMode::automatic), {}, {}).glb());
  const md2test::CliResult r =
      md2test::run_cli({"convert", (dir / "grid.glb").string(), "-o", (dir / "grid.md2").string(), "--no-fit"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("error[IMPORT_ENGINE_REFUSES]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("q2pro: refuses: Too many tris"), std::string::npos) << r.err;  // 9604 > 6144, checked first
  EXPECT_NE(r.err.find("quake2: refuses: has too many vertices (2500 > 2048)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "grid.md2"));
  EXPECT_FALSE(fs::exists(dir / "grid.pcx"));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Samplers: one triangle with one morph target (+1 along glTF x), its weight keyed 0 at t = 0
// and 1 at t = 1 with the given interpolation; sampled at 2 fps (t = 0, 0.5, 1).
namespace {

Bytes morph_scene(const std::string& interpolation, bool sparse_target = false) {
  std::vector<uint8_t> bin;
  const std::vector<float> pos{0, 0, 0, 1, 0, 0, 0, 1, 0}, delta{1, 0, 0, 1, 0, 0, 1, 0, 0}, times{0, 1};
  // CUBICSPLINE: in-tangent, value, out-tangent per key; key 0's out-tangent is 2.
  const std::vector<float> w =
      interpolation == "CUBICSPLINE" ? std::vector<float>{0, 0, 2, 0, 1, 0} : std::vector<float>{0, 1};
  const std::size_t o_p = append(bin, pos), o_d = append(bin, delta), o_t = append(bin, times), o_w = append(bin, w);
  auto view = [&](std::size_t at, std::size_t len) {
    return json{{"buffer", 0}, {"byteOffset", at}, {"byteLength", len}};
  };
  json target = {{"componentType", 5126}, {"count", 3}, {"type", "VEC3"}, {"bufferView", 1}};
  if (sparse_target) {  // the same delta as a sparse accessor over zeros: indices 0, 1, 2
    const std::vector<uint16_t> idx{0, 1, 2};
    const std::size_t o_i = append(bin, idx);
    target = {
        {"componentType", 5126},
        {"count", 3},
        {"type", "VEC3"},
        {"sparse",
         {{"count", 3}, {"indices", {{"bufferView", 4}, {"componentType", 5123}}}, {"values", {{"bufferView", 1}}}}}};
    (void)o_i;
  }
  json views = {view(o_p, 36), view(o_d, 36), view(o_t, 8), view(o_w, w.size() * 4)};
  if (sparse_target) views.push_back(view(bin.size() - 6, 6));
  while (bin.size() % 4) bin.push_back(0);
  json j = {
      {"asset", {{"version", "2.0"}}},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes",
       {{{"name", "tri"}, {"primitives", {{{"attributes", {{"POSITION", 0}}}, {"targets", {{{"POSITION", 1}}}}}}}}}},
      {"animations",
       {{{"name", "grow"},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}}},
         {"samplers", {{{"input", 2}, {"output", 3}, {"interpolation", interpolation}}}}}}},
      {"accessors",
       {{{"bufferView", 0},
         {"componentType", 5126},
         {"count", 3},
         {"type", "VEC3"},
         {"min", {0, 0, 0}},
         {"max", {1, 1, 0}}},
        target,
        {{"bufferView", 2}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}, {"min", {0}}, {"max", {1}}},
        {{"bufferView", 3}, {"componentType", 5126}, {"count", w.size()}, {"type", "SCALAR"}}}},
      {"bufferViews", views},
      {"buffers", {{{"byteLength", bin.size()}}}}};
  return glb(j, bin);
}

// The weight at each sample, read back as the x offset of vertex 0 (Quake y = glTF x).
std::vector<float> weights_at_samples(const Bytes& b) {
  md2::ImportOptions io;
  io.scale = 1.0f;
  io.fps = 2.0f;
  const md2::ImportResult r = md2::import_gltf(b, nullptr, nullptr, io);
  EXPECT_TRUE(r.mesh) << (r.diagnostics.empty() ? "" : md2::message(r.diagnostics[0]));
  std::vector<float> w;
  if (r.mesh)
    for (const md2::FloatFrame& f : r.mesh->frames) w.push_back(f.positions[0].y);
  return w;
}

TEST(ImportGltf, SamplersInterpolateAsGltfDefines) {
  const std::vector<float> linear = weights_at_samples(morph_scene("LINEAR"));
  ASSERT_EQ(linear.size(), 3u);
  EXPECT_FLOAT_EQ(linear[1], 0.5f);
  EXPECT_FLOAT_EQ(linear[2], 1.0f);
  const std::vector<float> step = weights_at_samples(morph_scene("STEP"));
  ASSERT_EQ(step.size(), 3u);
  EXPECT_FLOAT_EQ(step[1], 0.0f);
  EXPECT_FLOAT_EQ(step[2], 1.0f);
  // Hermite at u = 0.5 with p0 = 0, m0 = 2 (times dt = 1), p1 = 1, m1 = 0: 0.125 * 2 + 0.5 * 1.
  const std::vector<float> cubic = weights_at_samples(morph_scene("CUBICSPLINE"));
  ASSERT_EQ(cubic.size(), 3u);
  EXPECT_FLOAT_EQ(cubic[1], 0.75f);
  EXPECT_FLOAT_EQ(cubic[2], 1.0f);
  const std::vector<float> sparse = weights_at_samples(morph_scene("LINEAR", true));
  EXPECT_EQ(sparse, linear);
}

TEST(ImportGltf, WithoutAnimationTheNodesWeightsWinOverTheMeshs) {
  const Bytes with_anim = morph_scene("LINEAR");
  // Drop the animation: one frame at rest, posed by the default weights.
  const std::size_t json_len = static_cast<std::size_t>(md2test::get_i32(with_anim, 12));
  json j = json::parse(std::string(reinterpret_cast<const char*>(with_anim.data() + 20), json_len));
  std::vector<uint8_t> bin(with_anim.size() - 28 - json_len);
  std::memcpy(bin.data(), with_anim.data() + 28 + json_len, bin.size());
  j.erase("animations");
  j["meshes"][0]["weights"] = {0.5};
  std::vector<float> w = weights_at_samples(glb(j, bin));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_FLOAT_EQ(w[0], 0.5f);
  j["nodes"][0]["weights"] = {0.25};
  w = weights_at_samples(glb(j, bin));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_FLOAT_EQ(w[0], 0.25f);
}

TEST(ImportGltf, MeshNameSelectsOneMeshOfAScene) {
  const md2::Sample s = md2::make_sample();
  const std::vector<md2::Clip> clips = md2::make_clips(s.model, md2::ClipMode::automatic);
  const std::vector<md2::GltfMesh> meshes = {{&s.model, {}, {}, "body", {}, {}}, {&s.weapon, {}, {}, "weapon", {}, {}}};
  const Bytes b = md2::write_gltf_meshes(meshes, clips, {}).glb();
  md2::ImportOptions io;
  const md2::ImportResult all = md2::import_gltf(b, nullptr, nullptr, io);
  io.mesh = "weapon";
  const md2::ImportResult weapon = md2::import_gltf(b, nullptr, nullptr, io);
  io.mesh = "nothing";
  const md2::ImportResult none = md2::import_gltf(b, nullptr, nullptr, io);
  ASSERT_TRUE(all.mesh && weapon.mesh);
  const std::size_t body_v = md2::expand(s.model).xyz.size(), weapon_v = md2::expand(s.weapon).xyz.size();
  EXPECT_EQ(all.mesh->texcoords.size(), body_v + weapon_v);
  EXPECT_EQ(weapon.mesh->texcoords.size(), weapon_v);
  EXPECT_EQ(weapon.mesh->frames.size(), s.model.frames.size());
  ASSERT_FALSE(none.mesh);
  EXPECT_EQ(none.diagnostics.at(0).code, md2::Code::IMPORT_NO_GEOMETRY);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Bounds on work: a small file must not make the reader allocate or compute without bound.
namespace {

TEST(ImportGltf, DeepNestingIsRefusedBeforeTinygltfRecurses) {
  SkinnedScene s;
  std::string text = s.j.dump();
  const std::string deep = std::string(30000, '[') + std::string(30000, ']');
  text.insert(1, "\"extras\":" + deep + ",");
  EXPECT_EQ(code_of(Bytes(reinterpret_cast<const std::byte*>(text.data()),
                          reinterpret_cast<const std::byte*>(text.data() + text.size()))),
            md2::Code::IMPORT_PARSE);
}

TEST(ImportGltf, ManyTargetsOnOneLargeAccessorAreRefused) {
  // 200 morph targets all naming one accessor of a million zero vectors (no data in the file).
  SkinnedScene s;
  s.j["accessors"].push_back({{"componentType", 5126}, {"count", 1000000}, {"type", "VEC3"}});
  json targets = json::array();
  for (int t = 0; t < 200; ++t) targets.push_back({{"POSITION", 7}});
  s.j["meshes"][0]["primitives"][0] = {{"attributes", {{"POSITION", 7}}}, {"indices", 4}, {"targets", targets}};
  s.j["nodes"][2].erase("skin");
  EXPECT_EQ(code_of(s.bytes()), md2::Code::IMPORT_ACCESSOR_OUT_OF_BOUNDS);  // the read budget
}

TEST(ImportGltf, ALongAnimationOfManyVerticesIsRefusedBeforeSampling) {
  // 200,000 vertices of zeros (no data) sampled over 6,553 s: 13 billion vertex-frames.
  SkinnedScene s;
  s.j["accessors"].push_back({{"componentType", 5126}, {"count", 200000}, {"type", "VEC3"}});
  s.j["meshes"][0]["primitives"][0] = {{"attributes", {{"POSITION", 7}}}};
  s.j["nodes"][2].erase("skin");
  std::vector<uint8_t> bin = s.bin;
  const std::vector<float> times{0.0f, 6553.5f};
  const std::size_t at = append(bin, times);
  s.j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", 8}});
  s.j["accessors"].push_back({{"bufferView", 7}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}});
  s.j["animations"][0]["samplers"][0]["input"] = 8;
  s.j["buffers"][0]["byteLength"] = bin.size();
  s.bin = bin;
  EXPECT_EQ(code_of(s.bytes()), md2::Code::IMPORT_OVER_LIMIT);
}

TEST(ImportBuild, ClipNamesComeBackAsTheirClips) {
  // A long clip name and two clips of one name keep their frame ranges through the names.
  md2::ImportedMesh m;
  m.texcoords = {{0, 0}, {1, 0}, {0, 1}};
  m.indices = {0, 1, 2};
  for (int f = 0; f < 30; ++f) m.frames.push_back({"", {{0, 0, 0}, {1, 0, static_cast<float>(f)}, {0, 1, 0}}, {}});
  m.clips = {{"ArmatureAction_walk", 0, 11, 10, true},
             {"mixamo.com", 12, 19, 10, true},
             {"mixamo.com", 20, 24, 10, true},
             {"pain1", 25, 29, 10, true}};
  const md2::BuildResult b = md2::build_model(m, {});
  ASSERT_TRUE(b.model);
  for (const md2::Frame& f : b.model->frames) EXPECT_LE(f.name.size(), 15u) << f.name;
  const std::vector<md2::Clip> clips = md2::clips_by_stem(*b.model);
  ASSERT_EQ(clips.size(), 4u);
  for (std::size_t c = 0; c < 4; ++c) {
    EXPECT_EQ(clips[c].first, m.clips[c].first) << clips[c].name;
    EXPECT_EQ(clips[c].last, m.clips[c].last) << clips[c].name;
  }
  EXPECT_EQ(b.model->frames[25].name, "pain1_1");
}

}  // namespace
