// Draco behind one file (draco.cpp); not part of the public API.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace md2::detail {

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
