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

#include <meshoptimizer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <sstream>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "internal.hpp"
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

// EXT_meshopt_compression of one buffer view, recorded while building and written into the
// JSON afterwards (tinygltf 2.7 drops bufferView extensions).
struct MeshoptView {
  int view = -1;
  std::size_t offset = 0, length = 0, stride = 0, count = 0;
  const char* mode = "ATTRIBUTES";
  const char* filter = nullptr;
};

enum class ViewKind { vertex, index, other, image };

class Builder {
 public:
  Builder(tinygltf::Model& g, std::size_t expected_bytes, bool meshopt) : g_(g), meshopt_(meshopt) {
    bin_.reserve(expected_bytes);
    prefault(bin_.data(), expected_bytes);
  }

  // A buffer view of `size` bytes of elements `stride` apart (0: tightly packed scalars of 4
  // bytes or indices). With meshopt, the data is compressed into buffer 0 and the view points
  // at its place in the fallback buffer 1; images stay uncompressed in buffer 0.
  int view(const void* data, std::size_t size, int target, std::size_t stride = 0, ViewKind kind = ViewKind::other,
           const char* filter = nullptr, std::size_t index_size = 4) {
    tinygltf::BufferView bv;
    bv.byteLength = size;
    bv.target = target;
    const auto* p = static_cast<const std::byte*>(data);
    if (meshopt_ && kind != ViewKind::image) {
      fallback_ = (fallback_ + 3) / 4 * 4;
      bv.buffer = 1;
      bv.byteOffset = fallback_;
      fallback_ += size;
      MeshoptView m;
      m.view = static_cast<int>(g_.bufferViews.size());
      std::vector<unsigned char> enc;
      if (kind == ViewKind::index) {
        m.mode = "TRIANGLES";
        m.stride = index_size;
        m.count = size / index_size;
        std::vector<unsigned int> idx(m.count);
        for (std::size_t i = 0; i < m.count; ++i) {
          if (index_size == 2) {
            uint16_t v;
            std::memcpy(&v, p + 2 * i, 2);
            idx[i] = v;
          } else {
            std::memcpy(&idx[i], p + 4 * i, 4);
          }
        }
        enc.resize(meshopt_encodeIndexBufferBound(m.count, m.count));
        enc.resize(meshopt_encodeIndexBuffer(enc.data(), enc.size(), idx.data(), m.count));
      } else {
        m.stride = stride ? stride : 4;
        m.count = size / m.stride;
        m.filter = filter;
        enc.resize(meshopt_encodeVertexBufferBound(m.count, m.stride));
        enc.resize(meshopt_encodeVertexBuffer(enc.data(), enc.size(), p, m.count, m.stride));
      }
      while (bin_.size() % 4) bin_.push_back(std::byte{0});
      m.offset = bin_.size();
      m.length = enc.size();
      const auto* e = reinterpret_cast<const std::byte*>(enc.data());
      bin_.insert(bin_.end(), e, e + enc.size());
      meshopt_views_.push_back(m);
    } else {
      while (bin_.size() % 4) bin_.push_back(std::byte{0});
      bv.buffer = 0;
      bv.byteOffset = bin_.size();
      bin_.insert(bin_.end(), p, p + size);
    }
    uncompressed_ += size;
    g_.bufferViews.push_back(bv);
    return static_cast<int>(g_.bufferViews.size() - 1);
  }

  // A view of integer elements, each an N-wide array (so with padding: the stride rounded up
  // to 4 bytes, as vertex attributes need), for accessors of `components` each.
  template <typename T, std::size_t N>
  int int_view(const std::vector<std::array<T, N>>& v, std::size_t components, const char* filter = nullptr) {
    constexpr std::size_t width = sizeof(T) * N, stride = (width + 3) / 4 * 4;
    std::vector<std::byte> data(v.size() * stride, std::byte{0});
    for (std::size_t i = 0; i < v.size(); ++i) std::memcpy(data.data() + i * stride, v[i].data(), width);
    const int view_index = view(data.data(), data.size(), TINYGLTF_TARGET_ARRAY_BUFFER, stride, ViewKind::vertex, filter);
    if (stride != sizeof(T) * components) g_.bufferViews[static_cast<std::size_t>(view_index)].byteStride = stride;
    return view_index;
  }

