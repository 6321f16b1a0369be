// glTF -> MD2 for characters of several materials (issue 40): every material's base colour goes
// into one skin atlas (a texture times its factor, a flat colour as a swatch, vertex colours
// baked in), and each triangle of the MD2 samples its own material's colour at its st.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <glm/common.hpp>

#include "support/glb_build.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

md2::RgbaImage solid_image(uint32_t w, uint32_t h, std::array<uint8_t, 3> rgb) {
  md2::RgbaImage img{w, h, {}};
  for (uint32_t i = 0; i < w * h; ++i) img.pixels.insert(img.pixels.end(), {rgb[0], rgb[1], rgb[2], 255});
  return img;
}

// 2x2 texels, black and white: uv (u, v) is white when floor(2u) + floor(2v) is odd.
md2::RgbaImage checker() {
  md2::RgbaImage img{2, 2, {}};
  for (const uint8_t c : {uint8_t{0}, uint8_t{255}, uint8_t{255}, uint8_t{0}})
    img.pixels.insert(img.pixels.end(), {c, c, c, 255});
  return img;
}

// A quad of `material` at x0 (two triangles), its texcoords spanning [0, uv]^2.
void add_quad(md2::ImportedMesh& m, uint32_t material, float x0, float uv) {
  const auto first = static_cast<uint32_t>(m.texcoords.size());
  const glm::vec2 corners[4] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  if (m.frames.empty()) m.frames.resize(1);
  for (const glm::vec2 c : corners) {
    m.texcoords.push_back(c * uv);
    m.frames[0].positions.push_back({x0 + 16.0f * c.x, 0.0f, 16.0f * c.y});
    m.vertex_material.push_back(material);
  }
  m.indices.insert(m.indices.end(), {first, first + 1, first + 3, first, first + 3, first + 2});
}

// The atlas's texel under a texcoord (nearest, as the software renderers sample).
std::array<uint8_t, 3> at_uv(const md2::RgbaImage& img, glm::vec2 uv) {
  const auto x = std::min(static_cast<uint32_t>(uv.x * static_cast<float>(img.width)), img.width - 1);
  const auto y = std::min(static_cast<uint32_t>(uv.y * static_cast<float>(img.height)), img.height - 1);
  const uint8_t* p = &img.pixels[(std::size_t{y} * img.width + x) * 4];
  return {p[0], p[1], p[2]};
}

// The remapped texcoord of a point (s, t) in [0, 1]^2 of quad q (its vertices 4q .. 4q + 3):
// the quad's mapping is affine, so its corners give it.
glm::vec2 inside_quad(const md2::ImportedMesh& m, std::size_t q, float s, float t) {
  const glm::vec2 a = m.texcoords[m.indices[6 * q]], b = m.texcoords[m.indices[6 * q + 1]],
                  c = m.texcoords[m.indices[6 * q + 5]];
  return a + s * (b - a) + t * (c - a);
}

int distance(std::array<uint8_t, 3> a, std::array<uint8_t, 3> b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

md2::ImportMaterial textured(const md2::RgbaImage& img, int index, std::array<float, 4> factor = {1, 1, 1, 1}) {
  return {"t" + std::to_string(index), factor, md2::encode_png(img), "t" + std::to_string(index) + ".png", index};
}

}  // namespace

