// Quake -> glTF positions, and per-frame vertex normals in glTF axes: shared by the glTF writer,
// the OBJ writer, the VAT and the renderer. The axes themselves are inline in md2/core.hpp.
#include <glm/geometric.hpp>

#include "core/common/internal.hpp"

namespace md2 {

glm::vec3 gltf_position(const Frame& frame, uint32_t vertex, float scale) {
  return gltf_direction(position(frame, vertex)) * scale;
}

namespace gltf {

namespace {

// Area-weighted face normals around each MD2 vertex, for the vertices whose normal is zero.
std::vector<glm::vec3> face_normals(const FloatFrame& f, const ExpandedMesh& e) {
  std::vector<glm::vec3> face(f.positions.size(), glm::vec3(0.0f));
  for (std::size_t t = 0; t + 2 < e.indices.size(); t += 3) {
    const uint32_t a = e.xyz[e.indices[t]], b = e.xyz[e.indices[t + 1]], c = e.xyz[e.indices[t + 2]];
    const glm::vec3 pa = gltf_direction(f.positions[a]), pb = gltf_direction(f.positions[b]),
                    pc = gltf_direction(f.positions[c]);
    const glm::vec3 nn = glm::cross(pc - pa, pb - pa);  // MD2 is clockwise from outside
    face[a] += nn;
    face[b] += nn;
    face[c] += nn;
  }
  return face;
}

}  // namespace

// Per-frame vertex normals in glTF axes, one per MD2 vertex. A zero normal (an index >= 162
// in the file, or opposite normals cancelling in a bake) is replaced by the area-weighted
// normal of the faces around that vertex.
void xyz_normals(const FloatFrame& f, const ExpandedMesh& e, uint32_t& repaired, std::vector<glm::vec3>& out) {
  const std::size_t n = f.positions.size();
  out.resize(n);
  bool any_zero = false;
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = gltf_direction(f.normals[i]);
    any_zero |= f.normals[i] == glm::vec3(0.0f);
  }
  if (!any_zero) return;
  const std::vector<glm::vec3> face = face_normals(f, e);
  for (std::size_t i = 0; i < n; ++i) {
    if (f.normals[i] != glm::vec3(0.0f)) continue;
    ++repaired;
    out[i] = detail::normalize_or(face[i], glm::vec3(0.0f, 1.0f, 0.0f));
  }
}

std::vector<glm::vec3> xyz_normals(const FloatFrame& f, const ExpandedMesh& e, uint32_t& repaired) {
  std::vector<glm::vec3> out;
  xyz_normals(f, e, repaired, out);
  return out;
}

}  // namespace gltf

}  // namespace md2
