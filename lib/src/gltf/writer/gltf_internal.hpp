// The glTF writer's stages, shared by its files and private to them. As in gltfpack, a scene
// is built first (gltf_geometry.cpp: each mesh's vertex order, texcoords, normals and
// quantisation grid), then each stream is encoded (gltf_buffer.cpp: buffer views, raw or
// EXT_meshopt_compression; gltf_primitive.cpp: attributes and morph targets as float,
// KHR_mesh_quantization or Draco), then each glTF element is written by its own function
// (gltf_materials.cpp, gltf_animation.cpp, gltf.cpp: nodes, JSON and the GLB container).
// tinygltf is the writer's model (tinygltf.hpp configures it), but for the accessors and
// buffer views, which the Builder records in lean structs of its own.
#pragma once

#include <array>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "gltf/common/tinygltf.hpp"
#include "md2/gltf.hpp"
#include "rounding.hpp"

namespace md2::gltf {

constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

using I16x4 = std::array<int16_t, 4>;  // xyz and padding
using I8x4 = std::array<int8_t, 4>;

// ---------------------------------------------------------------------------------------------
// (a) The scene: what each mesh is made of, before any encoding.

// A mesh's frames, handed out one at a time: an MD2's keyframes stay packed (4 bytes a vertex)
// and are decoded into the caller's scratch frame when asked for, so the writer never holds
// every frame as floats (faerie: 1.7 MB and ~300 page faults); float frames (baked) are handed
// out as they are.
class FrameSource {
 public:
  FrameSource() = default;
  explicit FrameSource(std::span<const FloatFrame> f) : floats_(f) {}
  explicit FrameSource(std::span<const Frame> f) : packed_(f), is_packed_(true) {}
  std::size_t size() const { return is_packed_ ? packed_.size() : floats_.size(); }
  // Frame i: the float frame itself, or the keyframe decoded into `scratch` (valid until the
  // next get with the same scratch).
  const FloatFrame& get(std::size_t i, FloatFrame& scratch) const;
  const std::string& name(std::size_t i) const { return is_packed_ ? packed_[i].name : floats_[i].name; }
  const Frame* packed(std::size_t i) const { return is_packed_ ? &packed_[i] : nullptr; }  // the keyframe itself