// A texture, a texture times a factor, a flat colour, vertex colours and a tiled checker: each
// quad's texels in the atlas are its own material's.
TEST(ImportAtlas, EachMaterialKeepsItsColourAndATiledTextureRepeats) {
  md2::ImportedMesh m;
  m.materials = {textured(solid_image(8, 8, {0, 200, 0}), 0),
                 textured(solid_image(8, 8, {255, 255, 255}), 1, {0.0f, 0.0f, 1.0f, 1.0f}),
                 {"red", {0.8f, 0.05f, 0.05f, 1.0f}, {}, "", -1},
                 {"painted", {1, 1, 1, 1}, {}, "", -1},
                 textured(checker(), 2)};
  for (uint32_t q = 0; q < 5; ++q) add_quad(m, q, 20.0f * static_cast<float>(q), q == 4 ? 3.0f : 1.0f);
  m.colours.assign(m.texcoords.size(), glm::vec4(1.0f));
  for (uint32_t v = 12; v < 16; ++v) m.colours[v] = {1.0f, 1.0f, 0.0f, 1.0f};  // quad 3: yellow corners
  const std::vector<md2::Diagnostic> d = md2::atlas_materials(m);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].code, md2::Code::IMPORT_ATLAS);
  EXPECT_TRUE(m.materials.empty());
  const md2::ImageResult atlas = md2::decode_image(m.image);
  ASSERT_TRUE(atlas.image);
  const std::array<std::array<uint8_t, 3>, 4> want = {{{0, 200, 0}, {0, 0, 255}, {231, 63, 63}, {255, 255, 0}}};
  for (std::size_t q = 0; q < 4; ++q)
    for (const float s : {0.05f, 0.5f, 0.95f})
      for (const float t : {0.05f, 0.5f, 0.95f})
        EXPECT_LE(distance(at_uv(*atlas.image, inside_quad(m, q, s, t)), want[q]), 6)
            << "quad " << q << " at " << s << "," << t;
  // The checker tiles three times over its quad: every cell's centre is the checker's colour.
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      const float u = (0.25f + 0.5f * static_cast<float>(i)) / 3.0f, v = (0.25f + 0.5f * static_cast<float>(j)) / 3.0f;
      const uint8_t c = (i + j) % 2 ? 255 : 0;
      EXPECT_LE(distance(at_uv(*atlas.image, inside_quad(m, 4, u, v)), {c, c, c}), 6)
          << "checker cell " << i << "," << j;
    }
}

// One texture with a white factor and no vertex colours is the skin as it is: nothing changes.
TEST(ImportAtlas, OneTextureIsLeftAsItIs) {
  md2::ImportedMesh m;
  m.materials = {textured(solid_image(4, 4, {9, 9, 9}), 0), textured(solid_image(4, 4, {9, 9, 9}), 0)};
  add_quad(m, 0, 0.0f, 1.0f);
  add_quad(m, 1, 20.0f, 1.0f);  // a second material on the same image: the same look
  const std::vector<glm::vec2> before = m.texcoords;
  EXPECT_TRUE(md2::atlas_materials(m).empty());
  EXPECT_EQ(m.texcoords, before);
  EXPECT_EQ(m.materials.size(), 2u);
}

// Islands get texels by their surface: a quad four times as large gets about four times the
// texels of the same texture.
TEST(ImportAtlas, TexelsFollowTheSurface) {
  md2::ImportedMesh m;
  m.materials = {textured(solid_image(512, 512, {200, 0, 0}), 0), textured(solid_image(512, 512, {0, 0, 200}), 1)};
  add_quad(m, 0, 0.0f, 1.0f);
  add_quad(m, 1, 40.0f, 1.0f);
  for (uint32_t v = 4; v < 8; ++v) m.frames[0].positions[v] = (m.frames[0].positions[v] - glm::vec3(40, 0, 0)) * 2.0f;
  md2::AtlasOptions o;
  o.max_side = 256;  // too small for both at their size: they share it by surface
  ASSERT_EQ(md2::atlas_materials(m, o).size(), 1u);
  const glm::vec2 small = m.texcoords[3] - m.texcoords[0], large = m.texcoords[7] - m.texcoords[4];
  const float ratio = (large.x * large.y) / (small.x * small.y);
  EXPECT_NEAR(ratio, 4.0f, 0.6f);
}