  // An integer accessor of `count` elements from element `first` of an int_view; min and max
  // (of the first `components`) when asked.
  template <typename T, std::size_t N>
  int int_accessor(int view_index, const std::vector<std::array<T, N>>& v, std::size_t first, std::size_t count,
                   int component, bool normalized, int type, std::size_t components, bool minmax) {
    constexpr std::size_t stride = (sizeof(T) * N + 3) / 4 * 4;
    tinygltf::Accessor a;
    a.bufferView = view_index;
    a.byteOffset = first * stride;
    a.componentType = component;
    a.normalized = normalized;
    a.type = type;
    a.count = count;
    if (minmax) {
      a.minValues.assign(components, 0.0);
      a.maxValues.assign(components, 0.0);
      for (std::size_t i = 0; i < count; ++i)
        for (std::size_t c = 0; c < components; ++c) {
          const double x = v[first + i][c];
          if (i == 0 || x < a.minValues[c]) a.minValues[c] = x;
          if (i == 0 || x > a.maxValues[c]) a.maxValues[c] = x;
        }
    }
    g_.accessors.push_back(a);
    return static_cast<int>(g_.accessors.size() - 1);
  }

  template <typename T, std::size_t N>
  int ints(const std::vector<std::array<T, N>>& v, int component, bool normalized, int type, std::size_t components,
           bool minmax, const char* filter = nullptr) {
    return int_accessor(int_view(v, components, filter), v, 0, v.size(), component, normalized, type, components, minmax);
  }

  // A float accessor of VEC3/VEC2/SCALAR; min and max when asked (POSITION and animation input).
  int floats(std::span<const float> v, int type, int components, int target, bool minmax) {
    tinygltf::Accessor a;
    a.bufferView = view(v.data(), v.size() * sizeof(float), target, 4 * static_cast<std::size_t>(components),
                        target == TINYGLTF_TARGET_ARRAY_BUFFER ? ViewKind::vertex : ViewKind::other);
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
      a.bufferView = view(s.data(), s.size() * 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, 0, ViewKind::index, nullptr, 2);
      a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    } else {
      a.bufferView = view(idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, 0, ViewKind::index, nullptr, 4);
      a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    }
    g_.accessors.push_back(a);
    return static_cast<int>(g_.accessors.size() - 1);
  }

  std::vector<std::byte>& bin() { return bin_; }
  const std::vector<MeshoptView>& meshopt_views() const { return meshopt_views_; }
  std::size_t fallback_size() const { return (fallback_ + 3) / 4 * 4; }
  uint64_t uncompressed() const { return uncompressed_; }

 private:
  tinygltf::Model& g_;
  bool meshopt_;
  std::vector<std::byte> bin_;
  std::vector<MeshoptView> meshopt_views_;
  std::size_t fallback_ = 0;
  uint64_t uncompressed_ = 0;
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

namespace {

GltfOutput write_frames(const Model& m, std::span<const FloatFrame> frames, std::span<const Clip> clips,
                        std::span<const GltfSkin> skins, const GltfOptions& o, std::span<const glm::vec3> budgets);

}  // namespace

GltfOutput write_gltf(const Model& m, std::span<const Clip> clips, std::span<const GltfSkin> skins,
                      const GltfOptions& o) {
  std::vector<FloatFrame> frames;
  std::vector<glm::vec3> budgets;  // the MD2's own precision: half a quantisation step per axis
  frames.reserve(m.frames.size());
  budgets.reserve(m.frames.size());
  for (const Frame& f : m.frames) {
    frames.push_back(decode_frame(f));
    budgets.push_back(glm::abs(f.scale) * 0.5f);
  }
  return write_frames(m, frames, clips, skins, o, budgets);
}

GltfOutput write_gltf_frames(const Model& m, std::span<const FloatFrame> frames, std::span<const Clip> clips,
                             std::span<const GltfSkin> skins, const GltfOptions& o) {
  return write_frames(m, frames, clips, skins, o, {});
}

