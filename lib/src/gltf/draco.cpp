// KHR_draco_mesh_compression: the only file that includes Draco. It encodes one static
// triangle mesh; gltf.cpp writes the glTF around it.
#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include "draco.hpp"
#include "internal.hpp"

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

}  // namespace md2::detail
