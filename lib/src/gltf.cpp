// glTF 2.0 writer. tinygltf builds and serialises the JSON (as a writer only, its image code
// compiled out: images arrive here already encoded); the buffer object and the GLB container
// are our own small step, because tinygltf 2.7 embeds buffers as data URIs when writing to a
// stream and drops buffer extensions.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_NO_INCLUDE_JSON
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <sstream>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "md2/md2.hpp"
#include "reader.hpp"

namespace md2 {

glm::vec3 gltf_direction(glm::vec3 q) { return {q.y, q.z, q.x}; }

glm::vec3 gltf_position(const Frame& frame, uint32_t vertex, float scale) {
  return gltf_direction(position(frame, vertex)) * scale;
}

namespace {

constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

// Touching a fresh multi-megabyte buffer page by page costs one fault per 4 KiB page, which in
// a virtual machine outweighs the encoding itself (faerie.md2: ~600 faults of ~1300 in the
// whole process). Asking the kernel to populate the range takes one call instead. A hint only:
// on kernels without MADV_POPULATE_WRITE (< 5.14) it fails and nothing changes.
void prefault(void* p, std::size_t n) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  const auto page = static_cast<uintptr_t>(sysconf(_SC_PAGESIZE));
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + page - 1) & ~(page - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + n) & ~(page - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#else
  (void)p;
  (void)n;
#endif
}

class Builder {
 public:
  Builder(tinygltf::Model& g, std::size_t expected_bytes) : g_(g) {
    bin_.reserve(expected_bytes);
    prefault(bin_.data(), expected_bytes);
  }

  int view(const void* data, std::size_t size, int target) {
    while (bin_.size() % 4) bin_.push_back(std::byte{0});
    tinygltf::BufferView bv;
    bv.buffer = 0;
    bv.byteOffset = bin_.size();
    bv.byteLength = size;
    bv.target = target;
    const auto* p = static_cast<const std::byte*>(data);
    bin_.insert(bin_.end(), p, p + size);
    g_.bufferViews.push_back(bv);
    return static_cast<int>(g_.bufferViews.size() - 1);
  }

  // A float accessor of VEC3/VEC2/SCALAR; min and max when asked (POSITION and animation input).
  int floats(std::span<const float> v, int type, int components, int target, bool minmax) {
    tinygltf::Accessor a;
    a.bufferView = view(v.data(), v.size() * sizeof(float), target);
    a.componentType = kFloat;
    a.type = type;
    a.count = v.size() / static_cast<std::size_t>(components);
    if (minmax) {
      a.minValues.assign(components, 0.0);
      a.maxValues.assign(components, 0.0);
      for (std::size_t i = 0; i < a.count; ++i)
        for (int c = 0; c < components; ++c) {
          const double x = v[i * components + c];
          if (i == 0 || x < a.minValues[c]) a.minValues[c] = x;
          if (i == 0 || x > a.maxValues[c]) a.maxValues[c] = x;
        }
    }
    g_.accessors.push_back(a);
    return static_cast<int>(g_.accessors.size() - 1);
  }

