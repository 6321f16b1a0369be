// The glTF writer, read back with an independent reader: every frame's positions and normals,
// the axis transform, winding, clips and their weights, skins and variants.
#include <gtest/gtest.h>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>

#include "gltf/writer/rounding.hpp"  // internal: the quantiser's rounding against lround
#include "support/gltf_reader.hpp"
#include "support/helpers.hpp"

using namespace md2test;

namespace {

struct Written {
  md2::Model model;
  std::vector<md2::Clip> clips;
  Gltf g;
};

// skins copies of the sample skin; distinct: each copy recoloured so no two images are equal.
Written write_sample(md2::GltfOptions o = {}, int skins = 1, bool distinct = false) {
  const md2::Sample s = md2::make_sample();
  std::vector<md2::GltfSkin> sk;
  for (int i = 0; i < skins; ++i) {
    md2::IndexedImage img = s.skin;
    if (distinct) img.palette[2][0] = static_cast<uint8_t>(40 + i);
    sk.push_back({"skin" + std::to_string(i), md2::encode_png(md2::to_rgba(img))});
  }
  Written w{s.model, md2::clips_by_stem(s.model), {}};
  const md2::GltfOutput out = md2::write_gltf(w.model, w.clips, sk, o);
  w.g = Gltf::from_glb(out.glb());
  return w;
}

glm::vec3 at(const std::vector<double>& v, std::size_t i) {
  return {float(v[3 * i]), float(v[3 * i + 1]), float(v[3 * i + 2])};
}

const nlohmann::json& primitive(const Gltf& g) { return g.j["meshes"][0]["primitives"][0]; }

}  // namespace

TEST(Expand, WeldsOnXyzStPairs) {
  md2::Model m = tiny_model();
  // A second triangle reusing xyz 0 and 1 with the same st, and xyz 2 with another st.
  m.st.push_back({4, 4});
  m.tris.push_back({{0, 1, 2}, {0, 1, 3}});
  const md2::ExpandedMesh e = md2::expand(m);
  EXPECT_EQ(e.xyz.size(), 4u);  // (0,0) (2,2) (1,1) (2,3)
  EXPECT_EQ(e.indices.size(), 6u);
  EXPECT_EQ(e.indices[3], e.indices[0]);
  for (std::size_t i = 0; i < e.indices.size(); ++i) {
    const md2::Triangle& t = m.tris[i / 3];
    EXPECT_EQ(e.xyz[e.indices[i]], t.xyz[i % 3]);
    EXPECT_EQ(e.st[e.indices[i]], t.st[i % 3]);
  }
}

TEST(Expand, DropsDegenerateTriangles) {
  md2::Model m = tiny_model();
  m.tris.push_back({{1, 1, 2}, {0, 1, 2}});
  const md2::ExpandedMesh e = md2::expand(m);
  EXPECT_EQ(e.degenerate_dropped, 1u);
  EXPECT_EQ(e.indices.size(), 3u);
}

TEST(Gltf, EveryFrameIsBasePlusItsTarget) {
  const Written w = write_sample();
  const md2::ExpandedMesh e = md2::expand(w.model);
  const auto& p = primitive(w.g);
  const auto base = w.g.read(p["attributes"]["POSITION"]);
  const auto base_n = w.g.read(p["attributes"]["NORMAL"]);
  ASSERT_EQ(base.size(), 3 * e.xyz.size());
  ASSERT_EQ(p["targets"].size(), w.model.frames.size() - 1);  // no sample frame equals the base
  const md2::Bounds b = md2::model_bounds(w.model);
  const float tol = 1e-5f * glm::length(b.max - b.min) / 32.0f + 1e-7f;
  for (std::size_t f = 0; f < w.model.frames.size(); ++f) {
    std::vector<double> dp(base.size(), 0.0), dn(base.size(), 0.0);
    if (f > 0) {
      dp = w.g.read(p["targets"][f - 1]["POSITION"]);
      dn = w.g.read(p["targets"][f - 1]["NORMAL"]);
    }
    for (std::size_t v = 0; v < e.xyz.size(); ++v) {
      const glm::vec3 got = at(base, v) + at(dp, v);
      // The documented transform: glTF (x, y, z) = Quake (y, z, x) / 32.
      const glm::vec3 q = md2::position(w.model.frames[f], e.xyz[v]);
      const glm::vec3 want = glm::vec3(q.y, q.z, q.x) / 32.0f;
      ASSERT_LE(glm::length(got - want), tol) << "frame " << f << " vertex " << v;
      const glm::vec3 qn = md2::normal(w.model.frames[f].verts[e.xyz[v]].normal);
      ASSERT_LE(glm::length(at(base_n, v) + at(dn, v) - glm::vec3(qn.y, qn.z, qn.x)), 1e-5f);
    }
  }
  EXPECT_EQ(w.g.j["meshes"][0]["extras"]["targetNames"][0], "stand02");
}

