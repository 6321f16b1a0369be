// Draco behind one file (draco.cpp); not part of the public API.
#pragma once

#include <cstdint>
#include <span>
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

// A KHR_draco_mesh_compression buffer decoded: each asked attribute (by its unique id, with its
// component count) as `components` floats a point, and three indices a triangle. `error` is set
// when Draco refuses the bytes, an attribute is missing or has fewer components, or the points
// are more than `max_points`.
struct DracoWanted {
  int unique_id = -1;
  int components = 0;
};
struct DracoDecoded {
  uint32_t points = 0;
  std::vector<std::vector<float>> attributes;  // in the order asked
  std::vector<uint32_t> indices;
  std::string error;
};
DracoDecoded draco_decode(std::span<const unsigned char> bytes, std::span<const DracoWanted> wanted,
                          uint64_t max_points);

}  // namespace md2::detail
