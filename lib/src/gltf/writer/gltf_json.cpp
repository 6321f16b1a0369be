// The GLB's JSON text with the accessors and buffer views written here, not through tinygltf's
// nlohmann tree: they are nearly all of a morph-target model's JSON objects (two of each per
// frame), and the tree (a std::map per object, then its dump) was about a sixth of a convert's
// instructions. The text is what tinygltf's SerializeGltfAccessor / SerializeGltfBufferView
// and nlohmann's compact dump would give, key for key and digit for digit (sorted keys,
// nlohmann's own shortest float digits); tests/gltf/test_gltf.cpp compares them byte for byte.
#include <charconv>
#include <cmath>

#include "gltf_internal.hpp"

namespace md2::gltf {

namespace {

template <typename T>
void put_int(std::string& s, T v) {
  char buf[24];
  s.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

void put_double(std::string& s, double x) {
  if (!std::isfinite(x)) {  // as nlohmann's dump_float
    s += "null";
    return;
  }
  char buf[64];
  s.append(buf, nlohmann::detail::to_chars(buf, buf + sizeof buf, x));
}

// Writes `"key":`, after a comma unless it is the object's first.
void key(std::string& s, const char* k, bool& first) {
  if (!first) s += ',';
  first = false;
  s += '"';
  s += k;
  s += "\":";
}

void bounds(std::string& s, const char* name, const std::vector<double>& v, bool floats, bool& first) {
  if (v.empty()) return;
  key(s, name, first);
  s += '[';
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ',';
    if (floats)
      put_double(s, v[i]);
    else
      put_int(s, static_cast<int>(v[i]));  // tinygltf writes an integer accessor's bounds as int
  }
  s += ']';
}

const char* type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "";
  }
}

// Sparse accessors: the animations' weights (gltf_animation.cpp).
void sparse(std::string& s, const Accessor& a) {
  const auto& sp = a.sparse;
  s += "{\"count\":";
  put_int(s, sp.count);
  s += ",\"indices\":{\"bufferView\":";
  put_int(s, sp.indices.bufferView);
  s += ",\"byteOffset\":";
  put_int(s, sp.indices.byteOffset);
  s += ",\"componentType\":";
  put_int(s, sp.indices.componentType);
  s += "},\"values\":{\"bufferView\":";
  put_int(s, sp.values.bufferView);
  s += ",\"byteOffset\":";
  put_int(s, sp.values.byteOffset);
  s += "}}";
}

void accessor(std::string& s, const Accessor& a) {
  bool first = true;
  s += '{';
  if (a.bufferView >= 0) key(s, "bufferView", first), put_int(s, a.bufferView);
  if (a.byteOffset != 0) key(s, "byteOffset", first), put_int(s, static_cast<int>(a.byteOffset));
  key(s, "componentType", first), put_int(s, a.componentType);
  key(s, "count", first), put_int(s, a.count);
  bounds(s, "max", a.maxValues, a.componentType == kFloat, first);
  bounds(s, "min", a.minValues, a.componentType == kFloat, first);
  if (a.normalized) key(s, "normalized", first), s += "true";
  if (a.sparse.isSparse) key(s, "sparse", first), sparse(s, a);
  key(s, "type", first), s += '"', s += type_name(a.type), s += '"';
  s += '}';
}

void meshopt_extension(std::string& s, const MeshoptView& m) {
  s += "{\"EXT_meshopt_compression\":{\"buffer\":0,\"byteLength\":";
  put_int(s, m.length);
  s += ",\"byteOffset\":";
  put_int(s, m.offset);
  s += ",\"byteStride\":";
  put_int(s, m.stride);
  s += ",\"count\":";
  put_int(s, m.count);
  if (m.filter) s += ",\"filter\":\"", s += m.filter, s += '"';
  s += ",\"mode\":\"", s += m.mode, s += "\"}}";
}

void buffer_view(std::string& s, const BufferView& v, const MeshoptView* m) {
  bool first = true;
  s += '{';
  key(s, "buffer", first), put_int(s, v.buffer);
  key(s, "byteLength", first), put_int(s, v.byteLength);
  if (v.byteOffset > 0) key(s, "byteOffset", first), put_int(s, v.byteOffset);
  if (v.byteStride >= 4) key(s, "byteStride", first), put_int(s, v.byteStride);
  if (m) key(s, "extensions", first), meshopt_extension(s, *m);
  if (v.target == TINYGLTF_TARGET_ARRAY_BUFFER || v.target == TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER)
    key(s, "target", first), put_int(s, v.target);
  s += '}';
}

void accessors_text(std::string& s, const std::vector<Accessor>& all) {
  s += '[';
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i) s += ',';
    accessor(s, all[i]);
  }
  s += ']';
}

void views_text(std::string& s, const std::vector<BufferView>& all, const std::vector<MeshoptView>& meshopt) {
  std::vector<const MeshoptView*> ext(all.size(), nullptr);
  for (const MeshoptView& m : meshopt)
    if (m.view >= 0 && static_cast<std::size_t>(m.view) < all.size()) ext[static_cast<std::size_t>(m.view)] = &m;
  s += '[';
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i) s += ',';
    buffer_view(s, all[i], ext[i]);
  }
  s += ']';
}

}  // namespace

std::string dump_with_views(const nlohmann::json& j, const Builder& b) {
  std::string s;
  s.reserve(256 * (b.accessors().size() + b.buffer_views().size()) + 4096);
  s += '{';
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    key(s, it.key().c_str(), first);
    if (it.key() == "accessors")
      accessors_text(s, b.accessors());
    else if (it.key() == "bufferViews")
      views_text(s, b.buffer_views(), b.meshopt_views());
    else
      s += it.value().dump();
  }
  s += '}';
  return s;
}

}  // namespace md2::gltf
