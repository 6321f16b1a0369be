// glTF 2.0 writer: the public entry points, the scene's nodes and meshes, and the JSON and GLB
// containers. tinygltf builds the JSON tree (as a writer only, its image code compiled out:
// images arrive here already encoded); the buffer and image objects and the GLB container are
// our own small step, because tinygltf 2.7 embeds buffers as data URIs when writing to a stream
// and drops buffer extensions. tinygltf's serialisers are called through gltf/common/tinygltf.cpp,
// the one file that compiles it.
#include "gltf/common/tinygltf.hpp"

#include "gltf/common/glb.hpp"
#include "gltf/common/parallel.hpp"
#include "gltf_internal.hpp"
#include "gltf_targets.hpp"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>

#include "core/common/reader.hpp"

namespace md2 {

namespace gltf {

tinygltf::Value object(std::initializer_list<std::pair<const std::string, tinygltf::Value>> kv) {
  return tinygltf::Value(tinygltf::Value::Object(kv));
}

namespace {

// Reserve the buffer once: reallocating a megabyte buffer as it grows costs more page faults
// than the encoding itself (measured on faerie.md2). `threads`: the helpers and this one.
std::size_t expected_bytes(std::span<const MeshInput> meshes, std::span<const Geometry> geo,
                           std::span<const Clip> clips, const GltfOptions& o, unsigned threads) {
  std::size_t geometry = 64 * 1024, images = 0, rooms = 0;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const std::size_t nv = geo[m].vertices(), frames = meshes[m].frames.size();
    geometry += nv * 32 + geo[m].expanded.indices.size() * 4 + frames * nv * 24;
    rooms += chunked_room(frames > 1 ? (frames - 1) * nv : 0, threads);
    for (const GltfSkin& s : meshes[m].skins) images += s.png.size() + 4;
    images += meshes[m].skin_bytes;
    for (const Clip& c : clips)
      geometry += (c.last - c.first + 2) * (o.weights == WeightsLayout::dense ? 4 * frames : 12);
  }
  // With meshopt, the targets' views are encoded over room for their codec's bounds, range by
  // range (gltf_targets_chunked.cpp), which also covers a view encoded whole in its stead.
  if (o.compression == GltfCompression::meshopt) return geometry / 4 + rooms + images;
  return geometry + images;  // PNGs go in as they are
}

// Helpers pay for their start (tens of microseconds, more on a virtual machine) where the
// output is quantised or compressed and of thousands of vertex-frames: one a 32768 of them, so
// that each has runs of its own, and 15 at most. Float targets (not compressed) are a copy a
// vertex, quicker than a helper starts (measured: slower with one).
constexpr std::size_t kHelperVertexFrames = 32768;
constexpr std::size_t kMostHelpers = 15;

unsigned helper_threads(std::span<const MeshInput> meshes, const GltfOptions& o) {
  if ((!o.quantize && o.compression != GltfCompression::meshopt) || o.threads < 2) return 0;
  std::size_t work = 0;
  for (const MeshInput& m : meshes) work += static_cast<std::size_t>(m.model->num_xyz) * m.frames.size();
  return static_cast<unsigned>(std::min({std::size_t{o.threads} - 1, work / kHelperVertexFrames, kMostHelpers}));
}

// The skins still to be prepared (GltfMesh::skins_later) are, on a helper while the streams
// are encoded: `later` their results, per mesh.
void start_skins(std::span<const MeshInput> meshes, std::vector<std::span<const GltfSkin>>& later, Helpers& helpers) {
  later.resize(meshes.size());
  const bool any = std::any_of(meshes.begin(), meshes.end(), [](const MeshInput& m) { return bool(m.skins_later); });
  if (any && helpers.any())
    helpers.start_side([meshes, &later] {
      for (std::size_t m = 0; m < meshes.size(); ++m)
        if (meshes[m].skins_later) later[m] = meshes[m].skins_later();
    });
}

// The meshes with those skins, once prepared (here, without helpers).
std::vector<MeshInput> with_skins(std::span<const MeshInput> meshes, std::vector<std::span<const GltfSkin>>& later,
                                  Helpers& helpers) {
  helpers.join_side();
  std::vector<MeshInput> in(meshes.begin(), meshes.end());
  for (std::size_t m = 0; m < in.size(); ++m) {
    if (!in[m].skins_later) continue;
    in[m].skins = helpers.any() ? later[m] : in[m].skins_later();
    in[m].skins_later = nullptr;
  }
  return in;
}

void add_mesh_node(tinygltf::Model& g, const EncodedMesh& enc, const MeshInput& in) {
  const std::string& name = in.name;
  tinygltf::Mesh mesh;
  mesh.name = name;
  const std::size_t targets = enc.prim.targets.size();
  if (targets > 0) {
    mesh.weights.assign(targets, 0.0);
    mesh.extras = object({{"targetNames", tinygltf::Value(enc.target_names)}});
  }
  mesh.primitives.push_back(enc.prim);
  g.meshes.push_back(std::move(mesh));
  tinygltf::Node node;
  node.name = name;
  node.mesh = static_cast<int>(g.meshes.size() - 1);
  if (!in.extras.empty()) {
    const nlohmann::json extras = nlohmann::json::parse(in.extras, nullptr, false);
    if (extras.is_object()) json_to_value(extras, &node.extras);
  }
  if (enc.quantised) {  // KHR_mesh_quantization: the dequantisation is the node's transform
    const Grid& q = enc.grid;
    node.translation = {q.centre.x, q.centre.y, q.centre.z};
    node.scale = {q.step, q.step, q.step};
  }
  g.nodes.push_back(node);
}

void declare_extensions(tinygltf::Model& g, std::span<const EncodedMesh> encoded, const GltfOptions& o) {
  const auto any = [&](bool EncodedMesh::*flag) {
    return std::any_of(encoded.begin(), encoded.end(), [&](const EncodedMesh& e) { return e.*flag; });
  };
  const auto add = [&](const char* name, bool required) {
    g.extensionsUsed.push_back(name);
    if (required) g.extensionsRequired.push_back(name);
  };
  if (any(&EncodedMesh::draco)) add("KHR_draco_mesh_compression", true);
  if (g.extensions.count("KHR_materials_variants")) add("KHR_materials_variants", false);
  if (any(&EncodedMesh::quantised)) add("KHR_mesh_quantization", true);
  if (o.compression == GltfCompression::meshopt) add("EXT_meshopt_compression", true);
}

// The views' uncompressed places are in a fallback buffer with no data (the extension is
// required, so no client reads it); their compressed bytes are in buffer 0.
void meshopt_fallback_buffer(nlohmann::json& j, const Builder& b) {
  j["buffers"].push_back(
      {{"byteLength", b.fallback_size()}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
}

// Each compressed view's EXT_meshopt_compression in the tree (gltf_json.cpp's meshopt_extension
// writes the same as text for a GLB).
void meshopt_view_extensions(nlohmann::json& j, const Builder& b) {
  for (const MeshoptView& mv : b.meshopt_views()) {
    nlohmann::json ext = {
        {"buffer", 0},       {"byteOffset", mv.offset}, {"byteLength", mv.length}, {"byteStride", mv.stride},
        {"count", mv.count}, {"mode", mv.mode}};
    if (mv.filter) ext["filter"] = mv.filter;
    j["bufferViews"][static_cast<std::size_t>(mv.view)]["extensions"]["EXT_meshopt_compression"] = ext;
  }
}

// Integer accessors' bounds as integers (tinygltf writes every bound as a double).
void integer_bounds(nlohmann::json& j) {
  for (nlohmann::json& a : j["accessors"])
    if (a["componentType"] != kFloat)
      for (const char* key : {"min", "max"})
        if (a.contains(key))
          for (nlohmann::json& x : a[key]) x = static_cast<int64_t>(std::llround(x.get<double>()));
}

// The JSON text in one pass: tinygltf serialises the model into a JSON tree (everything but
// buffers and images: its SerializeGltfModel, through serialize_model), we add the one buffer,
// the images (by URI or buffer view, as tinygltf's stream writer would with image writing
// compiled out) and the meshopt views, and dump it once. A GLB's accessors and buffer views (its
// bulk) skip the tree: gltf_json.cpp writes their text directly, the same text (a .gltf keeps
// the tree's indented dump for all of it).
std::string json_text(tinygltf::Model& g, const Builder& b, const GltfOptions& o, GltfStats& st) {
  const bool direct = o.binary;
  if (!direct) {  // the tree's: tinygltf's own records
    for (const Accessor& a : b.accessors()) g.accessors.push_back(to_tinygltf(a));
    for (const BufferView& v : b.buffer_views()) g.bufferViews.push_back(to_tinygltf(v));
  }
  nlohmann::json j;
  serialize_model(&g, j);
  if (direct) {
    if (!b.accessors().empty()) j["accessors"] = nullptr;  // their places among the sorted keys
    if (!b.buffer_views().empty()) j["bufferViews"] = nullptr;
  }
  nlohmann::json buffer = {{"byteLength", b.bin_size()}};
  if (!o.binary) buffer["uri"] = o.bin_uri;
  j["buffers"] = nlohmann::json::array({buffer});
  for (const tinygltf::Image& img : g.images) {
    nlohmann::json image;
    serialize_image(img, img.uri, image);
    j["images"].push_back(std::move(image));
  }
  if (o.compression == GltfCompression::meshopt) {
    meshopt_fallback_buffer(j, b);
    if (!direct) meshopt_view_extensions(j, b);
    st.uncompressed_bytes = b.uncompressed();
  }
  if (direct) return dump_with_views(j, b);
  integer_bounds(j);
  return j.dump(o.binary ? -1 : 1);
}

GltfOutput serialise(tinygltf::Model& g, Builder& b, const GltfOptions& o, GltfStats st) {
  g.asset.version = "2.0";
  g.asset.generator = o.generator;
  Bytes& bin = b.bin();
  while (bin.size() % 4) bin.push_back(std::byte{0});
  GltfOutput out;
  out.json = json_text(g, b, o, st);
  if (o.binary) out.glb_head = glb::head(out.json, bin.size()), out.glb_bin_head = glb::bin_head(bin.size());
  out.bin = std::move(bin);
  out.stats = st;
  return out;
}

}  // namespace

// (a) the scene's geometry, (b) each mesh's streams, (c) materials, nodes, animations, JSON.
GltfOutput write_scene(std::span<const MeshInput> meshes, std::span<const Clip> clips, const GltfOptions& o) {
  std::vector<std::span<const GltfSkin>> later;  // before the helpers: a side job writes it
  Helpers helpers(helper_threads(meshes, o));    // first: they start while the geometry is built
  start_skins(meshes, later, helpers);
  const bool meshopt = o.compression == GltfCompression::meshopt;
  const uint32_t base0 = o.base_frame < meshes[0].frames.size() ? o.base_frame : 0;
  std::vector<Geometry> geo;
  for (const MeshInput& m : meshes)  // another mesh's base is what it shows with the first's
    geo.push_back(build_geometry(m, o, meshopt, std::min(base0, static_cast<uint32_t>(m.frames.size() - 1))));
  tinygltf::Model g;
  Builder b(g, expected_bytes(meshes, geo, clips, o, helpers.size() + 1), meshopt, helpers);
  GltfStats st;
  std::vector<EncodedMesh> encoded;
  for (std::size_t m = 0; m < meshes.size(); ++m) encoded.push_back(encode_mesh(b, meshes[m], geo[m], o, st));
  const std::vector<MeshInput> skinned = with_skins(meshes, later, helpers);
  meshes = skinned;
  write_materials(b, meshes, encoded, o, st);
  declare_extensions(g, encoded, o);
  tinygltf::Scene scene;
  scene.name = o.name;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    scene.nodes.push_back(static_cast<int>(g.nodes.size()));
    add_mesh_node(g, encoded[m], meshes[m]);
  }
  g.scenes.push_back(scene);
  g.defaultScene = 0;
  write_animations(b, meshes, encoded, clips, o, st);
  return serialise(g, b, o, st);
}

}  // namespace gltf

namespace {

// The MD2's own precision: half a quantisation step per axis.
std::vector<glm::vec3> budgets_of(const Model& m) {
  std::vector<glm::vec3> budgets;
  budgets.reserve(m.frames.size());
  for (const Frame& f : m.frames) budgets.push_back(glm::abs(f.scale) * 0.5f);
  return budgets;
}

}  // namespace

GltfOutput write_gltf(const Model& m, std::span<const Clip> clips, std::span<const GltfSkin> skins,
                      const GltfOptions& o) {
  const GltfMesh mesh{&m, {}, skins, o.name, {}, {}};
  return write_gltf_meshes(std::span(&mesh, 1), clips, o);
}

GltfOutput write_gltf_frames(const Model& m, std::span<const FloatFrame> frames, std::span<const Clip> clips,
                             std::span<const GltfSkin> skins, const GltfOptions& o) {
  const gltf::MeshInput mesh{&m, gltf::FrameSource(frames), {}, skins, o.name, {}, {}};
  return gltf::write_scene(std::span(&mesh, 1), clips, o);
}

GltfOutput write_gltf_meshes(std::span<const GltfMesh> meshes, std::span<const Clip> clips, const GltfOptions& o) {
  if (meshes.empty()) return {};
  std::vector<std::vector<glm::vec3>> budgets(meshes.size());
  std::vector<gltf::MeshInput> in;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const GltfMesh& m = meshes[i];
    if (m.frames.empty()) budgets[i] = budgets_of(*m.model);
    const gltf::FrameSource frames =
        m.frames.empty() ? gltf::FrameSource(std::span<const Frame>(m.model->frames)) : gltf::FrameSource(m.frames);
    in.push_back({m.model, frames, budgets[i], m.skins, m.name, m.texcoord1, m.extras, m.skins_later, m.skin_bytes});
  }
  return gltf::write_scene(in, clips, o);
}

std::array<std::span<const std::byte>, 4> GltfOutput::glb_pieces() const {
  return {glb_head, std::as_bytes(std::span(json)), glb_bin_head, bin};
}

std::vector<std::byte> GltfOutput::glb() const {
  std::vector<std::byte> all;
  for (const std::span<const std::byte> piece : glb_pieces()) all.insert(all.end(), piece.begin(), piece.end());
  return all;
}

}  // namespace md2