// ---- the whole path: a glTF of three materials to an MD2 whose skin gives each its colour.
namespace {

Bytes three_materials_glb() {
  std::vector<uint8_t> bin;
  std::vector<float> pos, uv, colour;
  std::vector<uint16_t> idx;
  for (int q = 0; q < 3; ++q)
    for (const glm::vec2 c : {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(0, 1), glm::vec2(1, 1)}) {
      pos.insert(pos.end(), {static_cast<float>(q) * 1.0f + 0.8f * c.x, 0.8f * c.y, 0.0f});
      uv.insert(uv.end(), {c.x, 1.0f - c.y});
      colour.insert(colour.end(), {0.0f, 0.0f, 1.0f, 1.0f});
    }
  const std::vector<uint16_t> quad = {0, 1, 3, 0, 3, 2};
  const std::vector<uint8_t> png = [] {
    const std::vector<std::byte> b = md2::encode_png(solid_image(16, 16, {0, 200, 0}));
    std::vector<uint8_t> out(b.size());
    std::memcpy(out.data(), b.data(), b.size());
    return out;
  }();
  const std::size_t o_pos = append(bin, pos), o_uv = append(bin, uv), o_col = append(bin, colour),
                    o_idx = append(bin, quad), o_png = append(bin, png);
  using nlohmann::json;
  const auto view = [](std::size_t at, std::size_t len) {
    return json{{"buffer", 0}, {"byteOffset", at}, {"byteLength", len}};
  };
  json accessors = json::array(), prims = json::array();
  for (int q = 0; q < 3; ++q) {
    const int a = static_cast<int>(accessors.size());
    accessors.push_back({{"bufferView", 0},
                         {"byteOffset", 48 * q},
                         {"componentType", 5126},
                         {"count", 4},
                         {"type", "VEC3"},
                         {"min", {q, 0, 0}},
                         {"max", {q + 0.8, 0.8, 0}}});
    accessors.push_back(
        {{"bufferView", 1}, {"byteOffset", 32 * q}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}});
    accessors.push_back(
        {{"bufferView", 2}, {"byteOffset", 64 * q}, {"componentType", 5126}, {"count", 4}, {"type", "VEC4"}});
    accessors.push_back({{"bufferView", 3}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}});
    json attrs = {{"POSITION", a}, {"TEXCOORD_0", a + 1}};
    if (q == 2) attrs["COLOR_0"] = a + 2;
    prims.push_back({{"attributes", attrs}, {"indices", a + 3}, {"material", q}});
  }
  const json j = {{"asset", {{"version", "2.0"}}},
                  {"scene", 0},
                  {"scenes", {{{"nodes", {0}}}}},
                  {"nodes", {{{"mesh", 0}}}},
                  {"meshes", {{{"primitives", prims}}}},
                  {"materials",
                   {{{"name", "leaf"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}},
                    {{"name", "paint"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.05, 0.05, 1.0}}}}},
                    {{"name", "dyed"}, {"pbrMetallicRoughness", json::object()}}}},
                  {"textures", {{{"source", 0}}}},
                  {"images", {{{"bufferView", 4}, {"mimeType", "image/png"}}}},
                  {"accessors", accessors},
                  {"bufferViews",
                   {view(o_pos, pos.size() * 4), view(o_uv, uv.size() * 4), view(o_col, colour.size() * 4),
                    view(o_idx, 12), view(o_png, png.size())}},
                  {"buffers", {{{"byteLength", bin.size()}}}}};
  return glb(j, bin);
}

}  // namespace

TEST(ImportAtlas, EachTriangleOfTheMd2SamplesItsMaterialsColour) {
  const fs::path dir = temp_dir();
  write_bytes(dir / "three.glb", three_materials_glb());
  const CliResult r = run_cli({"convert", (dir / "three.glb").string(), "-o", (dir / "tris.md2").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("note[IMPORT_ATLAS]: 3 materials are packed into one "), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("IMPORT_MATERIALS_MERGED"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("IMPORT_SKIN_PLAIN"), std::string::npos) << r.err;
  const md2::DecodeResult d = md2::decode(read_bytes(dir / "tris.md2"));
  ASSERT_TRUE(d.ok());
  for (const md2::EngineVerdict& e : d.engines) EXPECT_TRUE(e.draws()) << e.engine << ": " << e.reason;
  const md2::ImageResult skin = md2::decode_image(read_bytes(dir / "tris.pcx"));
  ASSERT_TRUE(skin.image);
  const md2::Model& m = *d.model;
  // Which quad a triangle is: its centroid's y in Quake units (glTF's x, times 32).
  // Each material's colour as the skin can hold it: the Quake 2 palette's nearest.
  std::array<std::array<uint8_t, 3>, 3> want = {{{0, 200, 0}, {231, 63, 63}, {0, 0, 255}}};
  for (std::array<uint8_t, 3>& w : want) {
    const md2::RgbaImage one =
        md2::to_rgba(md2::quantize_to_palette(solid_image(1, 1, w), md2::quake2_palette(), false));
    w = {one.pixels[0], one.pixels[1], one.pixels[2]};
  }
  for (const md2::Triangle& t : m.tris) {
    glm::vec3 centre(0.0f);
    glm::vec2 st(0.0f);
    for (int k = 0; k < 3; ++k) {
      centre += md2::position(m.frames[0], t.xyz[k]) / 3.0f;
      st += glm::vec2(m.st[t.st[k]].s, m.st[t.st[k]].t) / 3.0f;
    }
    const auto quad = static_cast<std::size_t>(std::clamp(centre.y / 32.0f, 0.0f, 2.0f));
    const glm::vec2 uv = st / glm::vec2(static_cast<float>(m.skinwidth), static_cast<float>(m.skinheight));
    EXPECT_LE(distance(at_uv(*skin.image, uv), want[quad]), 12) << "quad " << quad;
  }
}

// More flat colours than one skin holds (a colour a triangle, from COLOR_0) are not packed: a
// warning says why, and the mesh keeps its texcoords and materials.
TEST(ImportAtlas, MoreFlatColoursThanASkinHoldsAreAWarning) {
  md2::ImportedMesh m;
  m.materials = {{"dyed", {1, 1, 1, 1}, {}, "", -1}};
  for (int q = 0; q < 40; ++q) add_quad(m, 0, 20.0f * static_cast<float>(q), 1.0f);
  for (std::size_t v = 0; v < m.texcoords.size(); ++v)
    m.colours.push_back({static_cast<float>(v % 7) / 7.0f, static_cast<float>(v / 7 % 7) / 7.0f, 0.5f, 1.0f});
  const std::vector<glm::vec2> before = m.texcoords;
  md2::AtlasOptions o;
  o.max_side = 64;  // 16 swatches of 12x12 texels with their gutters at most
  const std::vector<md2::Diagnostic> d = md2::atlas_materials(m, o);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].code, md2::Code::IMPORT_ATLAS_SKIPPED);
  EXPECT_EQ(d[0].severity, md2::Severity::warning);
  EXPECT_EQ(m.texcoords, before);
  EXPECT_EQ(m.materials.size(), 1u);
}

