// Declarations shared between the library's stages (the core's, which the other parts may
// use too); not part of the public API.
#pragma once

#include "md2/core.hpp"

namespace md2::detail {

// The largest |position| a decoded frame may have: far inside float range, so that no stage
// (differences between frames, interpolation, bounds) overflows to infinity. decode refuses
// frames past it and quantize_frame never writes one.
inline constexpr double kMaxCoordinate = 1e30;

}  // namespace md2::detail

namespace md2::gltf {
// A frame's normals in glTF axes, one per MD2 vertex, zero ones replaced by the area-weighted
// normal of their faces (counted in `repaired`); axes.cpp, for the glTF writer, VAT and renderer.
std::vector<glm::vec3> xyz_normals(const FloatFrame& f, const ExpandedMesh& e, uint32_t& repaired);
}  // namespace md2::gltf
