// The glTF reader's data access: buffer views (EXT_meshopt_compression decoded into views of
// our own) and accessors, each checked against its view and buffer before a byte is read, so
// a count, offset or stride from a stranger's file can neither read past a buffer nor make us
// allocate without bound (the data must exist before we size anything from its count).
#include <cmath>

#include <meshoptimizer.h>

#include "core/common/internal.hpp"
#include "import_gltf_internal.hpp"

namespace md2::gltfin {
namespace {

constexpr uint64_t kMaxCount = uint64_t{1} << 28;
constexpr uint64_t kMaxValues = uint64_t{1} << 26;   // read over all accessors (256 MB of floats)
constexpr uint64_t kMaxDecoded = uint64_t{1} << 28;  // EXT_meshopt_compression output, all views

// An unsigned integer field of an extension object: absent is 0; a negative, fractional or
// huge number is refused (tinygltf's GetNumberAsInt would convert it with undefined behaviour).
bool uint_field(const tinygltf::Value& e, const char* key, uint64_t& out) {
  out = 0;
  if (!e.Has(key)) return true;
  const tinygltf::Value& v = e.Get(key);
  if (!v.IsNumber()) return false;
  const double d = v.GetNumberAsDouble();
  if (!(d >= 0.0) || d > 9007199254740992.0 || d != std::floor(d)) return false;
  out = static_cast<uint64_t>(d);
  return true;
}

Failure bad(int index, const std::string& what, const std::string& why, uint64_t offset = 0) {
  return {Code::IMPORT_ACCESSOR_BAD, offset, {std::to_string(index), what, why}};
}
Failure past(const std::string& what, const std::string& index, const std::string& detail, uint64_t offset = 0) {
  return {Code::IMPORT_ACCESSOR_OUT_OF_BOUNDS, offset, {index, what, detail}};
}

float component(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? *p / 255.0f : *p;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0f : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return static_cast<float>(v);
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

uint32_t unsigned_component(const unsigned char* p, int type) {
  if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) return *p;
  if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
    uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// Elements of `size` bytes, `stride` apart, from `offset` in a view of `length` bytes.
bool fits(uint64_t offset, uint64_t count, uint64_t stride, uint64_t size, uint64_t length) {
  if (count == 0) return offset <= length;
  return offset <= length && size <= length - offset && (count - 1) <= (length - offset - size) / stride;
}

int meshopt_filter(const std::string& f, unsigned char* data, std::size_t count, std::size_t stride) {
  if (f == "OCTAHEDRAL" && (stride == 4 || stride == 8))
    meshopt_decodeFilterOct(data, count, stride);
  else if (f == "QUATERNION" && stride == 8)
    meshopt_decodeFilterQuat(data, count, stride);
  else if (f == "EXPONENTIAL" && stride % 4 == 0)
    meshopt_decodeFilterExp(data, count, stride);
  else if (!f.empty() && f != "NONE")
    return -1;
  return 0;
}

}  // namespace

Diagnostic to_diagnostic(const Failure& f) { return diagnostic(f.code, f.offset, f.args); }

const tinygltf::Accessor* Accessors::get(int index) const {
  if (index < 0 || static_cast<std::size_t>(index) >= m_.accessors.size()) return nullptr;
  return &m_.accessors[static_cast<std::size_t>(index)];
}

uint64_t Accessors::where(const tinygltf::Accessor& a) const {
  if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= m_.bufferViews.size()) return 0;
  const tinygltf::BufferView& v = m_.bufferViews[static_cast<std::size_t>(a.bufferView)];
  if (v.buffer != 0 || !bin_offset_ || m_.buffers.empty()) return 0;
  const uint64_t at = uint64_t{v.byteOffset} + a.byteOffset;  // inside the BIN chunk, or unknown
  return at < m_.buffers[0].data.size() && at >= v.byteOffset ? bin_offset_ + at : 0;
}

std::optional<std::span<const unsigned char>> Accessors::view(int index, Failure& fail) const {
  const std::string name = "buffer view " + std::to_string(index);
  if (index < 0 || static_cast<std::size_t>(index) >= m_.bufferViews.size()) {
    fail = past("views", std::to_string(index), "there are " + std::to_string(m_.bufferViews.size()));
    return std::nullopt;
  }
  if (const auto it = decoded_.find(index); it != decoded_.end()) return std::span<const unsigned char>(it->second);
  const tinygltf::BufferView& v = m_.bufferViews[static_cast<std::size_t>(index)];
  if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= m_.buffers.size()) {
    fail = past("buffers", name, "buffer " + std::to_string(v.buffer) + " does not exist");
    return std::nullopt;
  }
  const std::vector<unsigned char>& data = m_.buffers[static_cast<std::size_t>(v.buffer)].data;
  if (!fits(v.byteOffset, 1, 1, v.byteLength, data.size())) {
    fail = past("buffer", name,
                "bytes " + std::to_string(v.byteOffset) + "+" + std::to_string(v.byteLength) + " of a buffer of " +
                    std::to_string(data.size()));
    return std::nullopt;
  }
  return std::span<const unsigned char>(data.data() + v.byteOffset, v.byteLength);
}

