// Bake: in-between frames at a chosen rate. The engine draws a frame between keyframes a and b
// as a + (b - a) * backlerp for positions (R_DrawAliasModel's lerp) and lights with the normals;
// md2tool lerps and renormalises the normals too.
#include <cmath>

#include <glm/geometric.hpp>

#include "core/common/internal.hpp"
#include "md2/core.hpp"

namespace md2 {

uint32_t steps_per_interval(double anim_time_ms, double frame_time_ms) {
  if (!(anim_time_ms > 0.0) || !(frame_time_ms > 0.0)) return 1;
  const double steps = std::round(anim_time_ms / frame_time_ms);
  return steps < 1.0 ? 1u : steps > 10000.0 ? 10000u : static_cast<uint32_t>(steps);
}

BakedClip bake_clip(const Clip& clip, uint32_t steps) {
  BakedClip out;
  out.name = clip.name;
  out.steps = steps < 1 ? 1 : steps;
  out.loop = clip.loop;
  out.keyframes = clip.last >= clip.first ? clip.last - clip.first + 1 : 0;
  if (out.keyframes == 0) return out;
  const uint32_t n = out.keyframes;
  const uint32_t intervals = clip.loop ? n : n - 1;
  for (uint32_t k = 0; k < intervals; ++k) {
    const uint32_t a = clip.first + k, b = clip.first + (k + 1) % n;
    for (uint32_t s = 0; s < out.steps; ++s)
      out.samples.push_back({a, b, static_cast<float>(s) / static_cast<float>(out.steps)});
  }
  if (!clip.loop || n == 1) out.samples.push_back({clip.last, clip.last, 0.0f});  // end on the last keyframe
  if (clip.loop && n == 1) out.samples.pop_back();  // one looping keyframe: n * steps frames already
  return out;
}

FloatFrame bake_frame(const Model& m, const BakeSample& s) {
  const Frame& fa = m.frames[s.a];
  const Frame& fb = m.frames[s.b];
  FloatFrame out;
  out.name = s.t == 0.0f ? fa.name : fa.name + "+" + std::to_string(s.t).substr(0, 4);
  out.positions.resize(m.num_xyz);
  out.normals.resize(m.num_xyz);
  for (uint32_t v = 0; v < m.num_xyz; ++v) {
    const glm::vec3 pa = position(fa, v), pb = position(fb, v);
    out.positions[v] = pa + (pb - pa) * s.t;
    const glm::vec3 n = normal(fa.verts[v].normal) * (1.0f - s.t) + normal(fb.verts[v].normal) * s.t;
    // Opposite normals (or an unknown one) can cancel: keep it zero, which writers repair.
    out.normals[v] = detail::normalize_or(n, glm::vec3(0.0f), 1e-6f);
  }
  return out;
}

}  // namespace md2
