// Fitting an imported mesh to the engines' vertex and triangle limits: meshoptimizer's
// simplifier (as gltfpack uses it) with one index buffer for every frame, the error judged over
// the whole animation.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>

#include <glm/glm.hpp>
#include <meshoptimizer.h>

#include "core/common/internal.hpp"
#include "md2/gltf.hpp"

namespace md2 {
namespace {

std::vector<uint32_t> used_vertices(const std::vector<uint32_t>& indices, std::size_t count) {
  std::vector<bool> used(count, false);
  for (const uint32_t i : indices) used[i] = true;
  std::vector<uint32_t> out;
  for (uint32_t v = 0; v < count; ++v)
    if (used[v]) out.push_back(v);
  return out;
}

MeshCounts counts_of(const ImportedMesh& m, const std::vector<uint32_t>& indices) {
  MeshCounts c;
  c.tris = static_cast<uint32_t>(indices.size() / 3);
  const std::vector<uint32_t> xyz = detail::weld_positions(m, indices, c.xyz);  // as build_model welds
  std::map<std::tuple<uint32_t, float, float>, int> corners;
  for (const uint32_t v : used_vertices(indices, m.texcoords.size()))
    corners.emplace(std::tuple{xyz[v], m.texcoords[v].x, m.texcoords[v].y}, 0);
  c.corners = static_cast<uint32_t>(corners.size());
  return c;
}

bool within(const MeshCounts& c, const EngineLimits& l) {
  return c.tris <= l.max_tris && c.xyz <= l.max_xyz && c.corners <= l.max_corners;
}

// The closest point of triangle abc to p, as barycentric weights (Ericson, Real-Time Collision
// Detection 5.1.5).
glm::vec3 closest_barycentric(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const glm::vec3 bp = p - b;
  const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const float v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const glm::vec3 cp = p - c;
  const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const float w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const float w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const float denom = 1.0f / (va + vb + vc);
  const float v = vb * denom, w = vc * denom;
  return {1 - v - w, v, w};
}

glm::vec3 at(const FloatFrame& f, const uint32_t* tri, glm::vec3 w) {
  return f.positions[tri[0]] * w.x + f.positions[tri[1]] * w.y + f.positions[tri[2]] * w.z;
}

// The simplified triangles of one frame in a uniform grid of their bounding boxes, for the
// closest triangle to a point: cells are searched in growing shells until no nearer one can be.
class TriangleGrid {
 public:
  TriangleGrid(const FloatFrame& f, const std::vector<uint32_t>& tris) : f_(f), tris_(tris) {
    lo_ = glm::vec3(INFINITY), hi_ = glm::vec3(-INFINITY);
    for (const uint32_t i : tris) lo_ = glm::min(lo_, f.positions[i]), hi_ = glm::max(hi_, f.positions[i]);
    float extent = std::max({hi_.x - lo_.x, hi_.y - lo_.y, hi_.z - lo_.z, 1e-6f});
    if (!std::isfinite(extent)) extent = 1.0f, lo_ = glm::vec3(0.0f);
    n_ = std::clamp(static_cast<int>(std::cbrt(static_cast<double>(tris.size() / 3))), 1, 64);
    cell_ = extent / static_cast<float>(n_);
    cells_.resize(static_cast<std::size_t>(n_) * n_ * n_);
    for (std::size_t t = 0; t + 2 < tris.size(); t += 3) {
      glm::vec3 a = f.positions[tris[t]], b = a;
      for (int k = 1; k < 3; ++k) a = glm::min(a, f.positions[tris[t + k]]), b = glm::max(b, f.positions[tris[t + k]]);
      const glm::ivec3 ca = cell_of(a), cb = cell_of(b);
      for (int z = ca.z; z <= cb.z; ++z)
        for (int y = ca.y; y <= cb.y; ++y)
          for (int x = ca.x; x <= cb.x; ++x) cells_[index(x, y, z)].push_back(static_cast<uint32_t>(t));
    }
  }

  // The closest triangle (its first index's position in `tris`) and the barycentric weights.
  std::pair<std::size_t, glm::vec3> closest(glm::vec3 p) const {
    const glm::ivec3 c = cell_of(p);
    float best = INFINITY;
    std::pair<std::size_t, glm::vec3> out{0, {1, 0, 0}};
    for (int r = 0; r <= n_; ++r) {
      if (best < static_cast<float>(r - 1) * cell_) break;  // every cell left is farther
      for (int z = c.z - r; z <= c.z + r; ++z)
        for (int y = c.y - r; y <= c.y + r; ++y)
          for (int x = c.x - r; x <= c.x + r; ++x) {
            const bool shell = std::max({std::abs(x - c.x), std::abs(y - c.y), std::abs(z - c.z)}) == r;
            if (!shell || x < 0 || y < 0 || z < 0 || x >= n_ || y >= n_ || z >= n_) continue;
            for (const uint32_t t : cells_[index(x, y, z)]) {
              const uint32_t* tri = &tris_[t];
              const glm::vec3 w =
                  closest_barycentric(p, f_.positions[tri[0]], f_.positions[tri[1]], f_.positions[tri[2]]);
              const float d = glm::distance(p, at(f_, tri, w));
              if (d < best) best = d, out = {t, w};
            }
          }
    }
    return out;
  }