namespace {

using I16x4 = std::array<int16_t, 4>;  // xyz and padding
using I8x4 = std::array<int8_t, 4>;

// The finest MD2 step of any frame and axis, in glTF units (budgets are half steps in Quake
// units); 0 when there is none (no budgets, or every scale 0).
double finest_frame_step(std::span<const glm::vec3> budgets, float scale) {
  double finest = 0;
  for (const glm::vec3& h : budgets) {
    const glm::vec3 s = gltf_direction(h) * (2.0f * scale);
    for (int k = 0; k < 3; ++k)
      if (s[k] > 0 && (finest == 0 || s[k] < finest)) finest = s[k];
  }
  return finest;
}

int16_t to_i16(double v) { return static_cast<int16_t>(std::clamp(std::lround(v), -32767L, 32767L)); }
int8_t to_i8(double v, uint64_t* clamped = nullptr) {
  const long r = std::lround(v);
  if (clamped && (r > 127 || r < -127)) ++*clamped;
  return static_cast<int8_t>(std::clamp(r, -127L, 127L));
}

GltfOutput write_frames(const Model& m, std::span<const FloatFrame> frames, std::span<const Clip> clips,
                        std::span<const GltfSkin> skins, const GltfOptions& o, std::span<const glm::vec3> budgets) {
  GltfOutput out;
  GltfStats& st = out.stats;
  tinygltf::Model g;
  const bool meshopt = o.compression == GltfCompression::meshopt;
  // Draco cannot hold morph targets (its extension covers the base primitive only), so it is
  // used for a single frame and skipped, with a flag for the caller to report, otherwise.
  const bool draco = o.compression == GltfCompression::draco && frames.size() == 1;
  st.draco_skipped = o.compression == GltfCompression::draco && !draco;
  const bool quant = (o.quantize || meshopt) && !draco;
  ExpandedMesh e = expand(m);
  uint32_t nv = static_cast<uint32_t>(e.xyz.size());
  // Reserve the buffer once: reallocating a megabyte buffer as it grows costs more page
  // faults than the encoding itself (measured on faerie.md2).
  std::size_t expected = 64 * 1024 + std::size_t{nv} * 32 + e.indices.size() * 4 + frames.size() * std::size_t{nv} * 24;
  for (const GltfSkin& s : skins) expected += s.png.size() + 4;
  for (const Clip& c : clips) expected += (c.last - c.first + 2) * (o.weights == WeightsLayout::dense ? 4 * frames.size() : 12);
  Builder b(g, meshopt ? expected / 4 : expected, meshopt);
  g.accessors.reserve(8 + 2 * frames.size() + 2 * clips.size());
  g.bufferViews.reserve(8 + 2 * frames.size() + 3 * clips.size() + skins.size());
  st.vertices_in = m.num_xyz;
  st.degenerate_dropped = e.degenerate_dropped;
  const uint32_t base = o.base_frame < frames.size() ? o.base_frame : 0;
  const FloatFrame& bf = frames[base];

  // glTF faces are counter-clockwise: swap the last two corners of each MD2 triangle.
  std::vector<uint32_t> idx(e.indices.size());
  for (std::size_t t = 0; t + 2 < e.indices.size(); t += 3) {
    idx[t] = e.indices[t];
    idx[t + 1] = e.indices[t + 2];
    idx[t + 2] = e.indices[t + 1];
  }
  if (meshopt && !idx.empty()) {
    // Triangles in vertex-cache order; vertices in spatial order (of the base frame), which
    // every stream (base and each target) follows. The targets are nearly all of the data, and
    // neighbours in space move alike, so their deltas compress better in spatial order than in
    // first-use order (faerie.md2: 6% smaller, Chicken.MD2 23%), at a small cost in the index
    // stream.
    std::vector<uint32_t> opt(idx.size()), remap(nv);
    meshopt_optimizeVertexCache(opt.data(), idx.data(), idx.size(), nv);
    std::vector<float> pos(3 * std::size_t{nv});
    for (uint32_t v = 0; v < nv; ++v) {
      const glm::vec3 p = frames[base].positions[e.xyz[v]];
      pos[3 * v] = p.x, pos[3 * v + 1] = p.y, pos[3 * v + 2] = p.z;
    }
    meshopt_spatialSortRemap(remap.data(), pos.data(), nv, 3 * sizeof(float));
    const uint32_t used = nv;  // expand() makes no vertex that no triangle uses
    std::vector<uint32_t> xyz(used);
    std::vector<uint16_t> stv(used);
    for (uint32_t v = 0; v < nv; ++v)
      if (remap[v] != ~0u) xyz[remap[v]] = e.xyz[v], stv[remap[v]] = e.st[v];
    e.xyz = std::move(xyz);
    e.st = std::move(stv);
    for (uint32_t& i : opt) i = remap[i];
    idx = std::move(opt);
    nv = used;
  }
  st.vertices_out = nv;
  st.triangles = static_cast<uint32_t>(idx.size() / 3);

  const auto gpos = [&](const FloatFrame& f, uint32_t v) { return gltf_direction(f.positions[e.xyz[v]]) * o.scale; };
  std::vector<float> uv(2 * static_cast<std::size_t>(nv));
  const float off = o.uv == UvMode::engine ? 0.5f : 0.0f;
  bool uv_unit = true;
  for (uint32_t v = 0; v < nv; ++v) {
    const St& s = m.st[e.st[v]];
    uv[2 * v] = (static_cast<float>(s.s) + off) / static_cast<float>(m.skinwidth);
    uv[2 * v + 1] = (static_cast<float>(s.t) + off) / static_cast<float>(m.skinheight);
    uv_unit = uv_unit && uv[2 * v] >= 0.0f && uv[2 * v] <= 1.0f && uv[2 * v + 1] >= 0.0f && uv[2 * v + 1] <= 1.0f;
  }

  // Quantisation: one uniform step for every frame, so that position deltas (at most the whole
  // extent) fit int16 and base + delta is exactly the frame's own rounding.
  glm::vec3 centre(0.0f);
  double step = 1.0;
  if (quant) {
    glm::vec3 lo(0.0f), hi(0.0f);
    bool first = true;
    for (const FloatFrame& f : frames)
      for (uint32_t v = 0; v < nv; ++v) {
        const glm::vec3 p = gpos(f, v);
        lo = first ? p : glm::min(lo, p);
        hi = first ? p : glm::max(hi, p);
        first = false;
      }
    centre = (lo + hi) * 0.5f;
    const double extent = std::max({double(hi.x) - lo.x, double(hi.y) - lo.y, double(hi.z) - lo.z});
    // The MD2 itself holds each frame to a lattice of step `scale`, so a uniform step a little
    // under the finest frame scale keeps every position within half of its own frame's step
    // (the error budget) while the deltas stay small integers, which compress far better than
    // a full int16 range would. int16 bounds the step from below: a model nearly flat on one
    // axis (a scale under extent / 32766) cannot meet that axis's budget, and -v says by how
    // much.
    const double finest = finest_frame_step(budgets, o.scale);
    step = std::max(extent / 32766.0, finest * 0.98);
    if (!(step > 0)) step = 1.0;
  }
  const auto quantise = [&](const FloatFrame& f, uint32_t v) {
    const glm::dvec3 q = (glm::dvec3(gpos(f, v)) - glm::dvec3(centre)) / step;
    return I16x4{to_i16(q.x), to_i16(q.y), to_i16(q.z), 0};
  };
  // The error of a decoded position against the frame's own, in Quake units, and against its
  // budget (glTF axes are Quake's y, z, x).
  const auto measure = [&](const FloatFrame& f, uint32_t fi, uint32_t v, const std::array<int32_t, 3>& q) {
    const glm::vec3 exact = gpos(f, v);
    const glm::vec3 budget = budgets.empty() ? glm::vec3(0.0f) : gltf_direction(budgets[fi]);
    for (int k = 0; k < 3; ++k) {
      const double decoded = static_cast<double>(centre[k]) + step * q[static_cast<std::size_t>(k)];
      const double err = std::fabs(decoded - exact[k]) / o.scale;
      st.max_error = std::max(st.max_error, err);
      if (budget[k] > 0) {
        st.max_error_ratio = std::max(st.max_error_ratio, err / budget[k]);
        st.over_budget += err > budget[k];
      }
    }
  };

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  std::vector<glm::vec3> base_pos(nv);
  for (uint32_t v = 0; v < nv; ++v) base_pos[v] = gpos(bf, v);
  const std::vector<glm::vec3> base_nrm = frame_normals(bf, e, st.normals_repaired);
  std::vector<I16x4> qbase;
  std::vector<I8x4> nbase;
  if (quant) {
    qbase.resize(nv);
    for (uint32_t v = 0; v < nv; ++v) {
      qbase[v] = quantise(bf, v);
      measure(bf, base, v, {qbase[v][0], qbase[v][1], qbase[v][2]});
    }
    prim.attributes["POSITION"] = b.ints(qbase, TINYGLTF_COMPONENT_TYPE_SHORT, false, TINYGLTF_TYPE_VEC3, 3, true);
    nbase.resize(nv);
    if (meshopt) {
      // Octahedral filter: the view holds the encoded normals, and the deltas are taken from
      // what a decoder gets back, so base + delta stays exact.
      std::vector<float> f4(4 * std::size_t{nv}, 0.0f);
      for (uint32_t v = 0; v < nv; ++v) {
        const glm::vec3 n = glm::length(base_nrm[v]) > 0 ? glm::normalize(base_nrm[v]) : glm::vec3(0, 0, 1);
        f4[4 * v] = n.x, f4[4 * v + 1] = n.y, f4[4 * v + 2] = n.z;
      }
      std::vector<I8x4> encoded(nv);
      meshopt_encodeFilterOct(encoded.data(), nv, 4, 8, f4.data());
      nbase = encoded;
      meshopt_decodeFilterOct(nbase.data(), nv, 4);
      prim.attributes["NORMAL"] = b.ints(encoded, TINYGLTF_COMPONENT_TYPE_BYTE, true, TINYGLTF_TYPE_VEC3, 3,
                                         false, "OCTAHEDRAL");
    } else {
      for (uint32_t v = 0; v < nv; ++v)
        nbase[v] = {to_i8(base_nrm[v].x * 127.0), to_i8(base_nrm[v].y * 127.0), to_i8(base_nrm[v].z * 127.0), 0};
      prim.attributes["NORMAL"] = b.ints(nbase, TINYGLTF_COMPONENT_TYPE_BYTE, true, TINYGLTF_TYPE_VEC3, 3, false);
    }
    if (uv_unit) {
      std::vector<std::array<uint16_t, 2>> quv(nv);
      for (uint32_t v = 0; v < nv; ++v)
        quv[v] = {static_cast<uint16_t>(std::lround(uv[2 * v] * 65535.0)), static_cast<uint16_t>(std::lround(uv[2 * v + 1] * 65535.0))};
      prim.attributes["TEXCOORD_0"] = b.ints(quv, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, true, TINYGLTF_TYPE_VEC2, 2, false);
    } else {
      st.float_texcoords = true;
      prim.attributes["TEXCOORD_0"] = b.floats(std::span<const float>(uv), TINYGLTF_TYPE_VEC2, 2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    }
  } else if (draco) {
    detail::DracoMesh dm;
    const std::span<const float> p = flatten(base_pos), n = flatten(base_nrm);
    dm.positions.assign(p.begin(), p.end());
    dm.normals.assign(n.begin(), n.end());
    dm.uvs = uv;
    dm.indices = idx;
    // Enough bits that Draco's grid over the largest extent is finer than the frame's own step
    // (the error budget is half of it), plus one for margin.
    glm::vec3 lo(0.0f), hi(0.0f);
    for (uint32_t v = 0; v < nv; ++v) lo = v ? glm::min(lo, base_pos[v]) : base_pos[v], hi = v ? glm::max(hi, base_pos[v]) : base_pos[v];
    const double extent = std::max({double(hi.x) - lo.x, double(hi.y) - lo.y, double(hi.z) - lo.z});
    const double finest = finest_frame_step(budgets, o.scale);
    dm.position_bits = finest > 0 && extent > 0 ? std::clamp(static_cast<int>(std::ceil(std::log2(extent / finest + 1.0))) + 1, 8, 16) : 14;
    const detail::DracoEncoded enc = detail::draco_encode(dm);
    if (enc.error.empty()) {
      const auto accessor = [&](int type, int component, uint32_t count, bool minmax) {
        tinygltf::Accessor a;
        a.componentType = component;
        a.type = type;
        a.count = count;
        if (minmax) {
          a.minValues = {lo.x, lo.y, lo.z};
          a.maxValues = {hi.x, hi.y, hi.z};
        }
        g.accessors.push_back(a);
        return static_cast<int>(g.accessors.size() - 1);
      };
      prim.attributes["POSITION"] = accessor(TINYGLTF_TYPE_VEC3, kFloat, enc.points, true);
      prim.attributes["NORMAL"] = accessor(TINYGLTF_TYPE_VEC3, kFloat, enc.points, false);
      prim.attributes["TEXCOORD_0"] = accessor(TINYGLTF_TYPE_VEC2, kFloat, enc.points, false);
      prim.indices = accessor(TINYGLTF_TYPE_SCALAR,
                              enc.points <= 65535 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                              enc.faces * 3, false);
      const int view = b.view(enc.bytes.data(), enc.bytes.size(), 0, 0, ViewKind::other);
      prim.extensions["KHR_draco_mesh_compression"] =
          object({{"bufferView", tinygltf::Value(view)},
                  {"attributes", object({{"POSITION", tinygltf::Value(enc.position_id)},
                                         {"NORMAL", tinygltf::Value(enc.normal_id)},
                                         {"TEXCOORD_0", tinygltf::Value(enc.uv_id)}})}});
      g.extensionsUsed.push_back("KHR_draco_mesh_compression");
      g.extensionsRequired.push_back("KHR_draco_mesh_compression");
      st.uncompressed_bytes = std::size_t{nv} * 32 + idx.size() * (nv <= 65535 ? 2 : 4);
      const double half_step = extent / ((1 << dm.position_bits) - 1) / 2;  // Draco's grid: half a step at most
      st.max_error = half_step / o.scale;
      if (finest > 0) st.max_error_ratio = half_step / (finest / 2);
    } else {
      st.draco_skipped = true;  // Draco refused the mesh: written uncompressed
    }
  }
  if (!quant && prim.attributes.empty()) {
    prim.attributes["POSITION"] = b.floats(flatten(base_pos), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
    prim.attributes["NORMAL"] = b.floats(flatten(base_nrm), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    prim.attributes["TEXCOORD_0"] = b.floats(std::span<const float>(uv), TINYGLTF_TYPE_VEC2, 2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  }
  if (prim.indices < 0) prim.indices = b.indices(idx, nv);

  // One morph target per frame other than the base, unless it equals the base exactly.
  std::vector<int> target_of_frame(frames.size(), -1);
  std::vector<tinygltf::Value> target_names;
  std::vector<glm::vec3> dp(nv), dn(nv);
  std::vector<I16x4> qd(quant ? nv : 0), all_pos;
  std::vector<I8x4> qn(quant ? nv : 0), all_nrm;
  for (uint32_t f = 0; f < frames.size(); ++f) {
    if (f == base) continue;
    const std::vector<glm::vec3> nrm = frame_normals(frames[f], e, st.normals_repaired);
    bool nonzero = false;
    if (quant) {
      for (uint32_t v = 0; v < nv; ++v) {
        const I16x4 q = quantise(frames[f], v);
        for (int k = 0; k < 3; ++k) qd[v][k] = to_i16(double(q[k]) - qbase[v][k]);
        measure(frames[f], f, v, {qbase[v][0] + qd[v][0], qbase[v][1] + qd[v][1], qbase[v][2] + qd[v][2]});
        if (o.target_normals)
          for (int k = 0; k < 3; ++k) qn[v][k] = to_i8(nrm[v][k] * 127.0 - nbase[v][k], &st.normal_components_clamped);
        nonzero |= qd[v][0] || qd[v][1] || qd[v][2] || qn[v][0] || qn[v][1] || qn[v][2];
      }
    } else {
      for (uint32_t v = 0; v < nv; ++v) {
        dp[v] = gpos(frames[f], v) - base_pos[v];
        dn[v] = o.target_normals ? nrm[v] - base_nrm[v] : glm::vec3(0.0f);
        nonzero |= dp[v] != glm::vec3(0.0f) || dn[v] != glm::vec3(0.0f);
      }
    }
    if (!nonzero) {
      ++st.zero_targets_dropped;  // this frame shows as all weights zero
      continue;
    }
    std::map<std::string, int> target;
    if (quant) {  // every target's deltas go into one view per attribute, written below
      all_pos.insert(all_pos.end(), qd.begin(), qd.end());
      if (o.target_normals) all_nrm.insert(all_nrm.end(), qn.begin(), qn.end());
    } else {
      target["POSITION"] = b.floats(flatten(dp), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
      if (o.target_normals) target["NORMAL"] = b.floats(flatten(dn), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    }
    target_of_frame[f] = static_cast<int>(prim.targets.size());
    prim.targets.push_back(std::move(target));
    target_names.emplace_back(frames[f].name.empty() ? "frame" + std::to_string(f) : frames[f].name);
  }
  const std::size_t targets = prim.targets.size();
  st.targets = static_cast<uint32_t>(targets);
  if (quant && targets > 0) {
    // Two views for all targets (not two per target): a fraction of the JSON, and one long
    // stream per attribute for the codec.
    const int pos_view = b.int_view(all_pos, 3), nrm_view = o.target_normals ? b.int_view(all_nrm, 3) : -1;
    for (std::size_t t = 0; t < targets; ++t) {
      prim.targets[t]["POSITION"] = b.int_accessor(pos_view, all_pos, t * nv, nv, TINYGLTF_COMPONENT_TYPE_SHORT, false,
                                                   TINYGLTF_TYPE_VEC3, 3, true);
      if (o.target_normals)
        prim.targets[t]["NORMAL"] = b.int_accessor(nrm_view, all_nrm, t * nv, nv, TINYGLTF_COMPONENT_TYPE_BYTE, true,
                                                 TINYGLTF_TYPE_VEC3, 3, false);
    }
  }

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
          img.bufferView = b.view(skins[i].png.data(), skins[i].png.size(), 0, 0, ViewKind::image);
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
  if (quant) {  // KHR_mesh_quantization: the dequantisation is the node's transform
    node.translation = {centre.x, centre.y, centre.z};
    node.scale = {step, step, step};
    g.extensionsUsed.push_back("KHR_mesh_quantization");
    g.extensionsRequired.push_back("KHR_mesh_quantization");
  }
  if (meshopt) {
    g.extensionsUsed.push_back("EXT_meshopt_compression");
    g.extensionsRequired.push_back("EXT_meshopt_compression");
  }
  g.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.name = o.name;
  scene.nodes = {0};
  g.scenes.push_back(scene);
  g.defaultScene = 0;

  // One animation per clip: keys at the clip's rate; a looping clip closes on its first frame.
  // Every clip's key times share one view, and so do their weights (sparse indices and values,
  // or dense values): three views in all rather than three per clip.
  if (targets > 0) {
    struct ClipKeys {
      const Clip* clip;
      std::size_t first_time, keys, first_one, ones;
    };
    std::vector<ClipKeys> keyed;
    std::vector<float> times, ones, dense;
    std::vector<uint32_t> one_at;
    for (const Clip& c : clips) {
      if (c.first > c.last || c.last >= frames.size()) continue;
      std::vector<int> key_target;
      ClipKeys ck{&c, times.size(), 0, one_at.size(), 0};
      const uint32_t n = c.last - c.first + 1;
      for (uint32_t k = 0; k < n + (c.loop ? 1 : 0); ++k) {
        times.push_back(static_cast<float>(k) / c.fps);
        key_target.push_back(target_of_frame[c.first + (k % n)]);
      }
      if (key_target.size() < 2) times.push_back(1.0f / c.fps), key_target.push_back(key_target[0]);  // hold a 1-frame clip
      ck.keys = key_target.size();
      // Weights: keys * targets values, one 1.0 per key that shows a target. Sparse stores
      // only those ones (indices strictly increase with the key); dense stores every zero.
      if (o.weights == WeightsLayout::dense) {
        const std::size_t at = dense.size();
        dense.resize(at + ck.keys * targets, 0.0f);
        for (std::size_t k = 0; k < ck.keys; ++k)
          if (key_target[k] >= 0) dense[at + k * targets + static_cast<std::size_t>(key_target[k])] = 1.0f;
      } else {
        for (std::size_t k = 0; k < ck.keys; ++k)
          if (key_target[k] >= 0) one_at.push_back(static_cast<uint32_t>(k * targets + static_cast<std::size_t>(key_target[k])));
        ck.ones = one_at.size() - ck.first_one;
      }
      keyed.push_back(ck);
    }
    ones.assign(one_at.size(), 1.0f);
    const int times_view = times.empty() ? -1 : b.view(times.data(), times.size() * 4, 0);
    const int dense_view = dense.empty() ? -1 : b.view(dense.data(), dense.size() * 4, 0);
    const int index_view = one_at.empty() ? -1 : b.view(one_at.data(), one_at.size() * 4, 0);
    const int ones_view = ones.empty() ? -1 : b.view(ones.data(), ones.size() * 4, 0);
    st.weights_bytes = dense.size() * 4 + one_at.size() * 8;
    std::size_t dense_at = 0;
    for (const ClipKeys& ck : keyed) {
      tinygltf::Accessor in;
      in.bufferView = times_view;
      in.byteOffset = ck.first_time * 4;
      in.componentType = kFloat;
      in.type = TINYGLTF_TYPE_SCALAR;
      in.count = ck.keys;
      in.minValues = {times[ck.first_time]};
      in.maxValues = {times[ck.first_time + ck.keys - 1]};
      g.accessors.push_back(in);
      tinygltf::Accessor out_w;
      out_w.componentType = kFloat;
      out_w.type = TINYGLTF_TYPE_SCALAR;
      out_w.count = ck.keys * targets;
      if (o.weights == WeightsLayout::dense) {
        out_w.bufferView = dense_view;
        out_w.byteOffset = dense_at * 4;
        dense_at += ck.keys * targets;
      } else if (ck.ones > 0) {  // none: an accessor with no data is all zeros
        out_w.sparse.isSparse = true;
        out_w.sparse.count = static_cast<int>(ck.ones);
        out_w.sparse.indices.bufferView = index_view;
        out_w.sparse.indices.byteOffset = static_cast<int>(ck.first_one * 4);
        out_w.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
        out_w.sparse.values.bufferView = ones_view;
        out_w.sparse.values.byteOffset = static_cast<int>(ck.first_one * 4);
      }
      g.accessors.push_back(out_w);
      tinygltf::AnimationSampler smp;
      smp.input = static_cast<int>(g.accessors.size() - 2);
      smp.output = static_cast<int>(g.accessors.size() - 1);
      smp.interpolation = o.interpolation == Interpolation::step ? "STEP" : "LINEAR";
      tinygltf::AnimationChannel ch;
      ch.sampler = 0;
      ch.target_node = 0;
      ch.target_path = "weights";
      tinygltf::Animation anim;
      anim.name = ck.clip->name;
      anim.samplers.push_back(smp);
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
  if (const std::size_t at = json.find(written); o.binary && !quant && at != std::string::npos) {
    json.replace(at, written.size(), "\"buffers\":[" + buffer.dump() + "]");
  } else {  // pretty-printed (.gltf), compact output, or another tinygltf layout: edit it as JSON
    nlohmann::json j = nlohmann::json::parse(json);
    j["buffers"] = nlohmann::json::array({buffer});
    if (meshopt) {
      // The views' uncompressed places are in a fallback buffer with no data (the extension is
      // required, so no client reads it); their compressed bytes are in buffer 0.
      j["buffers"].push_back({{"byteLength", b.fallback_size()}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
      for (const MeshoptView& mv : b.meshopt_views()) {
        nlohmann::json ext = {{"buffer", 0}, {"byteOffset", mv.offset}, {"byteLength", mv.length},
                              {"byteStride", mv.stride}, {"count", mv.count}, {"mode", mv.mode}};
        if (mv.filter) ext["filter"] = mv.filter;
        j["bufferViews"][static_cast<std::size_t>(mv.view)]["extensions"]["EXT_meshopt_compression"] = ext;
      }
      st.uncompressed_bytes = b.uncompressed();
    }
    // Integer accessors' bounds as integers (tinygltf writes every bound as a double).
    for (nlohmann::json& a : j["accessors"])
      if (a["componentType"] != kFloat)
        for (const char* key : {"min", "max"})
          if (a.contains(key))
            for (nlohmann::json& x : a[key]) x = static_cast<int64_t>(std::llround(x.get<double>()));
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

}  // namespace

std::vector<std::byte> GltfOutput::glb() const {
  std::vector<std::byte> all;
  all.reserve(glb_head.size() + bin.size());
  all.insert(all.end(), glb_head.begin(), glb_head.end());
  all.insert(all.end(), bin.begin(), bin.end());
  return all;
}

}  // namespace md2
