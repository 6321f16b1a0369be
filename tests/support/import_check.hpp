// The round-trip check of the reverse direction: an MD2 rebuilt from a glTF or OBJ has the
// original's frames, clips (as md2tool groups them), non-degenerate triangles in order with the
// same st and corners within `half_steps` half steps of each original frame (per axis).
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>

#include "md2/md2.hpp"

namespace md2test {

// Two MD2 vertices at the same place in every frame: one vertex once welded.
inline bool together(const md2::Model& m, uint16_t a, uint16_t b) {
  for (const md2::Frame& f : m.frames)
    if (f.verts[a].v != f.verts[b].v) return false;
  return true;
}

// The triangles that draw something: no corner repeated, nor two at one place in every frame.
inline std::vector<md2::Triangle> drawn(const md2::Model& m) {
  std::vector<md2::Triangle> out;
  for (const md2::Triangle& t : m.tris)
    if (!together(m, t.xyz[0], t.xyz[1]) && !together(m, t.xyz[1], t.xyz[2]) && !together(m, t.xyz[0], t.xyz[2]))
      out.push_back(t);
  return out;
}

// The largest per-axis distance between triangle ta of a and tb of b over every frame, in
// units of each original frame's half step times half_steps (<= 1: within budget).
inline double corner_error(const md2::Model& a, const md2::Triangle& ta, const md2::Model& b, const md2::Triangle& tb,
                           double half_steps) {
  double worst = 0;
  for (std::size_t f = 0; f < a.frames.size(); ++f)
    for (std::size_t k = 0; k < 3; ++k) {
      const glm::vec3 pa = md2::position(a.frames[f], ta.xyz[k]), pb = md2::position(b.frames[f], tb.xyz[k]);
      for (int x = 0; x < 3; ++x) {
        const double budget = 0.5 * a.frames[f].scale[x] * half_steps + 1e-5 * (1.0 + std::fabs(pa[x]));
        worst = std::max(worst, std::fabs(pa[x] - pb[x]) / budget);
      }
    }
  return worst;
}

// Triangles are matched by their st (the writer may reorder triangles, as meshopt's vertex
// cache optimisation does, and rotate their corners, keeping the winding), then by position.
inline void expect_same_model(const md2::Model& a, const md2::Model& b, double half_steps, bool clips = true) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  if (clips) {
    const auto ca = md2::make_clips(a, md2::ClipMode::automatic), cb = md2::make_clips(b, md2::ClipMode::automatic);
    ASSERT_EQ(ca.size(), cb.size());
    for (std::size_t c = 0; c < ca.size(); ++c) {
      EXPECT_EQ(ca[c].first, cb[c].first) << ca[c].name;
      EXPECT_EQ(ca[c].last, cb[c].last) << ca[c].name;
    }
  }
  const std::vector<md2::Triangle> ta = drawn(a);
  ASSERT_EQ(ta.size(), b.tris.size());
  auto st_key = [](const md2::Model& m, const md2::Triangle& t) {
    std::array<int32_t, 6> k{};
    for (std::size_t c = 0; c < 3; ++c) k[2 * c] = m.st[t.st[c]].s, k[2 * c + 1] = m.st[t.st[c]].t;
    return k;
  };
  std::map<std::array<int32_t, 6>, std::vector<std::size_t>> by_st;
  for (std::size_t t = 0; t < ta.size(); ++t) by_st[st_key(a, ta[t])].push_back(t);
  std::vector<char> used(ta.size(), 0);
  double worst = 0;
  for (std::size_t t = 0; t < b.tris.size(); ++t) {
    std::size_t best = SIZE_MAX;
    double best_err = 1e300;
    for (std::size_t r = 0; r < 3; ++r) {  // meshopt's index codec may rotate a triangle's corners
      md2::Triangle tb;
      for (std::size_t c = 0; c < 3; ++c) tb.xyz[c] = b.tris[t].xyz[(c + r) % 3], tb.st[c] = b.tris[t].st[(c + r) % 3];
      const auto it = by_st.find(st_key(b, tb));
      if (it == by_st.end()) continue;
      for (const std::size_t cand : it->second) {
        if (used[cand]) continue;
        const double e = corner_error(a, ta[cand], b, tb, half_steps);
        if (e < best_err) best_err = e, best = cand;
      }
    }
    ASSERT_NE(best, SIZE_MAX) << "triangle " << t << " matches no unused original";
    used[best] = 1;
    worst = std::max(worst, best_err);
  }
  EXPECT_LE(worst, 1.0) << "the largest position error, in half steps of the original frames";
}

}  // namespace md2test
