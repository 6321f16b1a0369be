// KHR_draco_mesh_compression: the only file that includes Draco. It encodes one static
// triangle mesh; gltf.cpp writes the glTF around it.
#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include "core/common/internal.hpp"
#include "draco.hpp"

namespace md2::detail {

namespace {

int add_attribute(draco::Mesh& mesh, draco::GeometryAttribute::Type type, const std::vector<float>& values,
                  int components) {
  draco::GeometryAttribute ga;
  ga.Init(type, nullptr, static_cast<uint8_t>(components), draco::DT_FLOAT32, false,
          static_cast<int64_t>(sizeof(float)) * components, 0);
  const uint32_t n = mesh.num_points();
  const int id = mesh.AddAttribute(ga, true, n);
  for (uint32_t i = 0; i < n; ++i)
    mesh.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(i),
                                          values.data() + static_cast<std::size_t>(i) * components);
  return id;
}

}  // namespace

DracoEncoded draco_encode(const DracoMesh& in) {
  DracoEncoded out;
  draco::Mesh mesh;
  const auto n = static_cast<uint32_t>(in.positions.size() / 3);
  mesh.set_num_points(n);
  for (std::size_t t = 0; t + 2 < in.indices.size(); t += 3)
    mesh.AddFace(
        {draco::PointIndex(in.indices[t]), draco::PointIndex(in.indices[t + 1]), draco::PointIndex(in.indices[t + 2])});
  const int pos = add_attribute(mesh, draco::GeometryAttribute::POSITION, in.positions, 3);
  const int nrm = add_attribute(mesh, draco::GeometryAttribute::NORMAL, in.normals, 3);
  const int uv = add_attribute(mesh, draco::GeometryAttribute::TEX_COORD, in.uvs, 2);
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, in.position_bits);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, 10);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, 12);
  encoder.SetSpeedOptions(3, 5);
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
  if (!status.ok()) {
    out.error = status.error_msg_string();
    return out;
  }
  const auto* p = reinterpret_cast<const std::byte*>(buffer.data());
  out.bytes.assign(p, p + buffer.size());
  // The counts a client gets back (Draco may split or reorder points): from a decode.
  draco::DecoderBuffer db;
  db.Init(buffer.data(), buffer.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&db);
  if (!decoded.ok()) {
    out.error = decoded.status().error_msg_string();
    return out;
  }
  out.points = decoded.value()->num_points();
  out.faces = decoded.value()->num_faces();
  out.position_id = static_cast<int>(mesh.attribute(pos)->unique_id());
  out.normal_id = static_cast<int>(mesh.attribute(nrm)->unique_id());
  out.uv_id = static_cast<int>(mesh.attribute(uv)->unique_id());
  return out;
}

namespace {

std::string attribute_values(const draco::Mesh& mesh, const DracoWanted& w, std::vector<float>& out) {
  const draco::PointAttribute* a = mesh.GetAttributeByUniqueId(static_cast<uint32_t>(w.unique_id));
  if (!a) return "no attribute with unique id " + std::to_string(w.unique_id);
  if (w.components < 1 || w.components > 4 || a->num_components() < w.components)
    return "attribute " + std::to_string(w.unique_id) + " has " + std::to_string(a->num_components()) +
           " components, not " + std::to_string(w.components);
  out.assign(static_cast<std::size_t>(mesh.num_points()) * static_cast<std::size_t>(w.components), 0.0f);
  for (uint32_t i = 0; i < mesh.num_points(); ++i)
    if (!a->ConvertValue<float>(a->mapped_index(draco::PointIndex(i)), static_cast<int8_t>(w.components),
                                out.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(w.components)))
      return "attribute " + std::to_string(w.unique_id) + " cannot be read as numbers";
  return {};
}

}  // namespace

DracoDecoded draco_decode(std::span<const unsigned char> bytes, std::span<const DracoWanted> wanted,
                          uint64_t max_points) {
  DracoDecoded out;
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) {
    out.error = "Draco cannot decode it: " + decoded.status().error_msg_string();
    return out;
  }
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  if (mesh->num_points() > max_points) {
    out.error = std::to_string(mesh->num_points()) + " points are over the limit of " + std::to_string(max_points);
    return out;
  }
  out.points = mesh->num_points();
  for (const DracoWanted& w : wanted) {
    out.attributes.emplace_back();
    if (std::string e = attribute_values(*mesh, w, out.attributes.back()); !e.empty()) {
      out.error = std::move(e);
      return out;
    }
  }
  out.indices.reserve(static_cast<std::size_t>(mesh->num_faces()) * 3);
  for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f)
    for (int k = 0; k < 3; ++k) out.indices.push_back(mesh->face(f)[k].value());
  return out;
}

}  // namespace md2::detail
