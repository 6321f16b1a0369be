// Declarations shared between the library's stages (the core's, which the other parts may
// use too); not part of the public API.
#pragma once

#include <cmath>

#include <glm/geometric.hpp>

#include "md2/core.hpp"

namespace md2::detail {

// n / |n|, or `fallback` where |n| is not above `min_length` or not finite (a zero normal, one
// that opposite normals cancelled, an overflow): the one normalise of the library.
inline glm::vec3 normalize_or(glm::vec3 n, glm::vec3 fallback, float min_length = 0.0f) {
  const float len = glm::length(n);
  return len > min_length && std::isfinite(len) ? n / len : fallback;
}

// The largest |position| a decoded frame may have: far inside float range, so that no stage
// (differences between frames, interpolation, bounds) overflows to infinity. decode refuses
// frames past it and quantize_frame never writes one.
inline constexpr double kMaxCoordinate = 1e30;

// The MD2 vertex of each source vertex the triangles `indices` use, numbered in order of first
// use: vertices whose positions are equal in every frame (-0 and +0 alike) are one. build_model
// lays out its xyz so (import_build.cpp); fitting counts a simplified mesh's vertices with it.
std::vector<uint32_t> weld_positions(const ImportedMesh& m, std::span<const uint32_t> indices, uint32_t& count);

}  // namespace md2::detail

namespace md2::gltf {
// A frame's normals in glTF axes, one per MD2 vertex, zero ones replaced by the area-weighted
// normal of their faces (counted in `repaired`); axes.cpp, for the glTF writer, VAT and renderer.
std::vector<glm::vec3> xyz_normals(const FloatFrame& f, const ExpandedMesh& e, uint32_t& repaired);
// The same into `out` (resized; its storage reused from frame to frame).
void xyz_normals(const FloatFrame& f, const ExpandedMesh& e, uint32_t& repaired, std::vector<glm::vec3>& out);
}  // namespace md2::gltf