bool Accessors::decode_meshopt(Failure& fail) {
  uint64_t decoded_total = 0;
  for (std::size_t i = 0; i < m_.bufferViews.size(); ++i) {
    const auto it = m_.bufferViews[i].extensions.find("EXT_meshopt_compression");
    if (it == m_.bufferViews[i].extensions.end()) continue;
    const tinygltf::Value& e = it->second;
    uint64_t buffer = 0, offset = 0, length = 0, stride = 0, count = 0;
    const bool fields = uint_field(e, "buffer", buffer) && uint_field(e, "byteOffset", offset) &&
                        uint_field(e, "byteLength", length) && uint_field(e, "byteStride", stride) &&
                        uint_field(e, "count", count);
    const std::string mode = e.Get("mode").IsString() ? e.Get("mode").Get<std::string>() : "",
                      filter = e.Get("filter").IsString() ? e.Get("filter").Get<std::string>() : "";
    const std::string name = "buffer view " + std::to_string(i);
    if (!fields)
      return fail = {Code::IMPORT_PARSE, 0, {name + ": an EXT_meshopt_compression field is not an unsigned integer"}},
             false;
    if (buffer >= m_.buffers.size() ||
        !fits(offset, 1, 1, length, m_.buffers[static_cast<std::size_t>(buffer)].data.size())) {
      fail = past("compressed buffer", name,
                  "its EXT_meshopt_compression data lies outside buffer " + std::to_string(buffer));
      return false;
    }
    if (stride == 0 || stride > 256 || count > kMaxCount || (decoded_total += count * stride) > kMaxDecoded) {
      fail = {Code::IMPORT_OVER_LIMIT,
              0,
              {name + "'s EXT_meshopt_compression (count " + std::to_string(count) + ", stride " +
                   std::to_string(stride) + ", decoded bytes of all views)",
               std::to_string(decoded_total), std::to_string(kMaxDecoded)}};
      return false;
    }
    std::vector<unsigned char> out(count * stride);
    const unsigned char* src = m_.buffers[buffer].data.data() + offset;
    int rc = -1;
    if (mode == "ATTRIBUTES" && stride % 4 == 0)
      rc = meshopt_decodeVertexBuffer(out.data(), count, stride, src, length);
    else if (mode == "TRIANGLES" && (stride == 2 || stride == 4) && count % 3 == 0)
      rc = meshopt_decodeIndexBuffer(out.data(), count, stride, src, length);
    else if (mode == "INDICES" && (stride == 2 || stride == 4))
      rc = meshopt_decodeIndexSequence(out.data(), count, stride, src, length);
    if (rc == 0) rc = meshopt_filter(filter, out.data(), count, stride);
    if (rc != 0) {
      fail = {Code::IMPORT_PARSE,
              0,
              {name + ": EXT_meshopt_compression data (mode " + mode + ", filter " + filter + ") does not decode"}};
      return false;
    }
    decoded_[static_cast<int>(i)] = std::move(out);
  }
  return true;
}