 private:
  std::span<const FloatFrame> floats_;
  std::span<const Frame> packed_;
  bool is_packed_ = false;
};

// One mesh as the writer takes it: frames with their error budgets (half the MD2 step per
// axis, Quake units; empty for float frames, which have none).
struct MeshInput {
  const Model* model = nullptr;
  FrameSource frames;
  std::span<const glm::vec3> budgets;
  std::span<const GltfSkin> skins;
  std::string name;
  std::span<const glm::vec2> texcoord1;  // GltfMesh's
  std::string extras;
  std::function<std::span<const GltfSkin>()> skins_later = {};  // GltfMesh's
  std::size_t skin_bytes = 0;
};

// The MD2 vertices the output vertices copy (their xyz index), each once: what depends on a
// position or normal alone (a quantised delta, the bounds) is computed per entry, and copied
// to every output vertex of it (a seam's copies: ~30% of a player's output vertices).
struct Sources {
  std::vector<uint32_t> first;   // per used xyz vertex, in first-use order: its first output vertex
  std::vector<uint32_t> copies;  // how many output vertices copy it
  std::vector<uint32_t> of;      // per output vertex: its entry in `first`
};

// A mesh's output vertices and triangles. `expanded` keeps expand()'s triangles, which the
// normal repair walks; `indices` are the written (counter-clockwise, maybe reordered) ones.
struct Geometry {
  ExpandedMesh expanded;
  Sources sources;  // of `expanded`'s vertices, in their written order
  std::vector<uint32_t> indices;
  std::vector<float> uv;  // two per vertex
  bool uv_unit = true;    // every texcoord in [0, 1]: quantisable
  uint32_t base = 0;      // the frame the base attributes show
  uint32_t vertices() const { return static_cast<uint32_t>(expanded.xyz.size()); }
};
Geometry build_geometry(const MeshInput& mesh, const GltfOptions& o, bool meshopt, uint32_t base);

// KHR_mesh_quantization: positions are centre + step * q, q int16; the node carries the
// dequantisation.
struct Grid {
  glm::vec3 centre{0.0f};
  double step = 1.0;
};
Grid quantisation_grid(const MeshInput& mesh, const Geometry& geo, float scale);
double finest_frame_step(std::span<const glm::vec3> budgets, float scale);

// Output vertex v of frame f in glTF axes and units (per vertex per frame: inline).
inline glm::vec3 vertex_position(const FloatFrame& f, const Geometry& geo, uint32_t v, float scale) {
  return gltf_direction(f.positions[geo.expanded.xyz[v]]) * scale;
}
// Frame f's normals per output vertex into `out`; `xyz` is scratch (both reused frame to frame).
void frame_normals(const FloatFrame& f, const ExpandedMesh& e, uint32_t& repaired, std::vector<glm::vec3>& xyz,
                   std::vector<glm::vec3>& out);
// ---------------------------------------------------------------------------------------------
// (b) Streams: buffer views and accessors.

// EXT_meshopt_compression of one buffer view, recorded while building and written into the
// JSON afterwards (tinygltf 2.7 drops bufferView extensions).
struct MeshoptView {
  int view = -1;
  std::size_t offset = 0, length = 0, stride = 0, count = 0;
  const char* mode = "ATTRIBUTES";
  const char* filter = nullptr;
};

enum class ViewKind { vertex, index, other, image };

// A vertex view's data for Builder::vertex_views: `size` bytes of elements `stride` apart,
// each `packed` bytes of components (the view gets a byteStride where the two differ).
struct VertexData {
  const void* data = nullptr;
  std::size_t size = 0, stride = 0, packed = 0;
  const char* filter = nullptr;
};

// Fault in the n bytes at p with one call (madvise) instead of one fault a page, and where
// `capacity` holds a 2 MiB-aligned stretch, ask for huge pages there first. A hint only.
void prefault(void* p, std::size_t n, std::size_t capacity);
// v's storage for n elements, reserved and faulted in: for vectors of a megabyte or more that
// are filled element by element.
template <typename T, typename A>
void reserve_prefaulted(std::vector<T, A>& v, std::size_t n) {
  v.reserve(n);
  prefault(v.data(), n * sizeof(T), v.capacity() * sizeof(T));
}

class Helpers;        // parallel.hpp
class ChunkedStream;  // meshopt_stream.hpp

// An accessor and a buffer view as the writer records them: the fields of tinygltf's that it
// uses, under their names, at a sixth of their size (tinygltf's Accessor is 416 bytes with
// its extras and extensions, its BufferView 344: a 198-frame model has about 400 of each,
// which the writer touched as fresh memory). gltf_json.cpp writes a GLB's as text;
// to_tinygltf() gives a .gltf's tree tinygltf's own.
struct Accessor {
  int bufferView = -1;
  std::size_t byteOffset = 0;
  int componentType = -1;
  bool normalized = false;
  std::size_t count = 0;
  int type = -1;
  std::vector<double> minValues, maxValues;
  struct Sparse {
    bool isSparse = false;
    int count = 0;
    struct {
      int bufferView = -1, byteOffset = 0, componentType = -1;
    } indices;
    struct {
      int bufferView = -1, byteOffset = 0;
    } values;
  } sparse;
};
struct BufferView {
  int buffer = -1;
  std::size_t byteOffset = 0, byteLength = 0, byteStride = 0;
  int target = 0;
};
// An accessor of `count` elements at `byte_offset` into `view` (-1: none), without bounds.
inline Accessor view_accessor(int view, std::size_t byte_offset, int component, bool normalized, int type,
                              std::size_t count) {
  Accessor a;
  a.bufferView = view;
  a.byteOffset = byte_offset;
  a.componentType = component;
  a.normalized = normalized;
  a.type = type;
  a.count = count;
  return a;
}
tinygltf::Accessor to_tinygltf(const Accessor& a);
tinygltf::BufferView to_tinygltf(const BufferView& v);

// A VEC3 accessor's min and max, per component.
struct Bounds3 {
  std::array<float, 3> lo{}, hi{};
};

class Builder {
 public:
  // `helpers`: the threads the scene's writing may share work with (vertex_views, and the
  // morph targets' frames).
  Builder(tinygltf::Model& g, std::size_t expected_bytes, bool meshopt, Helpers& helpers);

  // A buffer view of `size` bytes of elements `stride` apart (0: tightly packed scalars of 4
  // bytes or indices). With meshopt, the data is compressed into buffer 0 and the view points
  // at its place in the fallback buffer 1; images stay uncompressed in buffer 0.
  int view(const void* data, std::size_t size, int target, std::size_t stride = 0, ViewKind kind = ViewKind::other,
           const char* filter = nullptr, std::size_t index_size = 4);