 private:
  glm::ivec3 cell_of(glm::vec3 p) const {
    glm::vec3 c = (p - lo_) / cell_;
    for (int k = 0; k < 3; ++k)  // a non-finite position (a hostile file's) is cell 0, never UB
      c[k] = std::isfinite(c[k]) ? std::clamp(c[k], 0.0f, static_cast<float>(n_ - 1)) : 0.0f;
    return glm::ivec3(c);
  }
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(y)) *
               static_cast<std::size_t>(n_) +
           static_cast<std::size_t>(x);
  }

  const FloatFrame& f_;
  const std::vector<uint32_t>& tris_;
  glm::vec3 lo_, hi_;
  int n_ = 1;
  float cell_ = 1;
  std::vector<std::vector<uint32_t>> cells_;
};

// The animation's error of a simplified index buffer: the largest distance, in any frame,
// between a vertex the simplification removed and the simplified surface in that same frame
// (each frame's own closest point: a collapse harmless at rest that folds an elbow mid-walk
// leaves the elbow's vertices far from the folded surface in that frame).
float animation_error(const ImportedMesh& m, const std::vector<uint32_t>& simplified) {
  const std::vector<uint32_t> before = used_vertices(m.indices, m.texcoords.size());
  std::vector<bool> kept(m.texcoords.size(), false);
  for (const uint32_t i : simplified) kept[i] = true;
  float worst = 0.0f;
  for (const FloatFrame& f : m.frames) {
    const TriangleGrid grid(f, simplified);
    for (const uint32_t v : before) {
      if (kept[v]) continue;
      const auto [t, w] = grid.closest(f.positions[v]);
      worst = std::max(worst, glm::distance(f.positions[v], at(f, &simplified[t], w)));
    }
  }
  return worst;
}

// The rest frame and the two frames farthest from it (the largest single vertex move).
std::vector<std::size_t> candidate_frames(const ImportedMesh& m) {
  std::vector<std::pair<float, std::size_t>> far;
  for (std::size_t f = 1; f < m.frames.size(); ++f) {
    float d = 0.0f;
    for (std::size_t v = 0; v < m.texcoords.size(); ++v)
      d = std::max(d, glm::distance(m.frames[f].positions[v], m.frames[0].positions[v]));
    far.push_back({d, f});
  }
  std::sort(far.begin(), far.end(), std::greater<>());
  std::vector<std::size_t> out = {0};
  for (std::size_t i = 0; i < far.size() && out.size() < 3; ++i) out.push_back(far[i].second);
  return out;
}

// The steps of fitting, each tried only when the one before cannot reach the limits: the
// simplifier with open borders locked (each part's outline kept), then with them free (the
// parts' outlines collapse too), then meshoptimizer's sloppy simplifier (a vertex grid: it
// reaches any count, but welds what it likes).
constexpr FitStepKind kSteps[] = {FitStepKind::borders_locked, FitStepKind::borders_free, FitStepKind::sloppy};

std::vector<uint32_t> simplify(const ImportedMesh& m, std::size_t frame, std::size_t target_tris, FitStepKind how) {
  std::vector<uint32_t> out(m.indices.size());
  const float* pos = &m.frames[frame].positions[0].x;
  const std::size_t n =
      how == FitStepKind::sloppy
          ? meshopt_simplifySloppy(out.data(), m.indices.data(), m.indices.size(), pos, m.texcoords.size(),
                                   sizeof(glm::vec3), 3 * target_tris, 1.0f, nullptr)
          : meshopt_simplify(out.data(), m.indices.data(), m.indices.size(), pos, m.texcoords.size(), sizeof(glm::vec3),
                             3 * target_tris, 1.0f,
                             how == FitStepKind::borders_locked ? meshopt_SimplifyLockBorder : 0u, nullptr);
  out.resize(n);
  return out;
}

// The simplification of `frame`'s positions that keeps the most triangles and fits: a binary
// search over the target count (the simplifier's result is near the target, not on it).
// `fewest` gets the smallest result it met that is not empty: how far the step gets.
std::vector<uint32_t> largest_fitting(const ImportedMesh& m, std::size_t frame, const EngineLimits& limits,
                                      uint32_t tris, FitStepKind how, MeshCounts& fewest) {
  std::vector<uint32_t> found;
  std::size_t lo = 1, hi = std::min<std::size_t>(tris, limits.max_tris);
  for (int step = 0; step < 24 && lo <= hi; ++step) {
    const std::size_t mid = lo + (hi - lo) / 2;
    std::vector<uint32_t> idx = simplify(m, frame, mid, how);
    const MeshCounts c = idx.empty() ? MeshCounts{} : counts_of(m, idx);
    if (!idx.empty() && (fewest.tris == 0 || c.tris < fewest.tris)) fewest = c;
    if (!idx.empty() && within(c, limits)) {
      found = std::move(idx);
      lo = mid + 1;
    } else {
      hi = mid - 1;
    }
  }
  return found;
}

