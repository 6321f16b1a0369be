// What the morph targets' two encoders share: gltf_targets.cpp (float, quantised, and the
// fallback of compressed) and gltf_targets_chunked.cpp (compressed, range by range). Internal
// to the glTF part.
#pragma once

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "gltf_encoder.hpp"

namespace md2::gltf {

// A target's attributes: their accessors by name.
using Target = std::map<std::string, int>;

// What a run of frames is computed in: no allocation per frame.
struct RunScratch {
  FloatFrame frame;
  std::vector<glm::vec3> xyz_normals, normals;
  std::vector<I16x4> qd;  // per Sources entry
  std::vector<I8x4> qn;
};

// A run's (or a range's) stats added to the whole's: sums and maxima, so the same whoever ran
// what and in whatever order.
inline void merge_run_stats(GltfStats& into, const GltfStats& r) {
  into.max_error = std::max(into.max_error, r.max_error);
  into.max_error_ratio = std::max(into.max_error_ratio, r.max_error_ratio);
  into.over_budget += r.over_budget;
  into.normal_components_clamped += r.normal_components_clamped;
  into.normals_repaired += r.normals_repaired;
}

// The frame other than the base in slot s (slots skip the base frame).
inline uint32_t frame_of_slot(std::size_t slot, uint32_t base) {
  return static_cast<uint32_t>(slot) + (slot >= base ? 1 : 0);
}

// Frame f's quantised deltas from the base per xyz vertex into s.qd (and s.qn with
// `normals`), computed once per xyz vertex (`src`: the position, normal and base are the xyz
// vertex's); the over-budget and clamped tallies still count output vertices, into en.st.
// Whether any is non-zero. Normals: s.xyz_normals, the frame's.
inline bool source_deltas(const Encoder& en, const Base& base, const FloatFrame& frame, uint32_t f, const Sources& src,
                          bool normals, RunScratch& s) {
  const std::vector<uint32_t>& xyz = en.geo.expanded.xyz;
  s.qd.resize(src.first.size());  // every entry is written below
  s.qn.resize(normals ? src.first.size() : 0);
  bool nonzero = false;
  FrameError error = en.frame_error(f);
  for (std::size_t i = 0; i < src.first.size(); ++i) {
    const uint32_t v = src.first[i];
    const I16x4 q = en.quantise(frame, v);
    I16x4& d = s.qd[i];
    for (int k = 0; k < 3; ++k)  // to_i16 of the difference, which is whole: a clamp
      d[k] = static_cast<int16_t>(std::clamp(int{q[k]} - int{base.qpos[v][k]}, -32767, 32767));
    d[3] = 0;
    en.measure(error, frame, v, {base.qpos[v][0] + d[0], base.qpos[v][1] + d[1], base.qpos[v][2] + d[2]},
               src.copies[i]);
    nonzero |= d[0] || d[1] || d[2];
    if (!normals) continue;
    uint64_t clamped = 0;
    const glm::vec3& n = s.xyz_normals[xyz[v]];
    I8x4& qn = s.qn[i];
    for (int k = 0; k < 3; ++k) qn[k] = to_i8(n[k] * 127.0 - base.qnrm[v][k], &clamped);
    qn[3] = 0;
    en.st.normal_components_clamped += clamped * src.copies[i];
    nonzero |= qn[0] || qn[1] || qn[2];
  }
  en.finish(error);  // a frame equal to the base is measured too
  return nonzero;
}

// Compressed quantised targets, range by range of the views as their deltas are computed, on
// the Builder's helpers (gltf_targets_chunked.cpp): an accessor per target in `targets` and
// per frame other than the base whether it was kept. False, with nothing written and no
// stats counted, where a frame equals the base (its target is dropped, and every later one
// moves: the caller encodes the views whole instead) or the codec fails.
bool chunked_targets(Encoder& en, const Base& base, std::size_t count, std::vector<Target>& targets,
                     std::vector<uint8_t>& kept);
// The buffer room chunked_targets takes for `vertices` target vertices on `threads` threads.
std::size_t chunked_room(std::size_t vertices, unsigned threads);

}  // namespace md2::gltf