bool Accessors::typed(int index, std::initializer_list<int> types, Failure& fail) const {
  const tinygltf::Accessor* a = get(index);
  if (a && std::find(types.begin(), types.end(), a->type) != types.end()) return true;
  fail = a ? bad(index, "type " + std::to_string(a->type), "not a type this attribute takes", where(*a))
           : past("accessors", std::to_string(index), "there are " + std::to_string(m_.accessors.size()));
  return false;
}

bool Accessors::check(int index, std::initializer_list<int> types, Failure& fail) const {
  const tinygltf::Accessor* a = get(index);
  if (!a) {
    fail = past("accessors", std::to_string(index), "there are " + std::to_string(m_.accessors.size()));
    return false;
  }
  const int comps = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a->type));
  const int size = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a->componentType));
  if (comps < 1 || size < 1 || std::find(types.begin(), types.end(), a->type) == types.end()) {
    fail = bad(index, "type " + std::to_string(a->type) + ", component " + std::to_string(a->componentType),
               "not a type this attribute takes", where(*a));
    return false;
  }
  if (a->count > kMaxCount) {
    fail = past("limit", std::to_string(index), "count " + std::to_string(a->count) + " > " + std::to_string(kMaxCount),
                where(*a));
    return false;
  }
  if (a->bufferView < 0) return true;  // zeros (and sparse values)
  const std::optional<std::span<const unsigned char>> v = view(a->bufferView, fail);
  if (!v) return false;
  const uint64_t elem = static_cast<uint64_t>(comps) * static_cast<uint64_t>(size);
  const tinygltf::BufferView& bv = m_.bufferViews[static_cast<std::size_t>(a->bufferView)];
  const uint64_t stride = bv.byteStride ? bv.byteStride : elem;
  if (stride < elem || stride > 252) {
    fail = bad(index, "stride " + std::to_string(stride),
               "smaller than an element (" + std::to_string(elem) + " bytes) or over 252", where(*a));
    return false;
  }
  if (!fits(a->byteOffset, a->count, stride, elem, v->size())) {
    fail = past("buffer view", std::to_string(index),
                std::to_string(a->count) + " elements of " + std::to_string(elem) + " bytes, stride " +
                    std::to_string(stride) + ", from " + std::to_string(a->byteOffset) + " in a view of " +
                    std::to_string(v->size()),
                where(*a));
    return false;
  }
  return true;
}

// Sparse substitution: `count` indices (strictly increasing, below the accessor's count) and
// their values, each in a view of its own.
bool Accessors::sparse(const tinygltf::Accessor& a, int index, std::vector<float>& out, Failure& fail) const {
  const auto& sp = a.sparse;
  const auto n = static_cast<uint64_t>(sp.count);
  const int comps = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  const int csize = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
  const int isize = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(sp.indices.componentType));
  if (sp.count < 1 || n > a.count || (isize != 1 && isize != 2 && isize != 4) ||
      sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
      sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT) {
    fail = bad(index, "sparse count " + std::to_string(sp.count),
               "not 1.." + std::to_string(a.count) + " with unsigned indices");
    return false;
  }
  const auto iv = view(sp.indices.bufferView, fail);
  const auto vv = iv ? view(sp.values.bufferView, fail) : std::nullopt;
  if (!iv || !vv) return false;
  const uint64_t elem = static_cast<uint64_t>(comps) * static_cast<uint64_t>(csize);
  if (!fits(static_cast<uint64_t>(std::max(0, sp.indices.byteOffset)), n, static_cast<uint64_t>(isize),
            static_cast<uint64_t>(isize), iv->size()) ||
      !fits(static_cast<uint64_t>(std::max(0, sp.values.byteOffset)), n, elem, elem, vv->size()) ||
      sp.indices.byteOffset < 0 || sp.values.byteOffset < 0) {
    fail = past("sparse views", std::to_string(index), std::to_string(n) + " indices and values");
    return false;
  }
  const unsigned char* ip = iv->data() + sp.indices.byteOffset;
  const unsigned char* vp = vv->data() + sp.values.byteOffset;
  for (uint64_t k = 0; k < n; ++k) {
    const uint32_t at = unsigned_component(ip + k * static_cast<uint64_t>(isize), sp.indices.componentType);
    if (at >= a.count) {
      fail = bad(index, "sparse index " + std::to_string(at), "past its count " + std::to_string(a.count));
      return false;
    }
    for (int c = 0; c < comps; ++c)
      out[at * static_cast<uint64_t>(comps) + static_cast<uint64_t>(c)] =
          component(vp + k * elem + static_cast<uint64_t>(c * csize), a.componentType, a.normalized);
  }
  return true;
}

