// The glTF writer's encoding of one mesh's streams, shared by its two files:
// gltf_primitive.cpp (the base attributes, and encode_mesh) and gltf_targets.cpp (the morph
// targets). Internal to the glTF part.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "gltf_internal.hpp"

namespace md2::gltf {

// One frame's quantisation error as it is measured: the largest distance per axis between a
// decoded and an exact position (glTF units), and the vertices over budget. The divisions (by
// the scale, then the budget) are done once a frame on the largest distances: both are
// monotonic, so the maxima are the numbers per-vertex divisions gave.
struct FrameError {
  glm::vec3 budget{0.0f};  // half the frame's step per axis, Quake units (0: none)
  glm::dvec3 cut{0.0};     // a little under budget * scale: only past it can a vertex be over
  glm::dvec3 worst{0.0};
  uint64_t over = 0;
};

// What every encoding step of one mesh reads, and the stats it adds to.
struct Encoder {
  Builder& b;
  const MeshInput& mesh;
  const Geometry& geo;
  const GltfOptions& o;
  GltfStats& st;
  Grid grid;
  uint32_t nv = 0;

  glm::vec3 pos(const FloatFrame& f, uint32_t v) const { return vertex_position(f, geo, v, o.scale); }
  I16x4 quantise(const FloatFrame& f, uint32_t v) const {
    const glm::dvec3 q = (glm::dvec3(pos(f, v)) - glm::dvec3(grid.centre)) / grid.step;
    return I16x4{to_i16(q.x), to_i16(q.y), to_i16(q.z), 0};
  }
  // Frame fi's error, before its first vertex (glTF axes are Quake's y, z, x).
  FrameError frame_error(uint32_t fi) const {
    FrameError e;
    e.budget = mesh.budgets.empty() ? glm::vec3(0.0f) : gltf_direction(mesh.budgets[fi]);
    e.cut = glm::dvec3(e.budget) * static_cast<double>(o.scale) * (1.0 - 1e-9);
    return e;
  }
  // The error of a decoded position against the frame's own: in Quake units and against the
  // frame's budget once the frame is done (finish).
  // `copies`: how many output vertices the position stands for (their over-budget tally).
  // Inlined into each vertex loop, so that the frame's maxima stay in registers.
  [[gnu::always_inline]] void measure(FrameError& e, const FloatFrame& frame, uint32_t v,
                                      const std::array<int32_t, 3>& q, uint32_t copies = 1) const {
    const glm::vec3 exact = pos(frame, v);
    for (int k = 0; k < 3; ++k) {
      const double decoded = static_cast<double>(grid.centre[k]) + grid.step * q[static_cast<std::size_t>(k)];
      const double d = std::fabs(decoded - exact[k]);
      e.worst[k] = std::max(e.worst[k], d);
      if (e.budget[k] > 0 && d > e.cut[k]) e.over += d / o.scale > e.budget[k] ? copies : 0;
    }
  }
  void finish(const FrameError& e) const {
    for (int k = 0; k < 3; ++k) {
      const double err = e.worst[k] / o.scale;
      st.max_error = std::max(st.max_error, err);
      if (e.budget[k] > 0) st.max_error_ratio = std::max(st.max_error_ratio, err / e.budget[k]);
    }
    st.over_budget += e.over;
  }
};

// The base frame as the primitive's own attributes.
struct Base {
  std::vector<glm::vec3> pos, nrm;  // float, glTF axes
  std::vector<I16x4> qpos;          // quantised: what targets are deltas from
  std::vector<I8x4> qnrm;
};

// One morph target per frame other than the base, unless it equals the base exactly; runs of
// frames are shared with the Builder's helpers, where it has any (the same bytes as on one).
void morph_targets(Encoder& en, const Base& base, EncodedMesh& out);

}  // namespace md2::gltf