  // A view of integer elements, each an N-wide array (so with padding: the stride rounded up
  // to 4 bytes, as vertex attributes need), for accessors of `components` each.
  template <typename T, std::size_t N, typename A>
  int int_view(const std::vector<std::array<T, N>, A>& v, std::size_t components, const char* filter = nullptr);

  // An integer accessor of `count` elements from element `first` of an int_view; min and max
  // (of the first `components`) when asked.
  template <typename T, std::size_t N, typename A>
  int int_accessor(int view_index, const std::vector<std::array<T, N>, A>& v, std::size_t first, std::size_t count,
                   int component, bool normalized, int type, std::size_t components, bool minmax);

  template <typename T, std::size_t N, typename A>
  int ints(const std::vector<std::array<T, N>, A>& v, int component, bool normalized, int type, std::size_t components,
           bool minmax, const char* filter = nullptr) {
    return int_accessor(int_view(v, components, filter), v, 0, v.size(), component, normalized, type, components,
                        minmax);
  }

  // A float accessor of VEC3/VEC2/SCALAR; min and max when asked (POSITION and animation input).
  int floats(std::span<const float> v, int type, int components, int target, bool minmax);

  // Vertex floats written straight into the buffer instead of copied from a vector of their own
  // (raw buffers only: with meshopt, in_place() is false and callers use floats()). open()
  // appends `count` floats for the caller to fill (valid until the next view); close() makes
  // the `count` floats from `first` an accessor of their own view; shrink_open() keeps the
  // first `count` of what is open and takes back the rest.
  bool in_place() const { return !meshopt_; }
  std::byte* open(std::size_t count);
  // `known`: VEC3 bounds found as the floats were written (the same as minmax would find).
  int close(std::size_t first, std::size_t count, int type, int components, bool minmax,
            const Bounds3* known = nullptr);
  void shrink_open(std::size_t count) { bin_.resize(open_at_ + count * sizeof(float)); }
  // Vertex views one after another, as view() makes them; with meshopt, compressed side by
  // side on the helpers (the same bytes).
  std::vector<int> vertex_views(std::span<const VertexData> views);
  // Compressed vertex views encoded range by range elsewhere (gltf_targets_chunked.cpp):
  // open_room() appends, unwritten, each stream's room for its ranges (valid until the next
  // view); close_room() makes the streams encoded there views one after another, as
  // vertex_views() would (`views`: their sizes and strides), the room given back; drop_room()
  // gives it back unused.
  std::vector<std::byte*> open_room(std::span<const ChunkedStream* const> streams);
  std::vector<int> close_room(std::span<const ChunkedStream* const> streams, std::span<const VertexData> views);
  void drop_room() { bin_.resize(room_at_); }
  int accessor(Accessor&& a) { return push_accessor(std::move(a)); }
  Helpers& helpers() { return helpers_; }
  int indices(const std::vector<uint32_t>& idx, uint32_t vertex_count);
  // An accessor with no view (Draco's: the extension holds the data).
  int bare_accessor(int type, int component, uint32_t count);

  tinygltf::Model& model() { return g_; }
  const std::vector<Accessor>& accessors() const { return accessors_; }
  const std::vector<BufferView>& buffer_views() const { return views_; }
  Bytes& bin() { return bin_; }
  std::size_t bin_size() const { return bin_.size(); }
  const std::vector<MeshoptView>& meshopt_views() const { return meshopt_views_; }
  std::size_t fallback_size() const { return (fallback_ + 3) / 4 * 4; }
  uint64_t uncompressed() const { return uncompressed_; }

 private:
  int encoded_vertex_view(const VertexData& v, std::size_t offset, std::size_t length);
  MeshoptView meshopt_record(BufferView& bv, std::size_t size, std::size_t stride, ViewKind kind, const char* filter,
                             std::size_t index_size);
  void meshopt_view(BufferView& bv, const std::byte* p, std::size_t size, std::size_t stride, ViewKind kind,
                    const char* filter, std::size_t index_size);
  int raw_view(std::size_t offset, std::size_t size, int target);
  // A vertex view whose elements are padded (`stride` past their `packed` bytes) says so.
  void stride_if_padded(int view, std::size_t stride, std::size_t packed) {
    if (stride != packed) views_[static_cast<std::size_t>(view)].byteStride = stride;
  }
  int push_view(const BufferView& bv);
  int push_accessor(Accessor&& a);

