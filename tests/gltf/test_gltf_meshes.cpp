// Several meshes in one glTF scene (write_gltf_meshes), as Quake 2 draws a player's weapon.md2
// with its tris.md2: read back independently (meshopt views with meshoptimizer's decoder, the
// accessors with the test reader), every clip key's positions of every mesh are its own MD2
// frame's (its last when it has fewer), within float precision or the quantisation budget.
#include <gtest/gtest.h>
#include <meshoptimizer.h>

#include <glm/common.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "support/gltf_reader.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

// Five vertices, three triangles; frames "stand01".. then "run01".. (two clips by stem). Every
// frame has its own scale and translation, and vertices lie far apart compared with a step.
md2::Model strip_model(uint32_t frames, float offset) {
  md2::Model m;
  m.skinwidth = 16;
  m.skinheight = 16;
  m.num_xyz = 5;
  m.skins = {"strip.pcx"};
  m.st = {{0, 0}, {16, 0}, {16, 16}, {0, 16}, {8, 8}};
  m.tris = {{{0, 1, 2}, {0, 1, 2}}, {{0, 2, 3}, {0, 2, 3}}, {{0, 3, 4}, {0, 3, 4}}};
  for (uint32_t f = 0; f < frames; ++f) {
    md2::Frame fr;
    fr.name = (f < frames / 2 ? "stand0" + std::to_string(f + 1) : "run0" + std::to_string(f - frames / 2 + 1));
    fr.scale = {0.5f + 0.1f * float(f), 0.25f, 1.0f + 0.05f * float(f)};
    fr.translate = {offset, -2.0f + float(f), 3.0f};
    for (uint32_t v = 0; v < m.num_xyz; ++v)
      fr.verts.push_back(
          {{uint8_t((v * 50 + f * 7) % 256), uint8_t((v * 30 + f * 13) % 256), uint8_t((v * 45 + f * 3) % 256)},
           uint8_t((v + f) % 162)});
    m.frames.push_back(fr);
  }
  m.glcmds = md2::make_glcmds(m);
  return m;
}

// A solid-colour PNG skin.
md2::GltfSkin skin(const std::string& name, uint8_t red) {
  md2::RgbaImage img;
  img.width = img.height = 2;
  img.pixels.assign(16, red);
  return {name, md2::encode_png(img)};
}

// Replaces every EXT_meshopt_compression view by its decoded bytes, as a client would see it.
Gltf decompress(Gltf g) {
  const std::vector<std::byte> compressed = g.bin;
  for (auto& bv : g.j["bufferViews"]) {
    if (!bv.contains("extensions") || !bv["extensions"].contains("EXT_meshopt_compression")) continue;
    const auto& e = bv["extensions"]["EXT_meshopt_compression"];
    const std::size_t count = e["count"], stride = e["byteStride"], length = e["byteLength"];
    const auto* src = reinterpret_cast<const unsigned char*>(compressed.data() + e.value("byteOffset", std::size_t{0}));
    std::vector<unsigned char> out(count * stride);
    const int rc = e["mode"] == "TRIANGLES" ? meshopt_decodeIndexBuffer(out.data(), count, stride, src, length)
                                            : meshopt_decodeVertexBuffer(out.data(), count, stride, src, length);
    EXPECT_EQ(rc, 0);
    if (e.value("filter", std::string("NONE")) == "OCTAHEDRAL") meshopt_decodeFilterOct(out.data(), count, stride);
    while (g.bin.size() % 4) g.bin.push_back(std::byte{0});
    bv["buffer"] = 0;
    bv["byteOffset"] = g.bin.size();
    bv.erase("extensions");
    const auto* o = reinterpret_cast<const std::byte*>(out.data());
    g.bin.insert(g.bin.end(), o, o + out.size());
  }
  return g;
}

enum class Form { float_, quantized, meshopt };

md2::GltfOptions options(Form form) {
  md2::GltfOptions o;
  o.quantize = form == Form::quantized;
  if (form == Form::meshopt) o.compression = md2::GltfCompression::meshopt;
  return o;
}

// A body (6 frames) and two weapons: one with as many frames, one with 4 (it holds its last).
struct MeshesScene {
  std::vector<md2::Model> models{strip_model(6, 0.0f), strip_model(6, 40.0f), strip_model(4, -40.0f)};
  std::vector<md2::Clip> clips = md2::clips_by_stem(models[0]);
  std::vector<md2::GltfSkin> body_skins{skin("red", 200), skin("blue", 40), skin("green", 120)};
  std::vector<md2::GltfSkin> weapon_skins{skin("weapon", 90), skin("blue", 40)};
  std::vector<md2::GltfMesh> meshes() const {
    return {{&models[0], {}, body_skins, "body", {}, {}},
            {&models[1], {}, weapon_skins, "weapon", {}, {}},
            {&models[2], {}, {}, "w_short", {}, {}}};
  }
};