// One step over the candidate frames: the fitting index buffer whose error over the animation
// is least, or, when none fits, how far the step gets.
FitStep try_step(const ImportedMesh& m, const EngineLimits& limits, uint32_t tris, FitStepKind how,
                 std::vector<uint32_t>& best) {
  FitStep step{how, false, INFINITY, {}};
  MeshCounts fewest;
  for (const std::size_t f : candidate_frames(m)) {
    std::vector<uint32_t> idx = largest_fitting(m, f, limits, tris, how, fewest);
    if (idx.empty()) continue;
    const float e = animation_error(m, idx);
    if (!step.fitted || e < step.max_error) step.max_error = e, step.fitted = true, best = std::move(idx);
  }
  step.counts = step.fitted ? counts_of(m, best) : fewest;
  if (!step.fitted) step.max_error = 0.0f;
  return step;
}

// Drops the vertices no triangle uses (texcoords, every frame's positions and normals).
void compact(ImportedMesh& m) {
  const std::vector<uint32_t> used = used_vertices(m.indices, m.texcoords.size());
  std::vector<uint32_t> remap(m.texcoords.size(), 0);
  for (uint32_t i = 0; i < used.size(); ++i) remap[used[i]] = i;
  for (uint32_t& i : m.indices) i = remap[i];
  const auto pick = [&](auto& v) {
    if (v.empty()) return;
    std::remove_reference_t<decltype(v)> out;
    out.reserve(used.size());
    for (const uint32_t u : used) out.push_back(v[u]);
    v = std::move(out);
  };
  pick(m.texcoords);
  for (FloatFrame& f : m.frames) pick(f.positions), pick(f.normals);
}

// One vertex per distinct (welded position, texcoord), the corners build_model lays out: a
// flat-shaded export splits every corner by its normal, and the simplifier locks a vertex with
// more than two such copies, so it would stop long before the target. Each representative's
// normals become the sum of its copies' (build_model sums them per MD2 vertex anyway). The
// copies are then dropped (compact): meshoptimizer counts every vertex at a position, used or
// not, as one of its copies.
void weld_corners(ImportedMesh& m) {
  uint32_t count = 0;
  const std::vector<uint32_t> xyz = detail::weld_positions(m, m.indices, count);
  const std::vector<uint32_t> used = used_vertices(m.indices, m.texcoords.size());
  std::map<std::tuple<uint32_t, float, float>, uint32_t> first;
  std::vector<uint32_t> to(m.texcoords.size(), 0);
  for (const uint32_t v : used)
    to[v] = first.emplace(std::tuple{xyz[v], m.texcoords[v].x, m.texcoords[v].y}, v).first->second;
  for (uint32_t& i : m.indices) i = to[i];
  for (FloatFrame& f : m.frames) {
    if (f.normals.size() != m.texcoords.size()) continue;
    std::vector<glm::vec3> sum(f.normals.size(), glm::vec3(0.0f));
    for (const uint32_t v : used) sum[to[v]] += f.normals[v];
    for (const uint32_t v : used)
      if (to[v] == v) f.normals[v] = sum[v];
  }
}

float size_of(const ImportedMesh& m) {
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const FloatFrame& f : m.frames)
    for (const glm::vec3& p : f.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  return lo.x <= hi.x ? glm::distance(lo, hi) : 0.0f;
}

}  // namespace

MeshCounts mesh_counts(const ImportedMesh& mesh) { return counts_of(mesh, mesh.indices); }

std::string_view to_string(FitStepKind k) {
  switch (k) {
    case FitStepKind::borders_locked:
      return "borders locked";
    case FitStepKind::borders_free:
      return "borders free";
    case FitStepKind::sloppy:
      return "sloppy";
  }
  return "?";
}

MeshFit fit_mesh(ImportedMesh& mesh, const EngineLimits& limits, bool& fits) {
  MeshFit fit;
  fit.before = fit.after = mesh_counts(mesh);
  fit.model_size = size_of(mesh);
  fits = within(fit.before, limits);
  if (fits || mesh.frames.empty() || mesh.indices.empty()) return fit;
  weld_corners(mesh);
  compact(mesh);  // the simplifier locks a position that unused copies share too
  std::vector<uint32_t> best;
  for (const FitStepKind how : kSteps) {
    fit.steps.push_back(try_step(mesh, limits, fit.before.tris, how, best));
    if (fit.steps.back().fitted) break;
  }
  if (!fit.steps.back().fitted) return fit;
  fit.max_error = fit.steps.back().max_error;
  mesh.indices = std::move(best);
  compact(mesh);
  fit.after = mesh_counts(mesh);
  fit.changed = fits = true;
  return fit;
}

}  // namespace md2
