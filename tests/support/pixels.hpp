// Comparing two renders on a transparent background: silhouettes (alpha > 0) and colours; and
// the pose a render is compared against.
#pragma once

#include <cstdlib>

#include <glm/geometric.hpp>

#include "md2/md2.hpp"

namespace md2test {

// Two frames lerped as bake_frame lerps keyframes (normals renormalised), for the geometry a
// VAT draw with row lerp is compared against.
inline md2::FloatFrame lerp_frames(const md2::FloatFrame& fa, const md2::FloatFrame& fb, float t) {
  md2::FloatFrame f = fa;
  for (std::size_t v = 0; v < f.positions.size(); ++v) {
    f.positions[v] = fa.positions[v] + (fb.positions[v] - fa.positions[v]) * t;
    const glm::vec3 n = fa.normals[v] * (1.0f - t) + fb.normals[v] * t;
    const float len = glm::length(n);
    f.normals[v] = len > 1e-6f ? n / len : glm::vec3(0.0f);
  }
  return f;
}

// Silhouette intersection over union, and the mean absolute RGB difference (0..255 a channel)
// over the pixels inside both.
struct Match {
  double iou = 0, mean_diff = 0;
  std::size_t covered = 0;  // pixels inside both
};

inline Match compare(const md2::RgbaImage& a, const md2::RgbaImage& b) {
  Match m;
  std::size_t either = 0;
  double diff = 0;
  for (std::size_t i = 0; i + 3 < a.pixels.size() && i + 3 < b.pixels.size(); i += 4) {
    const bool in_a = a.pixels[i + 3] > 0, in_b = b.pixels[i + 3] > 0;
    either += in_a || in_b;
    if (!in_a || !in_b) continue;
    ++m.covered;
    for (std::size_t c = 0; c < 3; ++c) diff += std::abs(int{a.pixels[i + c]} - int{b.pixels[i + c]});
  }
  m.iou = either ? static_cast<double>(m.covered) / static_cast<double>(either) : 0.0;
  m.mean_diff = m.covered ? diff / (3.0 * static_cast<double>(m.covered)) : 0.0;
  return m;
}

}  // namespace md2test
