// What the VAT tests share: the bake they expect (bake-frames' rule, computed here from the
// library's bake), bake-frames --format vat run on the sample, and its files read back on their
// own (textures with OpenImageIO, the mesh with the tests' glTF reader).
#pragma once

#include <OpenImageIO/imageio.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gltf_reader.hpp"
#include "helpers.hpp"

namespace md2test {

constexpr float kScale = 1.0f / 32.0f;

// Every clip (automatic grouping) baked at `rate` from 100 ms keyframes, frames in row order.
struct Bake {
  std::vector<md2::BakedClip> clips;
  std::vector<md2::FloatFrame> frames;
};
inline Bake bake(const md2::Model& m, double rate) {
  Bake b;
  for (const md2::Clip& c : md2::make_clips(m, md2::ClipMode::automatic)) {
    b.clips.push_back(md2::bake_clip(c, md2::steps_per_interval(100.0, 1000.0 / rate)));
    for (const md2::BakeSample& s : b.clips.back().samples) b.frames.push_back(md2::bake_frame(m, s));
  }
  return b;
}

// A vertex where the glTF writer puts it: glTF axes, metres.
inline glm::vec3 vertex_at(const md2::FloatFrame& f, uint32_t v) {
  return md2::gltf_direction(f.positions[v]) * kScale;
}

struct Texels {
  uint32_t width = 0, height = 0;
  std::vector<float> texels;  // RGBA; 8- and 16-bit images as OpenImageIO scales them to 0..1
};
inline Texels read_texels(const std::filesystem::path& p) {
  Texels t;
  auto in = OIIO::ImageInput::open(p.string());
  EXPECT_TRUE(in) << p.string() << ": " << OIIO::geterror();
  if (!in) return t;
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.nchannels, 4) << p.string();
  t.width = static_cast<uint32_t>(spec.width);
  t.height = static_cast<uint32_t>(spec.height);
  t.texels.assign(std::size_t{t.width} * t.height * 4, 0.0f);
  EXPECT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, t.texels.data())) << in->geterror();
  return t;
}

// bake-frames --format vat --rate RATE on the sample written into dir, -o dir/out/s.
struct VatFiles {
  bool ok = false;
  int code = -1;
  std::string err;
  nlohmann::json json;  // s_vat.json's one object
};
inline VatFiles bake_vat(const std::filesystem::path& dir, const std::vector<std::string>& extra,
                         const std::string& rate = "30") {
  std::filesystem::create_directories(dir);
  write_sample(dir);
  std::vector<std::string> args = {"bake-frames", (dir / "sample.md2").string(), "--format", "vat", "--rate", rate,
                                   "-o",          (dir / "out" / "s").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const CliResult r = run_cli(args);
  VatFiles v{r.code == 0, r.code, r.err, {}};
  if (v.ok) v.json = nlohmann::json::parse(read_text(dir / "out" / "s_vat.json")).at(0);
  return v;
}

inline glm::vec3 json_bound(const nlohmann::json& j, const std::string& which) {
  return {j["Bound " + which + " X"].get<float>(), j["Bound " + which + " Y"].get<float>(),
          j["Bound " + which + " Z"].get<float>()};
}

// The static mesh as a client reads it.
struct VatGlb {
  Gltf g;
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec2> uv0, uv1;
  std::vector<uint32_t> indices;
  md2::RgbaImage skin;
};
inline VatGlb read_vat_glb(const std::filesystem::path& p) {
  VatGlb v{Gltf::from_glb(read_bytes(p)), {}, {}, {}, {}, {}, {}};
  const nlohmann::json& prim = v.g.j["meshes"][0]["primitives"][0];
  const auto vec3s = [&](const char* name) {
    const std::vector<double> d = v.g.read(prim["attributes"][name]);
    std::vector<glm::vec3> out(d.size() / 3);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
    return out;
  };
  const auto vec2s = [&](const char* name) {
    std::vector<glm::vec2> out;
    if (!prim["attributes"].contains(name)) return out;
    const std::vector<double> d = v.g.read(prim["attributes"][name]);
    for (std::size_t i = 0; i + 1 < d.size(); i += 2) out.emplace_back(d[i], d[i + 1]);
    return out;
  };
  v.positions = vec3s("POSITION");
  v.normals = vec3s("NORMAL");
  v.uv0 = vec2s("TEXCOORD_0");
  v.uv1 = vec2s("TEXCOORD_1");
  for (const double i : v.g.read(prim["indices"])) v.indices.push_back(static_cast<uint32_t>(i));
  if (v.g.j.contains("images")) v.skin = glb_image(v.g, 0);
  return v;
}

}  // namespace md2test
