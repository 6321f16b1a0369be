// The glTF writer's binary buffer: buffer views, raw or EXT_meshopt_compression, and the
// accessors over them. meshoptimizer is used here and for vertex order (gltf_geometry.cpp).
#include <meshoptimizer.h>

#include <array>
#include <cstring>
#include <memory>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "gltf/common/parallel.hpp"
#include "gltf_internal.hpp"
#include "meshopt_stream.hpp"

namespace md2::gltf {

// Touching a fresh multi-megabyte buffer page by page costs one fault per 4 KiB page, which in
// a virtual machine outweighs the encoding itself (faerie.md2: ~600 faults of ~1300 in the
// whole process). Asking the kernel to populate the range takes one call instead. A hint only:
// on kernels without MADV_POPULATE_WRITE (< 5.14) it fails and nothing changes.
// Where transparent huge pages are on request (the kernel's "madvise" mode), a 2 MiB-aligned
// stretch of the buffer asks for them first: one fault for 512 pages. `capacity` reaches 2 MiB
// past what is populated, so that such a stretch lies inside it.
constexpr std::size_t kHugePage = std::size_t{2} << 20;

void prefault(void* p, std::size_t n, std::size_t capacity) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  const auto page = static_cast<uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto at = reinterpret_cast<uintptr_t>(p);
#if defined(MADV_HUGEPAGE)
  const uintptr_t huge_begin = (at + kHugePage - 1) & ~(kHugePage - 1), huge_end = (at + capacity) & ~(kHugePage - 1);
  if (huge_end > huge_begin) madvise(reinterpret_cast<void*>(huge_begin), huge_end - huge_begin, MADV_HUGEPAGE);
#endif
  const uintptr_t begin = (at + page - 1) & ~(page - 1);
  const uintptr_t end = (at + n) & ~(page - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#else
  (void)p;
  (void)n;
  (void)capacity;
#endif
}

namespace {

void pad4(Bytes& bin) {
  while (bin.size() % 4) bin.push_back(std::byte{0});
}

// Appends `size` bytes at p (resize leaves them unwritten; one memcpy writes them).
void append(Bytes& bin, const std::byte* p, std::size_t size) {
  const std::size_t at = bin.size();
  bin.resize(at + size);
  if (size) std::memcpy(bin.data() + at, p, size);
}

// meshoptimizer's codecs, writing into `out` (at least the bound's bytes): the size written.
std::size_t index_bound(std::size_t count) { return meshopt_encodeIndexBufferBound(count, count); }

std::size_t encode_indices(std::byte* out, const std::byte* p, std::size_t count, std::size_t index_size) {
  std::vector<unsigned int> idx(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (index_size == 2) {
      uint16_t v;
      std::memcpy(&v, p + 2 * i, 2);
      idx[i] = v;
    } else {
      std::memcpy(&idx[i], p + 4 * i, 4);
    }
  }
  return meshopt_encodeIndexBuffer(reinterpret_cast<unsigned char*>(out), index_bound(count), idx.data(), count);
}

std::size_t encode_vertices(std::byte* out, const std::byte* p, std::size_t count, std::size_t stride) {
  return meshopt_encodeVertexBuffer(reinterpret_cast<unsigned char*>(out),
                                    meshopt_encodeVertexBufferBound(count, stride), p, count, stride);
}

}  // namespace

Builder::Builder(tinygltf::Model& g, std::size_t expected_bytes, bool meshopt, Helpers& helpers)
    : g_(g), meshopt_(meshopt), helpers_(helpers) {
  bin_.reserve(expected_bytes >= kHugePage ? expected_bytes + kHugePage : expected_bytes);
  prefault(bin_.data(), expected_bytes, bin_.capacity());
}

int Builder::view(const void* data, std::size_t size, int target, std::size_t stride, ViewKind kind, const char* filter,
                  std::size_t index_size) {
  const auto* p = static_cast<const std::byte*>(data);
  if (!meshopt_ || kind == ViewKind::image) {
    pad4(bin_);
    const std::size_t at = bin_.size();
    append(bin_, p, size);
    return raw_view(at, size, target);
  }
  BufferView bv;
  bv.byteLength = size;
  bv.target = target;
  meshopt_view(bv, p, size, stride, kind, filter, index_size);
  return push_view(bv);
}

// A view of `size` bytes of buffer 0 at `offset`, already there.
int Builder::raw_view(std::size_t offset, std::size_t size, int target) {
  BufferView bv;
  bv.buffer = 0;
  bv.byteOffset = offset;
  bv.byteLength = size;
  bv.target = target;
  return push_view(bv);
}

int Builder::push_view(const BufferView& bv) {
  uncompressed_ += bv.byteLength;
  views_.push_back(bv);
  return static_cast<int>(views_.size() - 1);
}

// The view's own place is in the fallback buffer 1 (its compressed bytes go into buffer 0),
// and its record but for where in buffer 0 its bytes are.
MeshoptView Builder::meshopt_record(BufferView& bv, std::size_t size, std::size_t stride, ViewKind kind,
                                    const char* filter, std::size_t index_size) {
  fallback_ = (fallback_ + 3) / 4 * 4;
  bv.buffer = 1;
  bv.byteOffset = fallback_;
  fallback_ += size;
  MeshoptView m;
  m.view = static_cast<int>(views_.size());
  m.stride = kind == ViewKind::index ? index_size : stride ? stride : 4;
  m.count = size / m.stride;
  if (kind == ViewKind::index) m.mode = "TRIANGLES";
  if (kind != ViewKind::index) m.filter = filter;
  return m;
}

void Builder::meshopt_view(BufferView& bv, const std::byte* p, std::size_t size, std::size_t stride, ViewKind kind,
                           const char* filter, std::size_t index_size) {
  MeshoptView m = meshopt_record(bv, size, stride, kind, filter, index_size);
  // Encoded straight into buffer 0, over room for the codec's bound (the buffer's reserve
  // covers the largest view's: see gltf.cpp's expected_bytes), then cut to what it wrote.
  pad4(bin_);
  m.offset = bin_.size();
  const std::size_t bound =
      kind == ViewKind::index ? index_bound(m.count) : meshopt_encodeVertexBufferBound(m.count, m.stride);
  bin_.resize(m.offset + bound);
  std::byte* out = bin_.data() + m.offset;
  m.length = kind == ViewKind::index ? encode_indices(out, p, m.count, index_size)
                                     : encode_vertices(out, p, m.count, m.stride);
  bin_.resize(m.offset + m.length);
  meshopt_views_.push_back(m);
}

namespace {

// A view compressed into memory of its own, of the codec's bound but left unwritten where the
// codec does not write (never faulted in).
struct Encoded {
  std::unique_ptr<std::byte[]> data;
  std::size_t size = 0;
};

// The views compressed side by side on the helpers: view 0 into `bin` at `at` (grown to its
// bound here, before any thread writes), the others into memory of their own.
std::vector<Encoded> encode_side_by_side(std::span<const VertexData> views, Bytes& bin, std::size_t at,
                                         Helpers& helpers) {
  std::vector<Encoded> encoded(views.size());
  bin.resize(at + meshopt_encodeVertexBufferBound(views[0].size / views[0].stride, views[0].stride));
  helpers.for_each(views.size(), [&](std::size_t i) {
    const VertexData& v = views[i];
    const std::size_t count = v.size / v.stride;
    std::byte* out = bin.data() + at;
    if (i > 0) {
      encoded[i].data = std::make_unique_for_overwrite<std::byte[]>(meshopt_encodeVertexBufferBound(count, v.stride));
      out = encoded[i].data.get();
    }
    encoded[i].size = encode_vertices(out, static_cast<const std::byte*>(v.data), count, v.stride);
  });
  bin.resize(at + encoded[0].size);
  return encoded;
}

}  // namespace

// A compressed vertex view's records: `length` bytes at `offset` of buffer 0, already there.
int Builder::encoded_vertex_view(const VertexData& v, std::size_t offset, std::size_t length) {
  BufferView bv;
  bv.byteLength = v.size;
  bv.target = TINYGLTF_TARGET_ARRAY_BUFFER;
  MeshoptView m = meshopt_record(bv, v.size, v.stride, ViewKind::vertex, v.filter, 4);
  m.offset = offset;
  m.length = length;
  meshopt_views_.push_back(m);
  const int id = push_view(bv);
  stride_if_padded(id, v.stride, v.packed);
  return id;
}

// With meshopt and helpers, the views are compressed side by side, then recorded in order:
// view 0 where it was compressed (as view() would), the others copied after it.
std::vector<int> Builder::vertex_views(std::span<const VertexData> views) {
  std::vector<int> ids;
  if (!meshopt_ || views.size() < 2 || !helpers_.any()) {
    for (const VertexData& v : views) {
      ids.push_back(view(v.data, v.size, TINYGLTF_TARGET_ARRAY_BUFFER, v.stride, ViewKind::vertex, v.filter));
      stride_if_padded(ids.back(), v.stride, v.packed);
    }
    return ids;
  }
  pad4(bin_);
  const std::size_t at = bin_.size();
  const std::vector<Encoded> encoded = encode_side_by_side(views, bin_, at, helpers_);
  ids.push_back(encoded_vertex_view(views[0], at, encoded[0].size));
  for (std::size_t i = 1; i < views.size(); ++i) {
    pad4(bin_);
    const std::size_t offset = bin_.size();
    append(bin_, encoded[i].data.get(), encoded[i].size);
    ids.push_back(encoded_vertex_view(views[i], offset, encoded[i].size));
  }
  return ids;
}

namespace {

// Each stream's room in open_room()'s stretch is its ranges' bounds and 4 bytes more, so that
// the padding written before a stream (after one that filled its own bounds) never reaches the
// next room's bytes, which are moved only after it.
std::size_t room_with_slack(const ChunkedStream& s) { return s.room() + 4; }

}  // namespace

std::vector<std::byte*> Builder::open_room(std::span<const ChunkedStream* const> streams) {
  pad4(bin_);
  room_at_ = bin_.size();
  std::size_t size = 0;
  for (const ChunkedStream* s : streams) size += room_with_slack(*s);
  bin_.resize(room_at_ + size);
  std::vector<std::byte*> rooms;
  for (std::size_t i = 0, at = room_at_; i < streams.size(); at += room_with_slack(*streams[i++]))
    rooms.push_back(bin_.data() + at);
  return rooms;
}

std::vector<int> Builder::close_room(std::span<const ChunkedStream* const> streams, std::span<const VertexData> views) {
  std::vector<int> ids;
  std::size_t at = room_at_, room = room_at_;  // each stream is moved down to `at` from its room
  for (std::size_t i = 0; i < streams.size(); room += room_with_slack(*streams[i++])) {
    while (at % 4) bin_[at++] = std::byte{0};  // pad4's padding, at most 3 bytes into the slack
    const std::size_t length = streams[i]->assemble(bin_.data() + at, bin_.data() + room);
    ids.push_back(encoded_vertex_view(views[i], at, length));
    at += length;
  }
  bin_.resize(at);
  return ids;
}

int Builder::push_accessor(Accessor&& a) {
  accessors_.push_back(std::move(a));
  return static_cast<int>(accessors_.size() - 1);
}

namespace {

// A float accessor's bounds over `count` elements of N floats at `p`: found in float (exact:
// the values are floats), stored as double. N a constant, so each element is one fixed copy.
template <std::size_t N>
void float_bounds(const std::byte* p, std::size_t count, Accessor& a) {
  std::array<float, N> lo{}, hi{};
  if (count > 0) std::memcpy(lo.data(), p, sizeof lo), hi = lo;
  for (std::size_t i = 1; i < count; ++i) {
    std::array<float, N> x;
    std::memcpy(x.data(), p + i * sizeof x, sizeof x);
    for (std::size_t c = 0; c < N; ++c) {
      lo[c] = x[c] < lo[c] ? x[c] : lo[c];
      hi[c] = x[c] > hi[c] ? x[c] : hi[c];
    }
  }
  a.minValues.assign(lo.begin(), lo.end());
  a.maxValues.assign(hi.begin(), hi.end());
}

void float_bounds(const std::byte* p, std::size_t count, int components, Accessor& a) {
  switch (components) {
    case 1:
      return float_bounds<1>(p, count, a);
    case 2:
      return float_bounds<2>(p, count, a);
    case 3:
      return float_bounds<3>(p, count, a);
    default:
      return float_bounds<4>(p, count, a);
  }
}

Accessor float_accessor(int view, std::size_t count, int type) {
  return view_accessor(view, 0, kFloat, false, type, count);
}

}  // namespace

int Builder::floats(std::span<const float> v, int type, int components, int target, bool minmax) {
  const int bv = view(v.data(), v.size() * sizeof(float), target, 4 * static_cast<std::size_t>(components),
                      target == TINYGLTF_TARGET_ARRAY_BUFFER ? ViewKind::vertex : ViewKind::other);
  Accessor a = float_accessor(bv, v.size() / static_cast<std::size_t>(components), type);
  if (minmax) float_bounds(reinterpret_cast<const std::byte*>(v.data()), a.count, components, a);
  return push_accessor(std::move(a));
}

std::byte* Builder::open(std::size_t count) {
  pad4(bin_);
  open_at_ = bin_.size();
  bin_.resize(open_at_ + count * sizeof(float));
  return bin_.data() + open_at_;
}

int Builder::close(std::size_t first, std::size_t count, int type, int components, bool minmax, const Bounds3* known) {
  const std::size_t at = open_at_ + first * sizeof(float);
  Accessor a = float_accessor(raw_view(at, count * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER),
                              count / static_cast<std::size_t>(components), type);
  if (minmax && known) {
    a.minValues.assign(known->lo.begin(), known->lo.end());
    a.maxValues.assign(known->hi.begin(), known->hi.end());
  } else if (minmax) {
    float_bounds(bin_.data() + at, a.count, components, a);
  }
  return push_accessor(std::move(a));
}

int Builder::indices(const std::vector<uint32_t>& idx, uint32_t vertex_count) {
  Accessor a;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = idx.size();
  if (vertex_count <= 65535) {  // 65535 is the restart index for uint16
    std::vector<uint16_t> s(idx.begin(), idx.end());
    a.bufferView = view(s.data(), s.size() * 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, 0, ViewKind::index, nullptr, 2);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  } else {
    a.bufferView =
        view(idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, 0, ViewKind::index, nullptr, 4);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  }
  return push_accessor(std::move(a));
}

int Builder::bare_accessor(int type, int component, uint32_t count) {
  return push_accessor(view_accessor(-1, 0, component, false, type, count));
}

}  // namespace md2::gltf

namespace md2::gltf {

tinygltf::Accessor to_tinygltf(const Accessor& a) {
  tinygltf::Accessor t;
  t.bufferView = a.bufferView;
  t.byteOffset = a.byteOffset;
  t.componentType = a.componentType;
  t.normalized = a.normalized;
  t.count = a.count;
  t.type = a.type;
  t.minValues = a.minValues;
  t.maxValues = a.maxValues;
  t.sparse.isSparse = a.sparse.isSparse;
  t.sparse.count = a.sparse.count;
  t.sparse.indices.bufferView = a.sparse.indices.bufferView;
  t.sparse.indices.byteOffset = a.sparse.indices.byteOffset;
  t.sparse.indices.componentType = a.sparse.indices.componentType;
  t.sparse.values.bufferView = a.sparse.values.bufferView;
  t.sparse.values.byteOffset = a.sparse.values.byteOffset;
  return t;
}

tinygltf::BufferView to_tinygltf(const BufferView& v) {
  tinygltf::BufferView t;
  t.buffer = v.buffer;
  t.byteOffset = v.byteOffset;
  t.byteLength = v.byteLength;
  t.byteStride = v.byteStride;
  t.target = v.target;
  return t;
}

}  // namespace md2::gltf
