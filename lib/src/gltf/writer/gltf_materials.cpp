// The glTF writer's materials: one per skin, their images and textures, and
// KHR_materials_variants (the first mesh's skins are the variants).
#include "gltf_internal.hpp"

namespace md2::gltf {

namespace {

tinygltf::Material untextured() {
  tinygltf::Material mat;
  mat.name = "untextured";
  mat.pbrMetallicRoughness.baseColorFactor = {0.8, 0.8, 0.8, 1.0};
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = 1.0;
  return mat;
}

void add_sampler(tinygltf::Model& g) {
  tinygltf::Sampler sampler;
  sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
  sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
  sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
  g.samplers.push_back(sampler);
}

// The skins of every mesh in order, with each one's texture once written.
struct Textures {
  std::vector<const GltfSkin*> skins;
  std::vector<int> texture;
};

// Skin `i` (of all meshes' skins)'s texture. Several skin names often resolve to one image
// (gekk: three names, one gekk.pcx): the image and its texture are written once and shared.
int texture_of(Builder& b, Textures& t, const GltfSkin& skin, const GltfOptions& o) {
  const std::size_t i = t.skins.size();
  for (std::size_t k = 0; k < i; ++k)
    if (t.skins[k]->png == skin.png) return t.texture[k];
  tinygltf::Model& g = b.model();
  tinygltf::Image img;
  img.name = skin.name;
  if (o.binary) {
    img.bufferView = b.view(skin.png.data(), skin.png.size(), 0, 0, ViewKind::image);
    img.mimeType = "image/png";
  } else {
    img.uri = i < o.image_uris.size() ? o.image_uris[i] : "skin" + std::to_string(i) + ".png";
  }
  g.images.push_back(img);
  tinygltf::Texture tex;
  tex.sampler = 0;
  tex.source = static_cast<int>(g.images.size() - 1);
  g.textures.push_back(tex);
  return static_cast<int>(g.textures.size() - 1);
}

int skin_material(Builder& b, Textures& t, const GltfSkin& skin, const GltfOptions& o) {
  const int texture = texture_of(b, t, skin, o);
  t.skins.push_back(&skin);
  t.texture.push_back(texture);
  tinygltf::Material mat;
  mat.name = skin.name;
  mat.pbrMetallicRoughness.baseColorTexture.index = texture;
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = 1.0;
  b.model().materials.push_back(mat);
  return static_cast<int>(b.model().materials.size() - 1);
}

// A mesh's materials in variants: the first mesh's skin i is variant i; another mesh's skin
// shows in the variant of its name (the default material, its first skin, in the rest).
tinygltf::Value::Array variant_mappings(std::span<const GltfSkin> variants, std::span<const GltfSkin> skins,
                                        int first_material, bool is_first_mesh) {
  tinygltf::Value::Array mappings;
  std::vector<bool> mapped(variants.size(), false);
  for (std::size_t s = 0; s < skins.size(); ++s) {
    tinygltf::Value::Array of;
    for (std::size_t v = 0; v < variants.size(); ++v)
      if (!mapped[v] && (is_first_mesh ? v == s : variants[v].name == skins[s].name)) {
        mapped[v] = true;
        of.emplace_back(static_cast<int>(v));
      }
    if (of.empty()) continue;
    mappings.push_back(object(
        {{"material", tinygltf::Value(first_material + static_cast<int>(s))}, {"variants", tinygltf::Value(of)}}));
  }
  return mappings;
}

void write_variants(tinygltf::Model& g, std::span<const MeshInput> meshes, std::span<EncodedMesh> encoded,
                    const std::vector<int>& first_material) {
  const std::span<const GltfSkin> variants = meshes[0].skins;
  tinygltf::Value::Array names;
  for (const GltfSkin& s : variants) names.push_back(object({{"name", tinygltf::Value(s.name)}}));
  g.extensions["KHR_materials_variants"] = object({{"variants", tinygltf::Value(names)}});
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    tinygltf::Value::Array mappings = variant_mappings(variants, meshes[m].skins, first_material[m], m == 0);
    if (!mappings.empty())
      encoded[m].prim.extensions["KHR_materials_variants"] = object({{"mappings", tinygltf::Value(mappings)}});
  }
}

}  // namespace

void write_materials(Builder& b, std::span<const MeshInput> meshes, std::span<EncodedMesh> encoded,
                     const GltfOptions& o, GltfStats& st) {
  tinygltf::Model& g = b.model();
  std::vector<int> first_material;
  Textures textures;
  bool sampler = false;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const std::span<const GltfSkin> skins = meshes[m].skins;
    first_material.push_back(static_cast<int>(g.materials.size()));
    if (skins.empty()) g.materials.push_back(untextured());
    if (!skins.empty() && !sampler) add_sampler(g), sampler = true;
    for (const GltfSkin& skin : skins) skin_material(b, textures, skin, o);
    st.skins += static_cast<uint32_t>(skins.size());
    encoded[m].prim.material = first_material[m];
  }
  if (meshes[0].skins.size() > 1) write_variants(g, meshes, encoded, first_material);
}

}  // namespace md2::gltf