// Mesh `node`'s positions with the given target weights, through the node's transform.
std::vector<glm::dvec3> positions(const Gltf& g, std::size_t node, const std::vector<double>& weights) {
  const auto& n = g.j["nodes"][node];
  const auto& prim = g.j["meshes"][n["mesh"].get<std::size_t>()]["primitives"][0];
  std::vector<double> p = g.read(prim["attributes"]["POSITION"]);
  for (std::size_t t = 0; t < weights.size(); ++t) {
    if (weights[t] == 0) continue;
    const std::vector<double> d = g.read(prim["targets"][t]["POSITION"]);
    for (std::size_t i = 0; i < p.size(); ++i) p[i] += weights[t] * d[i];
  }
  glm::dvec3 tr(0.0), sc(1.0);
  for (int k = 0; k < 3; ++k) {
    if (n.contains("translation")) tr[k] = n["translation"][k];
    if (n.contains("scale")) sc[k] = n["scale"][k];
  }
  std::vector<glm::dvec3> out;
  for (std::size_t i = 0; i + 2 < p.size(); i += 3) out.push_back(tr + sc * glm::dvec3(p[i], p[i + 1], p[i + 2]));
  return out;
}

// Every glTF vertex is one of the frame's MD2 vertices within `tolerance` per axis (scene
// units), and every MD2 vertex is met.
void expect_frame(const std::vector<glm::dvec3>& got, const md2::Frame& frame, glm::dvec3 tolerance, float scale,
                  const std::string& where) {
  std::vector<bool> met(frame.verts.size(), false);
  for (const glm::dvec3& p : got) {
    bool found = false;
    for (uint32_t x = 0; x < frame.verts.size() && !found; ++x) {
      const glm::dvec3 d = glm::abs(p - glm::dvec3(md2::gltf_position(frame, x, scale)));
      found = d.x <= tolerance.x && d.y <= tolerance.y && d.z <= tolerance.z;
      if (found) met[x] = true;
    }
    EXPECT_TRUE(found) << where << ": a vertex matches no MD2 vertex of " << frame.name;
  }
  EXPECT_EQ(std::count(met.begin(), met.end(), true), static_cast<long>(met.size())) << where;
}

// Each animation's key k of mesh m shows MD2 frame min(first + k % n, frames - 1).
void check_follow(Form form, uint32_t base_frame = 0) {
  const MeshesScene s;
  md2::GltfOptions o = options(form);
  o.base_frame = base_frame;
  const Gltf g = decompress(Gltf::from_glb(md2::write_gltf_meshes(s.meshes(), s.clips, o).glb()));
  ASSERT_EQ(g.j["animations"].size(), s.clips.size());
  for (std::size_t a = 0; a < s.clips.size(); ++a) {
    const md2::Clip& c = s.clips[a];
    const auto& anim = g.j["animations"][a];
    ASSERT_EQ(anim["channels"].size(), s.models.size());
    const std::vector<double> times = g.read(anim["samplers"][0]["input"]);
    for (std::size_t ch = 0; ch < s.models.size(); ++ch) {
      const auto& channel = anim["channels"][ch];
      const std::size_t node = channel["target"]["node"];
      ASSERT_EQ(node, ch);
      const auto& sampler = anim["samplers"][channel["sampler"].get<std::size_t>()];
      EXPECT_EQ(sampler["input"], anim["samplers"][0]["input"]) << "the key times are shared";
      const std::vector<double> w = g.read(sampler["output"]);
      const std::size_t targets = w.size() / times.size();
      const md2::Model& m = s.models[node];
      for (std::size_t k = 0; k < times.size(); ++k) {
        const std::vector<double> wk(w.begin() + long(k * targets), w.begin() + long((k + 1) * targets));
        EXPECT_LE(std::count(wk.begin(), wk.end(), 1.0), 1);
        const uint32_t f =
            std::min<uint32_t>(c.first + uint32_t(k) % (c.last - c.first + 1), uint32_t(m.frames.size() - 1));
        const glm::dvec3 step = glm::dvec3(md2::gltf_direction(glm::abs(m.frames[f].scale))) * double(o.scale);
        const glm::dvec3 tolerance = form == Form::float_ ? glm::dvec3(1e-5) : step * 0.5 + 1e-7;
        expect_frame(positions(g, node, wk), m.frames[f], tolerance, o.scale,
                     c.name + " key " + std::to_string(k) + " node " + std::to_string(node));
      }
    }
  }
}

}  // namespace

