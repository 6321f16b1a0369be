// The glTF writer's scene stage: each mesh's vertices in glTF axes, its triangles and vertex
// order, texcoords, per-frame normals and the quantisation grid, before anything is encoded.
#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "core/common/internal.hpp"  // core: xyz_normals
#include "gltf_internal.hpp"

namespace md2 {

namespace {

void decode_into(const Frame& f, FloatFrame& out) {
  out.name = f.name;
  out.positions.resize(f.verts.size());
  out.normals.resize(f.verts.size());
  const std::span<const glm::vec3> table = normal_table();  // normal(), without a call a vertex
  for (uint32_t i = 0; i < f.verts.size(); ++i) {
    out.positions[i] = position(f, i);
    const uint8_t n = f.verts[i].normal;
    out.normals[i] = n < table.size() ? table[n] : glm::vec3(0.0f);
  }
}

}  // namespace

FloatFrame decode_frame(const Frame& f) {
  FloatFrame out;
  decode_into(f, out);
  return out;
}

namespace gltf {

const FloatFrame& FrameSource::get(std::size_t i, FloatFrame& scratch) const {
  if (!is_packed_) return floats_[i];
  decode_into(packed_[i], scratch);  // the scratch's vectors are reused: no new pages a frame
  return scratch;
}

}  // namespace gltf

namespace gltf {

namespace {

// glTF faces are counter-clockwise: swap the last two corners of each MD2 triangle.
std::vector<uint32_t> counter_clockwise(const std::vector<uint32_t>& md2) {
  std::vector<uint32_t> idx(md2.size());
  for (std::size_t t = 0; t + 2 < md2.size(); t += 3) {
    idx[t] = md2[t];
    idx[t + 1] = md2[t + 2];
    idx[t + 2] = md2[t + 1];
  }
  return idx;
}

// Triangles in vertex-cache order; vertices in spatial order (of the base frame), which every
// stream (base and each target) follows. The targets are nearly all of the data, and
// neighbours in space move alike, so their deltas compress better in spatial order than in
// first-use order (faerie.md2: 6% smaller, Chicken.MD2 23%), at a small cost in the index
// stream. The expanded triangles are left as they were: only xyz and st follow the new order.
void optimise_order(Geometry& geo, const FloatFrame& base) {
  ExpandedMesh& e = geo.expanded;
  const uint32_t nv = geo.vertices();  // expand() makes no vertex that no triangle uses
  std::vector<uint32_t> opt(geo.indices.size()), remap(nv);
  meshopt_optimizeVertexCache(opt.data(), geo.indices.data(), geo.indices.size(), nv);
  std::vector<float> pos(3 * std::size_t{nv});
  for (uint32_t v = 0; v < nv; ++v) {
    const glm::vec3 p = base.positions[e.xyz[v]];
    pos[3 * v] = p.x, pos[3 * v + 1] = p.y, pos[3 * v + 2] = p.z;
  }
  meshopt_spatialSortRemap(remap.data(), pos.data(), nv, 3 * sizeof(float));
  std::vector<uint32_t> xyz(nv);
  std::vector<uint16_t> stv(nv);
  for (uint32_t v = 0; v < nv; ++v)
    if (remap[v] != ~0u) xyz[remap[v]] = e.xyz[v], stv[remap[v]] = e.st[v];
  e.xyz = std::move(xyz);
  e.st = std::move(stv);
  for (uint32_t& i : opt) i = remap[i];
  geo.indices = std::move(opt);
  // The MD2-winding triangles that the normal repair reads follow the new numbering too.
  for (uint32_t& i : e.indices) i = remap[i];
}

void texcoords(Geometry& geo, const Model& m, UvMode mode) {
  const uint32_t nv = geo.vertices();
  geo.uv.resize(2 * std::size_t{nv});
  const float off = mode == UvMode::engine ? 0.5f : 0.0f;
  for (uint32_t v = 0; v < nv; ++v) {
    const St& s = m.st[geo.expanded.st[v]];
    const float u = (static_cast<float>(s.s) + off) / static_cast<float>(m.skinwidth);
    const float t = (static_cast<float>(s.t) + off) / static_cast<float>(m.skinheight);
    geo.uv[2 * v] = u;
    geo.uv[2 * v + 1] = t;
    geo.uv_unit = geo.uv_unit && u >= 0.0f && u <= 1.0f && t >= 0.0f && t <= 1.0f;
  }
}

}  // namespace

Sources sources_of(const std::vector<uint32_t>& xyz) {
  Sources s;
  std::vector<uint32_t> entry(xyz.empty() ? 0 : *std::max_element(xyz.begin(), xyz.end()) + 1, UINT32_MAX);
  s.of.resize(xyz.size());
  for (uint32_t v = 0; v < xyz.size(); ++v) {
    uint32_t& e = entry[xyz[v]];
    if (e == UINT32_MAX) e = static_cast<uint32_t>(s.first.size()), s.first.push_back(v), s.copies.push_back(0);
    ++s.copies[e];
    s.of[v] = e;
  }
  return s;
}

Geometry build_geometry(const MeshInput& mesh, const GltfOptions& o, bool meshopt, uint32_t base) {
  Geometry geo;
  geo.expanded = expand(*mesh.model);
  geo.base = base;
  geo.indices = counter_clockwise(geo.expanded.indices);
  FloatFrame scratch;
  if (meshopt && !geo.indices.empty()) optimise_order(geo, mesh.frames.get(base, scratch));
  geo.sources = sources_of(geo.expanded.xyz);
  texcoords(geo, *mesh.model, o.uv);
  return geo;
}

// The finest MD2 step of any frame and axis, in glTF units (budgets are half steps in Quake
// units); 0 when there is none (no budgets, or every scale 0).
double finest_frame_step(std::span<const glm::vec3> budgets, float scale) {
  double finest = 0;
  for (const glm::vec3& h : budgets) {
    const glm::vec3 s = gltf_direction(h) * (2.0f * scale);
    for (int k = 0; k < 3; ++k)
      if (s[k] > 0 && (finest == 0 || s[k] < finest)) finest = s[k];
  }
  return finest;
}

// One uniform step for every frame, so that position deltas (at most the whole extent) fit
// int16 and base + delta is exactly the frame's own rounding.
Grid quantisation_grid(const MeshInput& mesh, const Geometry& geo, float scale) {
  // Each xyz vertex once, in the order of its first output vertex: the bounds output vertex by
  // output vertex would find (a copy repeats a value, which changes no minimum, -0 included).
  // A keyframe's positions are read from it as decoding computes them, not decoded whole.
  glm::vec3 lo(0.0f), hi(0.0f);
  bool first = true;
  const auto add = [&](glm::vec3 quake) {
    const glm::vec3 p = gltf_direction(quake) * scale;
    lo = first ? p : glm::min(lo, p);
    hi = first ? p : glm::max(hi, p);
    first = false;
  };
  const std::vector<uint32_t>& xyz = geo.expanded.xyz;
  FloatFrame scratch;
  for (std::size_t i = 0; i < mesh.frames.size(); ++i) {
    if (const Frame* k = mesh.frames.packed(i)) {
      for (const uint32_t v : geo.sources.first) add(position(*k, xyz[v]));
      continue;
    }
    const FloatFrame& f = mesh.frames.get(i, scratch);
    for (const uint32_t v : geo.sources.first) add(f.positions[xyz[v]]);
  }
  Grid grid;
  grid.centre = (lo + hi) * 0.5f;
  const double extent = std::max({double(hi.x) - lo.x, double(hi.y) - lo.y, double(hi.z) - lo.z});
  // The MD2 itself holds each frame to a lattice of step `scale`, so a uniform step a little
  // under the finest frame scale keeps every position within half of its own frame's step
  // (the error budget) while the deltas stay small integers, which compress far better than
  // a full int16 range would. int16 bounds the step from below: a model nearly flat on one
  // axis (a scale under extent / 32766) cannot meet that axis's budget, and -v says by how
  // much.
  grid.step = std::max(extent / 32766.0, finest_frame_step(mesh.budgets, scale) * 0.98);
  if (!(grid.step > 0)) grid.step = 1.0;
  return grid;
}

// The same per output vertex.
void frame_normals(const FloatFrame& f, const ExpandedMesh& e, uint32_t& repaired, std::vector<glm::vec3>& xyz,
                   std::vector<glm::vec3>& out) {
  xyz_normals(f, e, repaired, xyz);
  out.resize(e.xyz.size());
  for (std::size_t v = 0; v < e.xyz.size(); ++v) out[v] = xyz[e.xyz[v]];
}

}  // namespace gltf

}  // namespace md2