TEST(Gltf, TexcoordsAreStOverSkinSizeOrTexelCentres) {
  const md2::Model m = md2::make_sample().model;
  const md2::ExpandedMesh e = md2::expand(m);
  for (const md2::UvMode mode : {md2::UvMode::skin, md2::UvMode::engine}) {
    md2::GltfOptions o;
    o.uv = mode;
    const Written w = write_sample(o);
    const auto uv = w.g.read(primitive(w.g)["attributes"]["TEXCOORD_0"]);
    const float off = mode == md2::UvMode::engine ? 0.5f : 0.0f;
    for (std::size_t v = 0; v < e.xyz.size(); ++v) {
      EXPECT_FLOAT_EQ(float(uv[2 * v]), (m.st[e.st[v]].s + off) / 128.0f);
      EXPECT_FLOAT_EQ(float(uv[2 * v + 1]), (m.st[e.st[v]].t + off) / 64.0f);
    }
  }
}

TEST(Gltf, StandsUprightFacingPlusZWithCounterClockwiseFaces) {
  const Written w = write_sample();
  const auto& p = primitive(w.g);
  const auto pos = w.g.read(p["attributes"]["POSITION"]);
  const auto idx = w.g.read(p["indices"]);
  EXPECT_EQ(w.g.j["accessors"][p["indices"].get<int>()]["componentType"], 5123);  // uint16
  // Height: 56 Quake units at 1/32 m.
  const auto& acc = w.g.j["accessors"][p["attributes"]["POSITION"].get<int>()];
  EXPECT_NEAR(acc["max"][1].get<double>() - acc["min"][1].get<double>(), 56.0 / 32.0, 0.02);
  // Signed volume of a closed mesh is positive when faces wind counter-clockwise seen from outside.
  double volume = 0;
  for (std::size_t t = 0; t < idx.size(); t += 3) {
    const glm::dvec3 a = at(pos, std::size_t(idx[t])), b = at(pos, std::size_t(idx[t + 1])),
                     c = at(pos, std::size_t(idx[t + 2]));
    volume += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  EXPECT_GT(volume, 0.0);
  // The face texture (head front, st tile 4) is on the side with the largest z: forward.
  const md2::ExpandedMesh e = md2::expand(w.model);
  double face_z = -1e9, other_z = -1e9;
  for (std::size_t v = 0; v < e.xyz.size(); ++v) {
    double& z = e.st[v] >= 16 ? face_z : other_z;  // st 16..19 are the face tile's corners
    z = std::max(z, pos[3 * v + 2]);
  }
  EXPECT_GE(face_z, other_z - 1e-6);
}

TEST(Gltf, OneAnimationPerClipWithOneHotWeights) {
  for (const md2::WeightsLayout layout : {md2::WeightsLayout::sparse, md2::WeightsLayout::dense}) {
    md2::GltfOptions o;
    o.weights = layout;
    const Written w = write_sample(o);
    const std::size_t targets = w.model.frames.size() - 1;
    ASSERT_EQ(w.g.j["animations"].size(), w.clips.size());
    for (std::size_t c = 0; c < w.clips.size(); ++c) {
      const md2::Clip& clip = w.clips[c];
      const auto& anim = w.g.j["animations"][c];
      EXPECT_EQ(anim["name"], clip.name);
      const auto& s = anim["samplers"][0];
      EXPECT_EQ(s["interpolation"], "LINEAR");
      EXPECT_EQ(anim["channels"][0]["target"]["path"], "weights");
      const auto times = w.g.read(s["input"]);
      const auto weights = w.g.read(s["output"]);
      const std::size_t n = clip.last - clip.first + 1;
      ASSERT_EQ(times.size(), clip.loop ? n + 1 : n) << clip.name;  // a loop closes on its first frame
      ASSERT_EQ(weights.size(), times.size() * targets);
      if (layout == md2::WeightsLayout::sparse) {
        EXPECT_TRUE(w.g.j["accessors"][s["output"].get<int>()].contains("sparse"));
      }
      for (std::size_t k = 0; k < times.size(); ++k) {
        EXPECT_NEAR(times[k], double(k) / 10.0, 1e-6);
        const std::size_t frame = clip.first + k % n;
        for (std::size_t t = 0; t < targets; ++t)
          ASSERT_EQ(weights[k * targets + t], frame > 0 && t == frame - 1 ? 1.0 : 0.0) << clip.name << " key " << k;
      }
    }
  }
}

TEST(Gltf, StepInterpolationAndFps) {
  md2::GltfOptions o;
  o.interpolation = md2::Interpolation::step;
  const md2::Sample s = md2::make_sample();
  auto clips = md2::clips_by_stem(s.model);
  for (auto& c : clips) c.fps = 30;
  const Gltf g = Gltf::from_glb(md2::write_gltf(s.model, clips, {}, o).glb());
  EXPECT_EQ(g.j["animations"][0]["samplers"][0]["interpolation"], "STEP");
  EXPECT_NEAR(g.read(g.j["animations"][0]["samplers"][0]["input"])[1], 1.0 / 30, 1e-6);
}

TEST(Gltf, NoSkinMeansAnUntexturedMaterialAndNoDummyImage) {
  const Written w = write_sample({}, 0);
  EXPECT_FALSE(w.g.j.contains("images"));
  ASSERT_EQ(w.g.j["materials"].size(), 1u);
  EXPECT_FALSE(w.g.j["materials"][0]["pbrMetallicRoughness"].contains("baseColorTexture"));
}

TEST(Gltf, SeveralSkinsBecomeMaterialVariants) {
  const Written w = write_sample({}, 2, true);
  EXPECT_EQ(w.g.j["images"].size(), 2u);
  EXPECT_EQ(w.g.j["images"][0]["mimeType"], "image/png");
  EXPECT_EQ(w.g.j["extensions"]["KHR_materials_variants"]["variants"].size(), 2u);
  const auto& mappings = primitive(w.g)["extensions"]["KHR_materials_variants"]["mappings"];
  ASSERT_EQ(mappings.size(), 2u);
  EXPECT_EQ(mappings[1]["material"], 1);
  EXPECT_EQ(primitive(w.g)["material"], 0);
  const std::set<std::string> used = w.g.j["extensionsUsed"];
  EXPECT_TRUE(used.count("KHR_materials_variants"));
  // The embedded PNG is a real PNG of the skin's size.
  const auto& view = w.g.j["bufferViews"][w.g.j["images"][0]["bufferView"].get<int>()];
  const std::byte* png = w.g.bin.data() + view.value("byteOffset", 0);
  EXPECT_EQ(std::memcmp(png + 1, "PNG", 3), 0);
}

TEST(Gltf, EqualSkinImagesAreWrittenOnce) {
  const Written w = write_sample({}, 3);  // three variants of one image
  EXPECT_EQ(w.g.j["images"].size(), 1u);
  EXPECT_EQ(w.g.j["textures"].size(), 1u);
  EXPECT_EQ(w.g.j["materials"].size(), 3u);
  EXPECT_EQ(w.g.j["materials"][2]["pbrMetallicRoughness"]["baseColorTexture"]["index"], 0);
}

TEST(Gltf, SeparateFilesNameTheirBinAndImages) {
  md2::GltfOptions o;
  o.binary = false;
  o.bin_uri = "robot.bin";
  o.image_uris = {"robot_skin0.png"};
  const md2::Sample s = md2::make_sample();
  const std::vector<md2::GltfSkin> sk = {{"skin", md2::encode_png(md2::to_rgba(s.skin))}};
  const md2::GltfOutput out = md2::write_gltf(s.model, md2::clips_by_stem(s.model), sk, o);
  EXPECT_TRUE(out.glb_head.empty());
  EXPECT_TRUE(out.glb_bin_head.empty());
  const auto j = nlohmann::json::parse(out.json);
  EXPECT_EQ(j["buffers"][0]["uri"], "robot.bin");
  EXPECT_EQ(j["buffers"][0]["byteLength"], out.bin.size());
  EXPECT_EQ(j["images"][0]["uri"], "robot_skin0.png");
}

TEST(Gltf, FramesEqualToTheBaseGetNoTarget) {
  md2::Model m = tiny_model();
  m.frames.push_back(m.frames[0]);  // frame 2 == frame 0
  m.frames[2].name = "idle03";
  const md2::GltfOutput out = md2::write_gltf(m, md2::clips_by_stem(m), {}, {});
  EXPECT_EQ(out.stats.targets, 1u);
  EXPECT_EQ(out.stats.zero_targets_dropped, 1u);
  const Gltf g = Gltf::from_glb(out.glb());
  const auto weights = g.read(g.j["animations"][0]["samplers"][0]["output"]);
  ASSERT_EQ(weights.size(), 4u);  // keys: frame 0, 1, 2, back to 0; one target
  EXPECT_EQ(weights, (std::vector<double>{0, 1, 0, 0}));
}

TEST(Gltf, BadNormalIndexGetsAFaceNormalNotZero) {
  md2::Model m = tiny_model();
  for (auto& v : m.frames[0].verts) v.normal = 200;
  const md2::GltfOutput out = md2::write_gltf(m, {}, {}, {});
  EXPECT_EQ(out.stats.normals_repaired, 3u);
  const Gltf g = Gltf::from_glb(out.glb());
  const auto n = g.read(primitive(g)["attributes"]["NORMAL"]);
  for (std::size_t v = 0; v < n.size() / 3; ++v) EXPECT_NEAR(glm::length(at(n, v)), 1.0f, 1e-5f);
}

TEST(PcxDecode, RoundTripsTheSampleSkin) {
  const md2::IndexedImage skin = md2::make_sample().skin;
  const md2::ImageResult r = md2::decode_pcx(md2::encode_pcx(skin));
  ASSERT_TRUE(r.image.has_value());
  EXPECT_EQ(*r.image, md2::to_rgba(skin));
  const md2::ImageResult viaDispatch = md2::decode_image(md2::encode_pcx(skin));
  ASSERT_TRUE(viaDispatch.image.has_value());
}

TEST(PcxDecode, DefectsHaveCodes) {
  const Bytes good = md2::encode_pcx(md2::make_sample().skin);
  Bytes bad_header = good;
  bad_header[3] = std::byte{4};
  EXPECT_EQ(md2::decode_pcx(bad_header).error->code, md2::Code::IMAGE_PCX_BAD_HEADER);
  EXPECT_EQ(md2::decode_pcx(Bytes(good.begin(), good.begin() + 50)).error->code, md2::Code::IMAGE_PCX_BAD_HEADER);
  Bytes no_palette(good.begin(), good.end() - 769);
  EXPECT_EQ(md2::decode_pcx(no_palette).error->code, md2::Code::IMAGE_PCX_NO_PALETTE);
  // Pixel data cut short, palette kept.
  Bytes truncated(300 + 769);
  std::copy(good.begin(), good.begin() + 300, truncated.begin());
  std::copy(good.end() - 769, good.end(), truncated.begin() + 300);
  const md2::ImageResult t = md2::decode_pcx(truncated);
  ASSERT_TRUE(t.error.has_value());
  EXPECT_EQ(t.error->code, md2::Code::IMAGE_PCX_TRUNCATED);
  EXPECT_EQ(md2::decode_image(Bytes(40, std::byte{0x55})).error->code, md2::Code::IMAGE_UNSUPPORTED);
}

TEST(PngEncode, DecodesBackToThePixels) {
  const md2::RgbaImage img = md2::to_rgba(md2::make_sample().skin);
  const md2::ImageResult r = md2::decode_image(md2::encode_png(img));
  ASSERT_TRUE(r.image.has_value());
  EXPECT_EQ(*r.image, img);
}

// The quantiser's inline rounding gives what std::lround did, clamped, on every half step from
// past -32767 to past 32767, the doubles either side of each, and NaN; to_i8 also counts the
// same values as clamped.
TEST(GltfRounding, TheInlineRoundingIsLroundClamped) {
  const auto want16 = [](double v) { return static_cast<int16_t>(std::clamp(std::lround(v), -32767L, 32767L)); };
  const auto want8 = [](double v, bool& clamped) {
    const long r = std::lround(v);
    clamped = r > 127 || r < -127;
    return static_cast<int8_t>(std::clamp(r, -127L, 127L));
  };
  for (int k = -2 * 32770; k <= 2 * 32770; ++k)
    for (const double v : {k * 0.5, std::nextafter(k * 0.5, -1e9), std::nextafter(k * 0.5, 1e9), k * 0.5 + 0.3}) {
      ASSERT_EQ(md2::gltf::to_i16(v), want16(v)) << v;
      uint64_t clamped = 0;
      bool want_clamped = false;
      ASSERT_EQ(md2::gltf::to_i8(v, &clamped), want8(v, want_clamped)) << v;
      ASSERT_EQ(clamped, want_clamped ? 1u : 0u) << v;
    }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  uint64_t clamped = 0;
  EXPECT_EQ(md2::gltf::to_i16(nan), -32767);
  EXPECT_EQ(md2::gltf::to_i8(nan, &clamped), -127);
  EXPECT_EQ(clamped, 1u);
}

namespace {

// The JSON array under a top-level key of compact JSON text, as written (the arrays compared
// hold no strings with brackets).
std::string raw_array(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\":[");
  if (at == std::string::npos) return {};
  const std::size_t open = json.find('[', at);
  int depth = 0;
  for (std::size_t i = open; i < json.size(); ++i) {
    depth += json[i] == '[' ? 1 : json[i] == ']' ? -1 : 0;
    if (depth == 0) return json.substr(open, i - open + 1);
  }
  return {};
}

std::string glb_json(const md2::GltfOutput& out) {
  const std::vector<std::byte> glb = out.glb();
  uint32_t length = 0;
  std::memcpy(&length, glb.data() + 12, 4);
  return std::string(reinterpret_cast<const char*>(glb.data()) + 20, length);
}

}  // namespace