TEST(GltfMeshes, EachMeshOnItsOwnNode) {
  const MeshesScene s;
  md2::GltfOptions o;
  o.name = "player";
  const md2::GltfOutput out = md2::write_gltf_meshes(s.meshes(), s.clips, o);
  const Gltf g = Gltf::from_glb(out.glb());
  EXPECT_EQ(g.j["scenes"][0]["name"], "player");
  EXPECT_EQ(g.j["scenes"][0]["nodes"], nlohmann::json::array({0, 1, 2}));
  ASSERT_EQ(g.j["meshes"].size(), 3u);
  const std::vector<std::string> names{"body", "weapon", "w_short"};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(g.j["nodes"][i]["name"], names[i]);
    EXPECT_EQ(g.j["meshes"][g.j["nodes"][i]["mesh"].get<std::size_t>()]["name"], names[i]);
  }
  for (const auto& anim : g.j["animations"]) {
    ASSERT_EQ(anim["channels"].size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(anim["channels"][i]["target"]["node"], i);
      EXPECT_EQ(anim["channels"][i]["target"]["path"], "weights");
    }
  }
  // Sums over meshes: 3 triangles each; 5 + 5 + 3 targets (every frame but the base).
  EXPECT_EQ(out.stats.triangles, 9u);
  EXPECT_EQ(out.stats.targets, 13u);
  EXPECT_EQ(out.stats.vertices_in, 15u);
  EXPECT_EQ(out.stats.skins, 5u);
  EXPECT_EQ(out.stats.clips, 2u);
}

TEST(GltfMeshes, FloatMeshesFollowTheFirstMeshsFrames) { check_follow(Form::float_); }
TEST(GltfMeshes, QuantizedMeshesFollowWithinTheBudget) { check_follow(Form::quantized); }
TEST(GltfMeshes, MeshoptMeshesFollowWithinTheBudget) { check_follow(Form::meshopt); }
// Base frame 5: the short weapon's base is its last frame (what it shows with the body's 5).
TEST(GltfMeshes, BaseFramePastAShortMeshsEnd) {
  check_follow(Form::float_, 5);
  check_follow(Form::quantized, 5);
}

TEST(GltfMeshes, EachQuantizedNodeHasItsOwnDequantisation) {
  const MeshesScene s;
  const Gltf g = Gltf::from_glb(md2::write_gltf_meshes(s.meshes(), s.clips, options(Form::quantized)).glb());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(g.j["nodes"][i].contains("translation"));
    EXPECT_TRUE(g.j["nodes"][i].contains("scale"));
  }
  EXPECT_NE(g.j["nodes"][0]["translation"], g.j["nodes"][1]["translation"]);
}

TEST(GltfMeshes, VariantsMapOtherMeshesByName) {
  const MeshesScene s;
  const Gltf g = Gltf::from_glb(md2::write_gltf_meshes(s.meshes(), s.clips, {}).glb());
  const auto& variants = g.j["extensions"]["KHR_materials_variants"]["variants"];
  ASSERT_EQ(variants.size(), 3u);
  EXPECT_EQ(variants[1]["name"], "blue");
  // Materials: body red, blue, green (0-2), weapon's weapon, blue (3-4), the short weapon's
  // untextured (5).
  ASSERT_EQ(g.j["materials"].size(), 6u);
  EXPECT_EQ(g.j["materials"][5]["name"], "untextured");
  const auto prim = [&](std::size_t m) -> const nlohmann::json& { return g.j["meshes"][m]["primitives"][0]; };
  EXPECT_EQ(prim(0)["material"], 0);
  EXPECT_EQ(prim(1)["material"], 3);
  EXPECT_EQ(prim(2)["material"], 5);
  const auto& body = prim(0)["extensions"]["KHR_materials_variants"]["mappings"];
  ASSERT_EQ(body.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(body[i]["material"], i);
    EXPECT_EQ(body[i]["variants"], nlohmann::json::array({i}));
  }
  // The weapon's "blue" shows in variant 1; in red and green it keeps its default material.
  const auto& weapon = prim(1)["extensions"]["KHR_materials_variants"]["mappings"];
  ASSERT_EQ(weapon.size(), 1u);
  EXPECT_EQ(weapon[0]["material"], 4);
  EXPECT_EQ(weapon[0]["variants"], nlohmann::json::array({1}));
  EXPECT_FALSE(prim(2).contains("extensions"));
  // The weapon's blue is the body's blue image: written once (red, blue, green, weapon).
  EXPECT_EQ(g.j["images"].size(), 4u);
  EXPECT_EQ(g.j["materials"][4]["pbrMetallicRoughness"]["baseColorTexture"]["index"],
            g.j["materials"][1]["pbrMetallicRoughness"]["baseColorTexture"]["index"]);
}

