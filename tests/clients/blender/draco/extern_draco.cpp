// The Draco decoder library Blender's glTF importer loads (libextern_draco.so), which Debian's
// Blender package does not ship. This implements the C functions the importer calls (their
// signatures are declared in io_scene_gltf2/blender/imp/gltf2_io_draco_compression_extension.py)
// on Debian's libdraco, so clients.blender can import md2tool's Draco output. Test-only.
#include <draco/compression/decode.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

struct Decoder {
  std::unique_ptr<draco::Mesh> mesh;
  std::map<uint32_t, std::vector<uint8_t>> attributes;  // by unique id, converted
  std::vector<uint8_t> indices;
};

std::size_t component_size(std::size_t type) {
  switch (type) {
    case 5120:
    case 5121:
      return 1;
    case 5122:
    case 5123:
      return 2;
    default:
      return 4;
  }
}

std::size_t component_count(const char* type) {
  const std::string t = type ? type : "";
  return t == "SCALAR" ? 1 : t == "VEC2" ? 2 : t == "VEC3" ? 3 : t == "VEC4" ? 4 : t == "MAT4" ? 16 : 0;
}

template <typename T>
void convert(const draco::PointAttribute& a, std::size_t points, std::size_t comps, std::vector<uint8_t>& out) {
  out.resize(points * comps * sizeof(T));
  std::vector<T> value(comps);
  for (std::size_t p = 0; p < points; ++p) {
    a.ConvertValue<T>(a.mapped_index(draco::PointIndex(static_cast<uint32_t>(p))), static_cast<int8_t>(comps),
                      value.data());
    std::memcpy(out.data() + p * comps * sizeof(T), value.data(), comps * sizeof(T));
  }
}

}  // namespace

extern "C" {

void* decoderCreate() { return new Decoder; }
void decoderRelease(void* d) { delete static_cast<Decoder*>(d); }

bool decoderDecode(void* d, void* data, std::size_t size) {
  draco::DecoderBuffer buffer;
  buffer.Init(static_cast<const char*>(data), size);
  draco::Decoder decoder;
  auto r = decoder.DecodeMeshFromBuffer(&buffer);
  if (!r.ok()) return false;
  static_cast<Decoder*>(d)->mesh = std::move(r).value();
  return true;
}

uint32_t decoderGetVertexCount(void* d) { return static_cast<Decoder*>(d)->mesh->num_points(); }
uint32_t decoderGetIndexCount(void* d) { return static_cast<Decoder*>(d)->mesh->num_faces() * 3; }

bool decoderAttributeIsNormalized(void* d, uint32_t id) {
  const draco::PointAttribute* a = static_cast<Decoder*>(d)->mesh->GetAttributeByUniqueId(id);
  return a && a->normalized();
}

bool decoderReadAttribute(void* d, uint32_t id, std::size_t component_type, const char* type) {
  Decoder& dec = *static_cast<Decoder*>(d);
  const draco::PointAttribute* a = dec.mesh->GetAttributeByUniqueId(id);
  const std::size_t comps = component_count(type);
  if (!a || comps == 0) return false;
  std::vector<uint8_t>& out = dec.attributes[id];
  const std::size_t n = dec.mesh->num_points();
  switch (component_type) {
    case 5120:
      convert<int8_t>(*a, n, comps, out);
      break;
    case 5121:
      convert<uint8_t>(*a, n, comps, out);
      break;
    case 5122:
      convert<int16_t>(*a, n, comps, out);
      break;
    case 5123:
      convert<uint16_t>(*a, n, comps, out);
      break;
    case 5125:
      convert<uint32_t>(*a, n, comps, out);
      break;
    case 5126:
      convert<float>(*a, n, comps, out);
      break;
    default:
      return false;
  }
  return true;
}

std::size_t decoderGetAttributeByteLength(void* d, uint32_t id) {
  return static_cast<Decoder*>(d)->attributes[id].size();
}
void decoderCopyAttribute(void* d, uint32_t id, void* out) {
  const std::vector<uint8_t>& a = static_cast<Decoder*>(d)->attributes[id];
  std::memcpy(out, a.data(), a.size());
}

bool decoderReadIndices(void* d, std::size_t component_type) {
  Decoder& dec = *static_cast<Decoder*>(d);
  const std::size_t size = component_size(component_type);
  if (component_type != 5121 && component_type != 5123 && component_type != 5125) return false;
  dec.indices.resize(dec.mesh->num_faces() * 3 * size);
  for (draco::FaceIndex f(0); f < dec.mesh->num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = dec.mesh->face(f)[k].value();
      std::memcpy(dec.indices.data() + (f.value() * 3 + static_cast<uint32_t>(k)) * size, &v, size);  // little-endian
    }
  return true;
}

std::size_t decoderGetIndicesByteLength(void* d) { return static_cast<Decoder*>(d)->indices.size(); }
void decoderCopyIndices(void* d, void* out) {
  const std::vector<uint8_t>& i = static_cast<Decoder*>(d)->indices;
  std::memcpy(out, i.data(), i.size());
}

}  // extern "C"