// A GLB's accessors and buffer views are written as text of their own (gltf_json.cpp), a .gltf's
// through tinygltf's tree; the GLB's must be, byte for byte, what the tree's compact dump gives:
// the .gltf's arrays parsed and dumped compactly, for float, quantised and meshopt streams.
TEST(GltfJson, TheDirectAccessorAndViewTextIsTheTreesCompactDump) {
  const md2::Sample s = md2::make_sample();
  const std::vector<md2::Clip> clips = md2::make_clips(s.model, md2::ClipMode::automatic);
  for (const int mode : {0, 1, 2}) {
    md2::GltfOptions o;
    o.quantize = mode == 1;
    o.compression = mode == 2 ? md2::GltfCompression::meshopt : md2::GltfCompression::none;
    const md2::GltfOutput glb = md2::write_gltf(s.model, clips, {}, o);
    o.binary = false;
    o.bin_uri = "x.bin";
    const md2::GltfOutput text = md2::write_gltf(s.model, clips, {}, o);
    const nlohmann::json tree = nlohmann::json::parse(text.json);
    const std::string direct = glb_json(glb);
    for (const char* key : {"accessors", "bufferViews"}) {
      ASSERT_FALSE(raw_array(direct, key).empty()) << key;
      EXPECT_EQ(raw_array(direct, key), tree[key].dump()) << "mode " << mode << " " << key;
    }
    // The rest of the document: the same keys, in the same order, as the tree's.
    nlohmann::json glb_tree = nlohmann::json::parse(direct), same = tree;
    for (nlohmann::json* t : {&glb_tree, &same}) t->erase("buffers"), t->erase("images");
    EXPECT_EQ(glb_tree.dump(), same.dump()) << "mode " << mode;
  }
}