// Joined files of one rig (merge_imports) keep the first's materials, so they get the atlas a
// single file gets.
TEST(ImportAtlas, JoinedPartsKeepTheirMaterials) {
  md2::ImportedMesh m;
  m.materials = {textured(solid_image(8, 8, {0, 200, 0}), 0), {"red", {0.8f, 0.05f, 0.05f, 1.0f}, {}, "", -1}};
  add_quad(m, 0, 0.0f, 1.0f);
  add_quad(m, 1, 20.0f, 1.0f);
  m.clips = {{"a", 0, 0, 10.0f, true}};
  std::vector<md2::ImportPart> parts = {{m, "a.glb", "a"}, {m, "b.glb", "b"}};
  md2::ImportResult joined = md2::merge_imports(std::move(parts));
  ASSERT_TRUE(joined.mesh);
  EXPECT_EQ(joined.mesh->materials.size(), 2u);
  EXPECT_EQ(joined.mesh->frames.size(), 2u);
  const std::vector<md2::Diagnostic> d = md2::atlas_materials(*joined.mesh);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].code, md2::Code::IMPORT_ATLAS);
}

// The texture's sampler decides what lies past 0..1: a black-then-white texture over u in 0..2
// repeats, stretches its edge (clamp) or mirrors.
TEST(ImportAtlas, TheSamplersWrapModeDecidesWhatTiles) {
  md2::RgbaImage halves{2, 1, {0, 0, 0, 255, 255, 255, 255, 255}};
  md2::ImportedMesh m;
  using W = md2::ImportMaterial::Wrap;
  for (const W w : {W::repeat, W::clamp, W::mirror}) {
    md2::ImportMaterial mat = textured(halves, static_cast<int>(m.materials.size()));
    mat.wrap = {w, w};
    m.materials.push_back(std::move(mat));
    add_quad(m, static_cast<uint32_t>(m.materials.size() - 1), 20.0f * static_cast<float>(m.materials.size()), 2.0f);
  }
  ASSERT_EQ(md2::atlas_materials(m).size(), 1u);
  const md2::ImageResult atlas = md2::decode_image(m.image);
  ASSERT_TRUE(atlas.image);
  // u = 1.25 and 1.75 (s = 0.625, 0.875 over the quad): repeat black, white; clamp white, white;
  // mirror white, black.
  const std::array<std::array<uint8_t, 2>, 3> want = {{{0, 255}, {255, 255}, {255, 0}}};
  for (std::size_t q = 0; q < 3; ++q)
    for (std::size_t k = 0; k < 2; ++k) {
      const uint8_t c = want[q][k];
      EXPECT_LE(distance(at_uv(*atlas.image, inside_quad(m, q, k == 0 ? 0.625f : 0.875f, 0.25f)), {c, c, c}), 6)
          << "quad " << q << " at u " << (k == 0 ? 1.25 : 1.75);
    }
}