  int indices(const std::vector<uint32_t>& idx, uint32_t vertex_count) {
    tinygltf::Accessor a;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = idx.size();
    if (vertex_count <= 65535) {  // 65535 is the restart index for uint16
      std::vector<uint16_t> s(idx.begin(), idx.end());
      a.bufferView = view(s.data(), s.size() * 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    } else {
      a.bufferView = view(idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    }
    g_.accessors.push_back(a);
    return static_cast<int>(g_.accessors.size() - 1);
  }

  // Weights: count = keys * targets, one 1.0 per key that shows a target. Sparse stores only
  // those ones (indices strictly increase with the key); dense stores every zero.
  int weights(const std::vector<int>& target_of_key, std::size_t targets, WeightsLayout layout, uint64_t& bytes) {
    tinygltf::Accessor a;
    a.componentType = kFloat;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = target_of_key.size() * targets;
    if (layout == WeightsLayout::dense) {
      std::vector<float> w(a.count, 0.0f);
      for (std::size_t k = 0; k < target_of_key.size(); ++k)
        if (target_of_key[k] >= 0) w[k * targets + static_cast<std::size_t>(target_of_key[k])] = 1.0f;
      a.bufferView = view(w.data(), w.size() * 4, 0);
      bytes += w.size() * 4;
    } else {
      std::vector<uint32_t> idx;
      for (std::size_t k = 0; k < target_of_key.size(); ++k)
        if (target_of_key[k] >= 0) idx.push_back(static_cast<uint32_t>(k * targets + static_cast<std::size_t>(target_of_key[k])));
      if (!idx.empty()) {  // none: an accessor with no data is all zeros
        const std::vector<float> ones(idx.size(), 1.0f);
        a.sparse.isSparse = true;
        a.sparse.count = static_cast<int>(idx.size());
        a.sparse.indices.bufferView = view(idx.data(), idx.size() * 4, 0);
        a.sparse.indices.byteOffset = 0;
        a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
        a.sparse.values.bufferView = view(ones.data(), ones.size() * 4, 0);
        a.sparse.values.byteOffset = 0;
        bytes += idx.size() * 8;
      }
    }
    g_.accessors.push_back(a);
    return static_cast<int>(g_.accessors.size() - 1);
  }

  std::vector<std::byte>& bin() { return bin_; }

 private:
  tinygltf::Model& g_;
  std::vector<std::byte> bin_;
};

static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "vec3 arrays are read as packed floats");
std::span<const float> flatten(const std::vector<glm::vec3>& v) {
  return {reinterpret_cast<const float*>(v.data()), v.size() * 3};
}

// Per-frame vertex normals in glTF axes, per output vertex. A zero normal (an index >= 162
// in the file) is replaced by the area-weighted normal of the faces around that vertex.
std::vector<glm::vec3> frame_normals(const FloatFrame& f, const ExpandedMesh& e, uint32_t& repaired) {
  const std::size_t n = f.positions.size();
  std::vector<glm::vec3> xyz_normals(n);
  bool any_zero = false;
  for (std::size_t i = 0; i < n; ++i) {
    xyz_normals[i] = gltf_direction(f.normals[i]);
    any_zero |= f.normals[i] == glm::vec3(0.0f);
  }
  if (any_zero) {
    std::vector<glm::vec3> face(n, glm::vec3(0.0f));
    for (std::size_t t = 0; t + 2 < e.indices.size(); t += 3) {
      const uint32_t a = e.xyz[e.indices[t]], b = e.xyz[e.indices[t + 1]], c = e.xyz[e.indices[t + 2]];
      const glm::vec3 pa = gltf_direction(f.positions[a]), pb = gltf_direction(f.positions[b]),
                      pc = gltf_direction(f.positions[c]);
      const glm::vec3 nn = glm::cross(pc - pa, pb - pa);  // MD2 is clockwise from outside
      face[a] += nn;
      face[b] += nn;
      face[c] += nn;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (f.normals[i] != glm::vec3(0.0f)) continue;
      ++repaired;
      const float len = glm::length(face[i]);
      xyz_normals[i] = len > 0.0f ? face[i] / len : glm::vec3(0.0f, 1.0f, 0.0f);
    }
  }
  std::vector<glm::vec3> out(e.xyz.size());
  for (std::size_t v = 0; v < e.xyz.size(); ++v) out[v] = xyz_normals[e.xyz[v]];
  return out;
}

tinygltf::Value object(std::initializer_list<std::pair<const std::string, tinygltf::Value>> kv) {
  return tinygltf::Value(tinygltf::Value::Object(kv));
}

}  // namespace

FloatFrame decode_frame(const Frame& f) {
  FloatFrame out;
  out.name = f.name;
  out.positions.resize(f.verts.size());
  out.normals.resize(f.verts.size());
  for (uint32_t i = 0; i < f.verts.size(); ++i) {
    out.positions[i] = position(f, i);
    out.normals[i] = normal(f.verts[i].normal);
  }
  return out;
}

GltfOutput write_gltf(const Model& m, std::span<const Clip> clips, std::span<const GltfSkin> skins,
                      const GltfOptions& o) {
  std::vector<FloatFrame> frames;
  frames.reserve(frames.size());
  for (const Frame& f : m.frames) frames.push_back(decode_frame(f));
  return write_gltf_frames(m, frames, clips, skins, o);
}

GltfOutput write_gltf_frames(const Model& m, std::span<const FloatFrame> frames, std::span<const Clip> clips,
                             std::span<const GltfSkin> skins, const GltfOptions& o) {
  GltfOutput out;
  GltfStats& st = out.stats;
  tinygltf::Model g;
  const ExpandedMesh e = expand(m);
  const uint32_t nv = static_cast<uint32_t>(e.xyz.size());
  // Reserve the buffer once: reallocating a megabyte buffer as it grows costs more page
  // faults than the encoding itself (measured on faerie.md2).
  std::size_t expected = 64 * 1024 + std::size_t{nv} * 32 + e.indices.size() * 4 + frames.size() * std::size_t{nv} * 24;
  for (const GltfSkin& s : skins) expected += s.png.size() + 4;
  for (const Clip& c : clips) expected += (c.last - c.first + 2) * (o.weights == WeightsLayout::dense ? 4 * frames.size() : 12);
  Builder b(g, expected);
  g.accessors.reserve(8 + 2 * frames.size() + 2 * clips.size());
  g.bufferViews.reserve(8 + 2 * frames.size() + 3 * clips.size() + skins.size());
  st.vertices_in = m.num_xyz;
  st.vertices_out = nv;
  st.degenerate_dropped = e.degenerate_dropped;
  const uint32_t base = o.base_frame < frames.size() ? o.base_frame : 0;
  const FloatFrame& bf = frames[base];

  // Base attributes.
  std::vector<glm::vec3> base_pos(nv);
  for (uint32_t v = 0; v < nv; ++v) base_pos[v] = gltf_direction(bf.positions[e.xyz[v]]) * o.scale;
  const std::vector<glm::vec3> base_nrm = frame_normals(bf, e, st.normals_repaired);
  std::vector<float> uv(2 * static_cast<std::size_t>(nv));
  const float off = o.uv == UvMode::engine ? 0.5f : 0.0f;
  for (uint32_t v = 0; v < nv; ++v) {
    const St& s = m.st[e.st[v]];
    uv[2 * v] = (static_cast<float>(s.s) + off) / static_cast<float>(m.skinwidth);
    uv[2 * v + 1] = (static_cast<float>(s.t) + off) / static_cast<float>(m.skinheight);
  }
  // glTF faces are counter-clockwise: swap the last two corners of each MD2 triangle.
  std::vector<uint32_t> idx(e.indices.size());
  for (std::size_t t = 0; t + 2 < e.indices.size(); t += 3) {
    idx[t] = e.indices[t];
    idx[t + 1] = e.indices[t + 2];
    idx[t + 2] = e.indices[t + 1];
  }
  st.triangles = static_cast<uint32_t>(idx.size() / 3);

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = b.floats(flatten(base_pos), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
  prim.attributes["NORMAL"] = b.floats(flatten(base_nrm), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  prim.attributes["TEXCOORD_0"] = b.floats(std::span<const float>(uv), TINYGLTF_TYPE_VEC2, 2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  prim.indices = b.indices(idx, nv);

  // One morph target per frame other than the base, unless it equals the base exactly.
  std::vector<int> target_of_frame(frames.size(), -1);
  std::vector<tinygltf::Value> target_names;
  std::vector<glm::vec3> dp(nv), dn(nv);
  for (uint32_t f = 0; f < frames.size(); ++f) {
    if (f == base) continue;
    const std::vector<glm::vec3> nrm = frame_normals(frames[f], e, st.normals_repaired);
    bool nonzero = false;
    for (uint32_t v = 0; v < nv; ++v) {
      dp[v] = gltf_direction(frames[f].positions[e.xyz[v]]) * o.scale - base_pos[v];
      dn[v] = nrm[v] - base_nrm[v];
      nonzero |= dp[v] != glm::vec3(0.0f) || dn[v] != glm::vec3(0.0f);
    }
    if (!nonzero) {
      ++st.zero_targets_dropped;  // this frame shows as all weights zero
      continue;
    }
    std::map<std::string, int> target;
    target["POSITION"] = b.floats(flatten(dp), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
    target["NORMAL"] = b.floats(flatten(dn), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    target_of_frame[f] = static_cast<int>(prim.targets.size());
    prim.targets.push_back(std::move(target));
    target_names.emplace_back(frames[f].name.empty() ? "frame" + std::to_string(f) : frames[f].name);
  }
  const std::size_t targets = prim.targets.size();
  st.targets = static_cast<uint32_t>(targets);

  // Materials: one per skin; several become KHR_materials_variants, the first the default.
  if (skins.empty()) {
    tinygltf::Material mat;
    mat.name = "untextured";
    mat.pbrMetallicRoughness.baseColorFactor = {0.8, 0.8, 0.8, 1.0};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = 1.0;
    g.materials.push_back(mat);
  } else {
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
    sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
    g.samplers.push_back(sampler);
    for (std::size_t i = 0; i < skins.size(); ++i) {
      // Several skin names often resolve to one image (gekk: three names, one gekk.pcx):
      // the image and its texture are written once and shared by the materials.
      int texture = -1;
      for (std::size_t k = 0; k < i && texture < 0; ++k)
        if (skins[k].png == skins[i].png) texture = g.materials[k].pbrMetallicRoughness.baseColorTexture.index;
      if (texture < 0) {
        tinygltf::Image img;
        img.name = skins[i].name;
        if (o.binary) {
          img.bufferView = b.view(skins[i].png.data(), skins[i].png.size(), 0);
          img.mimeType = "image/png";
        } else {
          img.uri = i < o.image_uris.size() ? o.image_uris[i] : "skin" + std::to_string(i) + ".png";
        }
        g.images.push_back(img);
        tinygltf::Texture tex;
        tex.sampler = 0;
        tex.source = static_cast<int>(g.images.size() - 1);
        g.textures.push_back(tex);
        texture = static_cast<int>(g.textures.size() - 1);
      }
      tinygltf::Material mat;
      mat.name = skins[i].name;
      mat.pbrMetallicRoughness.baseColorTexture.index = texture;
      mat.pbrMetallicRoughness.metallicFactor = 0.0;
      mat.pbrMetallicRoughness.roughnessFactor = 1.0;
      g.materials.push_back(mat);
    }
    st.skins = static_cast<uint32_t>(skins.size());
  }
  prim.material = 0;
  if (skins.size() > 1) {
    tinygltf::Value::Array variants, mappings;
    for (std::size_t i = 0; i < skins.size(); ++i) {
      variants.push_back(object({{"name", tinygltf::Value(skins[i].name)}}));
      mappings.push_back(object({{"material", tinygltf::Value(static_cast<int>(i))},
                                 {"variants", tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(static_cast<int>(i))})}}));
    }
    g.extensions["KHR_materials_variants"] = object({{"variants", tinygltf::Value(variants)}});
    prim.extensions["KHR_materials_variants"] = object({{"mappings", tinygltf::Value(mappings)}});
    g.extensionsUsed.push_back("KHR_materials_variants");
  }

  tinygltf::Mesh mesh;
  mesh.name = o.name;
  mesh.primitives.push_back(prim);
  if (targets > 0) {
    mesh.weights.assign(targets, 0.0);
    mesh.extras = object({{"targetNames", tinygltf::Value(target_names)}});
  }
  g.meshes.push_back(mesh);
  tinygltf::Node node;
  node.name = o.name;
  node.mesh = 0;
  g.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.name = o.name;
  scene.nodes = {0};
  g.scenes.push_back(scene);
  g.defaultScene = 0;

  // One animation per clip: keys at the clip's rate; a looping clip closes on its first frame.
  if (targets > 0) {
    for (const Clip& c : clips) {
      if (c.first > c.last || c.last >= frames.size()) continue;
      std::vector<float> times;
      std::vector<int> key_target;
      const uint32_t n = c.last - c.first + 1;
      for (uint32_t k = 0; k < n + (c.loop ? 1 : 0); ++k) {
        times.push_back(static_cast<float>(k) / c.fps);
        key_target.push_back(target_of_frame[c.first + (k % n)]);
      }
      if (times.size() < 2) times.push_back(1.0f / c.fps), key_target.push_back(key_target[0]);  // hold a 1-frame clip
      tinygltf::AnimationSampler s;
      s.input = b.floats(std::span<const float>(times), TINYGLTF_TYPE_SCALAR, 1, 0, true);
      s.output = b.weights(key_target, targets, o.weights, st.weights_bytes);
      s.interpolation = o.interpolation == Interpolation::step ? "STEP" : "LINEAR";
      tinygltf::AnimationChannel ch;
      ch.sampler = 0;
      ch.target_node = 0;
      ch.target_path = "weights";
      tinygltf::Animation anim;
      anim.name = c.name;
      anim.samplers.push_back(s);
      anim.channels.push_back(ch);
      g.animations.push_back(anim);
      ++st.clips;
    }
  }

  g.asset.version = "2.0";
  g.asset.generator = o.generator;
  g.buffers.emplace_back();  // its JSON is replaced below

  std::vector<std::byte>& bin = b.bin();
  while (bin.size() % 4) bin.push_back(std::byte{0});
  std::ostringstream text;
  tinygltf::TinyGLTF writer;
  writer.WriteGltfSceneToStream(&g, text, !o.binary, false);
  // Replace the empty data-URI buffer tinygltf wrote with the real one.
  std::string json = text.str();
  nlohmann::json buffer = {{"byteLength", bin.size()}};
  if (!o.binary) buffer["uri"] = o.bin_uri;
  const std::string written = R"("buffers":[{"byteLength":0,"uri":"data:application/octet-stream;base64,"}])";
  if (const std::size_t at = json.find(written); o.binary && at != std::string::npos) {
    json.replace(at, written.size(), "\"buffers\":[" + buffer.dump() + "]");
  } else {  // pretty-printed (.gltf), or another tinygltf layout: edit it as JSON
    nlohmann::json j = nlohmann::json::parse(json);
    j["buffers"] = nlohmann::json::array({buffer});
    json = j.dump(o.binary ? -1 : 1);
  }

  if (o.binary) {
    while (json.size() % 4) json.push_back(' ');  // the JSON chunk is padded with spaces
    detail::Writer w;
    w.put(uint32_t{0x46546C67});  // "glTF"
    w.put(uint32_t{2});
    w.put(static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
    w.put(static_cast<uint32_t>(json.size()));
    w.put(uint32_t{0x4E4F534A});  // "JSON"
    w.put_bytes(std::as_bytes(std::span(json)));
    w.put(static_cast<uint32_t>(bin.size()));
    w.put(uint32_t{0x004E4942});  // "BIN\0"
    out.glb_head = w.take();
  } else {
    out.json = std::move(json);
  }
  out.bin = std::move(bin);
  return out;
}

std::vector<std::byte> GltfOutput::glb() const {
  std::vector<std::byte> all;
  all.reserve(glb_head.size() + bin.size());
  all.insert(all.end(), glb_head.begin(), glb_head.end());
  all.insert(all.end(), bin.begin(), bin.end());
  return all;
}

}  // namespace md2