  tinygltf::Model& g_;
  bool meshopt_;
  Helpers& helpers_;
  Bytes bin_;                // grown unwritten (UninitAllocator): every byte it grows by is written
  std::size_t open_at_ = 0;  // where open()'s floats start
  std::size_t room_at_ = 0;  // where open_room()'s rooms start
  std::vector<Accessor> accessors_;
  std::vector<BufferView> views_;
  std::vector<MeshoptView> meshopt_views_;
  std::size_t fallback_ = 0;
  uint64_t uncompressed_ = 0;
};

// A mesh's primitive with its morph targets, and which target shows each frame (-1: the base,
// or a frame equal to it).
struct EncodedMesh {
  tinygltf::Primitive prim;
  std::vector<int> target_of_frame;
  std::vector<tinygltf::Value> target_names;
  Grid grid;
  bool quantised = false, draco = false;
};
EncodedMesh encode_mesh(Builder& b, const MeshInput& mesh, const Geometry& geo, const GltfOptions& o, GltfStats& st);

template <typename T, std::size_t N, typename A>
int Builder::int_view(const std::vector<std::array<T, N>, A>& v, std::size_t components, const char* filter) {
  constexpr std::size_t width = sizeof(T) * N, stride = (width + 3) / 4 * 4;
  static_assert(sizeof(std::array<T, N>) == width);
  int view_index;
  if constexpr (width == stride) {  // already the view's layout (I16x4, I8x4): no copy
    view_index = view(v.data(), v.size() * stride, TINYGLTF_TARGET_ARRAY_BUFFER, stride, ViewKind::vertex, filter);
  } else {
    std::vector<std::byte> data(v.size() * stride, std::byte{0});
    for (std::size_t i = 0; i < v.size(); ++i) std::memcpy(data.data() + i * stride, v[i].data(), width);
    view_index = view(data.data(), data.size(), TINYGLTF_TARGET_ARRAY_BUFFER, stride, ViewKind::vertex, filter);
  }
  stride_if_padded(view_index, stride, sizeof(T) * components);
  return view_index;
}

template <typename T, std::size_t N, typename A>
int Builder::int_accessor(int view_index, const std::vector<std::array<T, N>, A>& v, std::size_t first,
                          std::size_t count, int component, bool normalized, int type, std::size_t components,
                          bool minmax) {
  constexpr std::size_t stride = (sizeof(T) * N + 3) / 4 * 4;
  Accessor a = view_accessor(view_index, first * stride, component, normalized, type, count);
  if (minmax && count > 0) {  // found in T over all N (exact), the first `components` kept
    std::array<T, N> lo = v[first], hi = lo;
    for (std::size_t i = 1; i < count; ++i)
      for (std::size_t c = 0; c < N; ++c) {
        const T x = v[first + i][c];
        lo[c] = x < lo[c] ? x : lo[c];
        hi[c] = x > hi[c] ? x : hi[c];
      }
    a.minValues.assign(lo.begin(), lo.begin() + static_cast<std::ptrdiff_t>(components));
    a.maxValues.assign(hi.begin(), hi.begin() + static_cast<std::ptrdiff_t>(components));
  } else if (minmax) {
    a.minValues.assign(components, 0.0);
    a.maxValues.assign(components, 0.0);
  }
  return push_accessor(std::move(a));
}

// ---------------------------------------------------------------------------------------------
// (c) glTF elements.

// One material per skin of every mesh (an untextured one for a mesh without skins), each
// primitive's default its mesh's first; KHR_materials_variants when the first mesh has several.
void write_materials(Builder& b, std::span<const MeshInput> meshes, std::span<EncodedMesh> encoded,
                     const GltfOptions& o, GltfStats& st);
// One animation per clip, with a weights channel for every mesh that has targets.
void write_animations(Builder& b, std::span<const MeshInput> meshes, std::span<const EncodedMesh> encoded,
                      std::span<const Clip> clips, const GltfOptions& o, GltfStats& st);

// A GLB's JSON with the accessors and buffer views as text of their own (gltf_json.cpp): `j`
// is the rest of the document, with null where they go; the text is what the tree's compact
// dump would be.
std::string dump_with_views(const nlohmann::json& j, const Builder& b);

tinygltf::Value object(std::initializer_list<std::pair<const std::string, tinygltf::Value>> kv);

GltfOutput write_scene(std::span<const MeshInput> meshes, std::span<const Clip> clips, const GltfOptions& o);

}  // namespace md2::gltf
