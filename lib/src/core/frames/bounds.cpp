// Positions and bounds of frames: decoded keyframes, float frames, the points a camera fits.
#include <cassert>

#include <glm/common.hpp>

#include "md2/core.hpp"

namespace md2 {

Bounds frame_bounds(const Frame& frame) {
  Bounds b;
  for (uint32_t i = 0; i < frame.verts.size(); ++i) {
    const glm::vec3 p = position(frame, i);
    if (i == 0) b.min = b.max = p;
    b.min = glm::min(b.min, p);
    b.max = glm::max(b.max, p);
  }
  return b;
}

Bounds model_bounds(const Model& model) {
  Bounds b;
  for (std::size_t i = 0; i < model.frames.size(); ++i) {
    const Bounds f = frame_bounds(model.frames[i]);
    if (i == 0) b = f;
    b.min = glm::min(b.min, f.min);
    b.max = glm::max(b.max, f.max);
  }
  return b;
}

Bounds float_frame_bounds(const FloatFrame& f) {
  Bounds b;
  for (std::size_t i = 0; i < f.positions.size(); ++i) {
    b.min = i == 0 ? f.positions[i] : glm::min(b.min, f.positions[i]);
    b.max = i == 0 ? f.positions[i] : glm::max(b.max, f.positions[i]);
  }
  return b;
}

std::vector<glm::vec3> frame_points(const Model& model, uint32_t first, uint32_t last) {
  assert(first <= last && last < model.frames.size());  // the caller's contract
  std::vector<glm::vec3> points;
  for (uint32_t f = first; f <= last; ++f) {
    const Frame& frame = model.frames[f];
    for (uint32_t v = 0; v < frame.verts.size(); ++v) points.push_back(position(frame, v));
  }
  return points;
}

}  // namespace md2