TEST(GltfMeshes, ImageUrisRunOverEveryMeshsSkins) {
  MeshesScene s;
  s.weapon_skins = {skin("weapon", 90)};
  md2::GltfOptions o;
  o.binary = false;
  o.bin_uri = "p.bin";
  o.image_uris = {"red.png", "blue.png", "green.png", "w_weapon.png"};
  const nlohmann::json j = nlohmann::json::parse(md2::write_gltf_meshes(s.meshes(), s.clips, o).json);
  ASSERT_EQ(j["images"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(j["images"][i]["uri"], o.image_uris[i]);
}

TEST(GltfMeshes, OneMeshIsWriteGltf) {
  const MeshesScene s;
  for (const Form form : {Form::float_, Form::quantized, Form::meshopt})
    for (const bool binary : {true, false}) {
      md2::GltfOptions o = options(form);
      o.binary = binary;
      o.name = "body";
      const md2::GltfMesh one{&s.models[0], {}, s.body_skins, "body", {}, {}};
      const md2::GltfOutput a = md2::write_gltf(s.models[0], s.clips, s.body_skins, o);
      const md2::GltfOutput b = md2::write_gltf_meshes(std::span(&one, 1), s.clips, o);
      EXPECT_EQ(a.glb_head, b.glb_head);
      EXPECT_EQ(a.glb_bin_head, b.glb_bin_head);
      EXPECT_EQ(a.json, b.json);
      EXPECT_EQ(a.bin, b.bin);
    }
}

TEST(GltfMeshes, FloatFramesForAMesh) {
  const MeshesScene s;
  std::vector<md2::FloatFrame> frames;
  for (const md2::Frame& f : s.models[1].frames) frames.push_back(md2::decode_frame(f));
  std::vector<md2::GltfMesh> meshes = s.meshes();
  meshes[1].frames = frames;
  const md2::GltfOutput a = md2::write_gltf_meshes(s.meshes(), s.clips, {});
  const md2::GltfOutput b = md2::write_gltf_meshes(meshes, s.clips, {});
  EXPECT_EQ(a.bin, b.bin) << "the same frames, decoded here or by the writer";
}

TEST(GltfMeshes, DracoCompressesEachStaticMesh) {
  const md2::Model body = strip_model(1, 0.0f), weapon = strip_model(1, 40.0f);
  const std::vector<md2::GltfMesh> meshes{{&body, {}, {}, "body", {}, {}}, {&weapon, {}, {}, "weapon", {}, {}}};
  md2::GltfOptions o;
  o.compression = md2::GltfCompression::draco;
  const md2::GltfOutput out = md2::write_gltf_meshes(meshes, {}, o);
  EXPECT_FALSE(out.stats.draco_skipped);
  const Gltf g = Gltf::from_glb(out.glb());
  for (std::size_t m = 0; m < 2; ++m)
    EXPECT_TRUE(g.j["meshes"][m]["primitives"][0]["extensions"].contains("KHR_draco_mesh_compression"));
  EXPECT_EQ(g.j["extensionsUsed"], nlohmann::json::array({"KHR_draco_mesh_compression"}));
  // With morph targets in one mesh Draco is skipped there (and said), kept for the static one.
  const md2::Model animated = strip_model(6, 0.0f);
  const std::vector<md2::GltfMesh> mixed{{&animated, {}, {}, "body", {}, {}}, {&weapon, {}, {}, "weapon", {}, {}}};
  const md2::GltfOutput out2 = md2::write_gltf_meshes(mixed, md2::clips_by_stem(animated), o);
  EXPECT_TRUE(out2.stats.draco_skipped);
  const Gltf g2 = Gltf::from_glb(out2.glb());
  EXPECT_FALSE(g2.j["meshes"][0]["primitives"][0].contains("extensions"));
  EXPECT_TRUE(g2.j["meshes"][1]["primitives"][0]["extensions"].contains("KHR_draco_mesh_compression"));
}

// The Khronos glTF-Validator over two-mesh outputs with three variants, when `make npm` has
// installed it (build/npm): 0 errors, 0 warnings.
TEST(GltfMeshes, ValidatorAcceptsTwoMeshScenes) {
  const fs::path dir = temp_dir();
  MeshesScene s;
  s.models.pop_back();
  std::vector<md2::GltfMesh> meshes = s.meshes();
  meshes.pop_back();
  for (const Form form : {Form::float_, Form::quantized, Form::meshopt}) {
    const md2::GltfOutput out = md2::write_gltf_meshes(meshes, s.clips, options(form));
    write_bytes(dir / ("two_" + std::to_string(int(form)) + ".glb"), out.glb());
  }
  const fs::path modules = fs::path(MD2_SOURCE_DIR) / "build" / "npm" / "node_modules";
  if (!fs::exists(modules / "gltf-validator") || std::system("node --version >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "no node or no " << modules << "/gltf-validator: written to " << dir << ", not validated";
  const std::string cmd = "node " + (fs::path(MD2_SOURCE_DIR) / "tests" / "clients" / "validate.mjs").string() + " " +
                          modules.string() + " " + dir.string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}
