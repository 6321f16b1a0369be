// Declarations shared between the library's stages; not part of the public API.
#pragma once

#include "md2/md2.hpp"

namespace md2::detail {

// The largest |position| a decoded frame may have: far inside float range, so that no stage
// (differences between frames, interpolation, bounds) overflows to infinity. decode refuses
// frames past it and quantize_frame never writes one.
inline constexpr double kMaxCoordinate = 1e30;

// One static mesh for KHR_draco_mesh_compression (draco.cpp, the only file with Draco).
struct DracoMesh {
  std::vector<float> positions, normals, uvs;  // 3, 3 and 2 per point
  std::vector<uint32_t> indices;               // three per triangle
  int position_bits = 14;
};
struct DracoEncoded {
  std::vector<std::byte> bytes;
  uint32_t points = 0, faces = 0;  // as encoded (what a decoder returns)
  int position_id = -1, normal_id = -1, uv_id = -1;
  std::string error;  // set when Draco refused the mesh
};
DracoEncoded draco_encode(const DracoMesh& mesh);

}  // namespace md2::detail

namespace md2::gltf {
// A frame's normals in glTF axes, one per MD2 vertex, zero ones replaced by the area-weighted
// normal of their faces (counted in `repaired`); gltf_geometry.cpp, used by the VAT too.
std::vector<glm::vec3> xyz_normals(const FloatFrame& f, const ExpandedMesh& e, uint32_t& repaired);
}  // namespace md2::gltf