bool Accessors::spend(uint64_t values, int index, Failure& fail) const {
  spent_ += values;
  if (spent_ <= kMaxValues) return true;
  fail = past("limit", std::to_string(index),
              std::to_string(spent_) + " values read in all, over " + std::to_string(kMaxValues));
  return false;
}

bool Accessors::floats(int index, std::initializer_list<int> types, std::vector<float>& out, Failure& fail) const {
  if (const auto it = draco_floats_.find(index); it != draco_floats_.end()) {  // count * comps, checked then
    if (!typed(index, types, fail) || !spend(it->second.size(), index, fail)) return false;
    out = it->second;
    return true;
  }
  if (!check(index, types, fail)) return false;
  const tinygltf::Accessor& a = *get(index);
  const auto comps = static_cast<uint64_t>(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type)));
  if (!spend(a.count * comps, index, fail)) return false;
  const auto csize = static_cast<uint64_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType)));
  if (a.bufferView < 0 && a.count * comps > (uint64_t{1} << 22)) {
    fail = past("limit", std::to_string(index), "a count of " + std::to_string(a.count) + " with no data");
    return false;
  }
  out.assign(a.count * comps, 0.0f);
  if (a.bufferView >= 0) {
    const std::span<const unsigned char> v = *view(a.bufferView, fail);
    const tinygltf::BufferView& bv = m_.bufferViews[static_cast<std::size_t>(a.bufferView)];
    const uint64_t stride = bv.byteStride ? bv.byteStride : comps * csize;
    for (uint64_t i = 0; i < a.count; ++i)
      for (uint64_t c = 0; c < comps; ++c)
        out[i * comps + c] = component(v.data() + a.byteOffset + i * stride + c * csize, a.componentType, a.normalized);
  }
  if (a.sparse.isSparse && !sparse(a, index, out, fail)) return false;
  for (const float f : out)
    if (!std::isfinite(f) || std::fabs(f) > static_cast<float>(detail::kMaxCoordinate)) {
      fail = bad(index, "a value of " + std::to_string(f), "not a finite number within 1e30", where(a));
      return false;
    }
  return true;
}

bool Accessors::uints(int index, std::initializer_list<int> types, std::vector<uint32_t>& out, Failure& fail) const {
  if (const auto it = draco_uints_.find(index); it != draco_uints_.end()) {  // decoded by Draco
    if (!typed(index, types, fail) || !spend(it->second.size(), index, fail)) return false;
    out = it->second;
    return true;
  }
  if (!check(index, types, fail)) return false;
  const tinygltf::Accessor& a = *get(index);
  const int ct = a.componentType;
  if ((ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
       ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) ||
      a.bufferView < 0 || a.sparse.isSparse) {
    fail = bad(index, "component " + std::to_string(ct),
               "indices and joints must be unsigned integers in a buffer view", where(a));
    return false;
  }
  const auto comps = static_cast<uint64_t>(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type)));
  const auto csize = static_cast<uint64_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(ct)));
  if (!spend(a.count * comps, index, fail)) return false;
  const std::span<const unsigned char> v = *view(a.bufferView, fail);
  const tinygltf::BufferView& bv = m_.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const uint64_t stride = bv.byteStride ? bv.byteStride : comps * csize;
  out.resize(a.count * comps);
  for (uint64_t i = 0; i < a.count; ++i)
    for (uint64_t c = 0; c < comps; ++c)
      out[i * comps + c] = unsigned_component(v.data() + a.byteOffset + i * stride + c * csize, ct);
  return true;
}

}  // namespace md2::gltfin
