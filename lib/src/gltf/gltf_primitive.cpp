// The glTF writer's stream encoding for one mesh: its primitive's base attributes and its
// morph targets, as float, KHR_mesh_quantization integers (meshopt: the same, with the base
// normals octahedral-filtered) or KHR_draco_mesh_compression (draco.cpp encodes).
#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <map>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "gltf_internal.hpp"
#include "draco.hpp"
#include "internal.hpp"

namespace md2::gltf {

namespace {

static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "vec3 arrays are read as packed floats");
std::span<const float> flatten(const std::vector<glm::vec3>& v) {
  return {reinterpret_cast<const float*>(v.data()), v.size() * 3};
}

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
  void measure(FrameError& e, const FloatFrame& frame, uint32_t v, const std::array<int32_t, 3>& q) const {
    const glm::vec3 exact = pos(frame, v);
    for (int k = 0; k < 3; ++k) {
      const double decoded = static_cast<double>(grid.centre[k]) + grid.step * q[static_cast<std::size_t>(k)];
      const double d = std::fabs(decoded - exact[k]);
      e.worst[k] = std::max(e.worst[k], d);
      if (e.budget[k] > 0 && d > e.cut[k]) e.over += d / o.scale > e.budget[k];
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

void base_float(Encoder& en, const Base& base, tinygltf::Primitive& prim) {
  prim.attributes["POSITION"] =
      en.b.floats(flatten(base.pos), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
  prim.attributes["NORMAL"] =
      en.b.floats(flatten(base.nrm), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  prim.attributes["TEXCOORD_0"] =
      en.b.floats(std::span<const float>(en.geo.uv), TINYGLTF_TYPE_VEC2, 2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
}

// TEXCOORD_1 (a VAT's texel centres), float in every encoding: one per MD2 vertex, so an
// output vertex takes its xyz index's.
void second_texcoords(Encoder& en, tinygltf::Primitive& prim) {
  std::vector<float> uv(2 * std::size_t{en.nv});
  for (uint32_t v = 0; v < en.nv; ++v) {
    const glm::vec2 t = en.mesh.texcoord1[en.geo.expanded.xyz[v]];
    uv[2 * v] = t.x, uv[2 * v + 1] = t.y;
  }
  prim.attributes["TEXCOORD_1"] = en.b.floats(uv, TINYGLTF_TYPE_VEC2, 2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
}

// Octahedral filter: the view holds the encoded normals, and the deltas are taken from what a
// decoder gets back, so base + delta stays exact.
int octahedral_normals(Encoder& en, Base& base) {
  std::vector<float> f4(4 * std::size_t{en.nv}, 0.0f);
  for (uint32_t v = 0; v < en.nv; ++v) {
    const glm::vec3 n = detail::normalize_or(base.nrm[v], glm::vec3(0, 0, 1));
    f4[4 * v] = n.x, f4[4 * v + 1] = n.y, f4[4 * v + 2] = n.z;
  }
  std::vector<I8x4> encoded(en.nv);
  meshopt_encodeFilterOct(encoded.data(), en.nv, 4, 8, f4.data());
  base.qnrm = encoded;
  meshopt_decodeFilterOct(base.qnrm.data(), en.nv, 4);
  return en.b.ints(encoded, TINYGLTF_COMPONENT_TYPE_BYTE, true, TINYGLTF_TYPE_VEC3, 3, false, "OCTAHEDRAL");
}

int quantised_texcoords(Encoder& en) {
  const std::vector<float>& uv = en.geo.uv;
  if (!en.geo.uv_unit) {
    en.st.float_texcoords = true;
    return en.b.floats(std::span<const float>(uv), TINYGLTF_TYPE_VEC2, 2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  }
  std::vector<std::array<uint16_t, 2>> quv(en.nv);
  for (uint32_t v = 0; v < en.nv; ++v)
    quv[v] = {static_cast<uint16_t>(std::lround(uv[2 * v] * 65535.0)),
              static_cast<uint16_t>(std::lround(uv[2 * v + 1] * 65535.0))};
  return en.b.ints(quv, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, true, TINYGLTF_TYPE_VEC2, 2, false);
}

void base_quantised(Encoder& en, Base& base, tinygltf::Primitive& prim) {
  const uint32_t bf = en.geo.base;
  FloatFrame scratch;
  const FloatFrame& frame = en.mesh.frames.get(bf, scratch);
  base.qpos.resize(en.nv);
  FrameError error = en.frame_error(bf);
  for (uint32_t v = 0; v < en.nv; ++v) {
    base.qpos[v] = en.quantise(frame, v);
    en.measure(error, frame, v, {base.qpos[v][0], base.qpos[v][1], base.qpos[v][2]});
  }
  en.finish(error);
  prim.attributes["POSITION"] = en.b.ints(base.qpos, TINYGLTF_COMPONENT_TYPE_SHORT, false, TINYGLTF_TYPE_VEC3, 3, true);
  base.qnrm.resize(en.nv);
  if (en.o.compression == GltfCompression::meshopt) {
    prim.attributes["NORMAL"] = octahedral_normals(en, base);
  } else {
    for (uint32_t v = 0; v < en.nv; ++v)
      base.qnrm[v] = {to_i8(base.nrm[v].x * 127.0), to_i8(base.nrm[v].y * 127.0), to_i8(base.nrm[v].z * 127.0), 0};
    prim.attributes["NORMAL"] = en.b.ints(base.qnrm, TINYGLTF_COMPONENT_TYPE_BYTE, true, TINYGLTF_TYPE_VEC3, 3, false);
  }
  prim.attributes["TEXCOORD_0"] = quantised_texcoords(en);
}

// Enough bits that Draco's grid over the largest extent is finer than the frame's own step
// (the error budget is half of it), plus one for margin.
int draco_position_bits(double extent, double finest) {
  return finest > 0 && extent > 0 ? std::clamp(static_cast<int>(std::ceil(std::log2(extent / finest + 1.0))) + 1, 8, 16)
                                  : 14;
}

// The primitive as KHR_draco_mesh_compression; false when Draco refuses the mesh.
bool base_draco(Encoder& en, const Base& base, tinygltf::Primitive& prim) {
  detail::DracoMesh dm;
  const std::span<const float> p = flatten(base.pos), n = flatten(base.nrm);
  dm.positions.assign(p.begin(), p.end());
  dm.normals.assign(n.begin(), n.end());
  dm.uvs = en.geo.uv;
  dm.indices = en.geo.indices;
  glm::vec3 lo(0.0f), hi(0.0f);
  for (uint32_t v = 0; v < en.nv; ++v)
    lo = v ? glm::min(lo, base.pos[v]) : base.pos[v], hi = v ? glm::max(hi, base.pos[v]) : base.pos[v];
  const double extent = std::max({double(hi.x) - lo.x, double(hi.y) - lo.y, double(hi.z) - lo.z});
  const double finest = finest_frame_step(en.mesh.budgets, en.o.scale);
  dm.position_bits = draco_position_bits(extent, finest);
  const detail::DracoEncoded enc = detail::draco_encode(dm);
  if (!enc.error.empty()) return false;
  tinygltf::Model& g = en.b.model();
  prim.attributes["POSITION"] = en.b.bare_accessor(TINYGLTF_TYPE_VEC3, kFloat, enc.points);
  g.accessors.back().minValues = {lo.x, lo.y, lo.z};
  g.accessors.back().maxValues = {hi.x, hi.y, hi.z};
  prim.attributes["NORMAL"] = en.b.bare_accessor(TINYGLTF_TYPE_VEC3, kFloat, enc.points);
  prim.attributes["TEXCOORD_0"] = en.b.bare_accessor(TINYGLTF_TYPE_VEC2, kFloat, enc.points);
  prim.indices = en.b.bare_accessor(
      TINYGLTF_TYPE_SCALAR,
      enc.points <= 65535 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
      enc.faces * 3);
  const int view = en.b.view(enc.bytes.data(), enc.bytes.size(), 0, 0, ViewKind::other);
  prim.extensions["KHR_draco_mesh_compression"] =
      object({{"bufferView", tinygltf::Value(view)},
              {"attributes", object({{"POSITION", tinygltf::Value(enc.position_id)},
                                     {"NORMAL", tinygltf::Value(enc.normal_id)},
                                     {"TEXCOORD_0", tinygltf::Value(enc.uv_id)}})}});
  en.st.uncompressed_bytes += std::size_t{en.nv} * 32 + en.geo.indices.size() * (en.nv <= 65535 ? 2 : 4);
  const double half_step = extent / ((1 << dm.position_bits) - 1) / 2;  // Draco's grid: half a step at most
  en.st.max_error = std::max(en.st.max_error, half_step / en.o.scale);
  if (finest > 0) en.st.max_error_ratio = std::max(en.st.max_error_ratio, half_step / (finest / 2));
  return true;
}

// The morph targets' data as encoded, before it is written: quantised deltas go into one view
// per attribute for all targets (not two per target): a fraction of the JSON, and one long
// stream per attribute for the codec.
struct Targets {
  std::vector<I16x4> qpos;
  std::vector<I8x4> qnrm;
};

// What one target is computed in, reused from frame to frame: no allocation per frame.
struct TargetScratch {
  FloatFrame frame;
  std::vector<glm::vec3> xyz_normals, normals;
  std::vector<float> deltas;
};

// Frame f's quantised deltas from the base, appended to `t` (written in place) unless all zero.
bool quantised_target(Encoder& en, const Base& base, const FloatFrame& frame, uint32_t f,
                      const std::vector<glm::vec3>& nrm, Targets& t) {
  const std::size_t at = t.qpos.size();
  const bool normals = en.o.target_normals;
  t.qpos.resize(at + en.nv);
  if (normals) t.qnrm.resize(at + en.nv);
  I16x4* qd = t.qpos.data() + at;
  I8x4* qn = normals ? t.qnrm.data() + at : nullptr;
  bool nonzero = false;
  FrameError error = en.frame_error(f);
  for (uint32_t v = 0; v < en.nv; ++v) {
    const I16x4 q = en.quantise(frame, v);
    for (int k = 0; k < 3; ++k) qd[v][k] = to_i16(double(q[k]) - base.qpos[v][k]);
    en.measure(error, frame, v, {base.qpos[v][0] + qd[v][0], base.qpos[v][1] + qd[v][1], base.qpos[v][2] + qd[v][2]});
    nonzero |= qd[v][0] || qd[v][1] || qd[v][2];
    if (!normals) continue;
    for (int k = 0; k < 3; ++k) qn[v][k] = to_i8(nrm[v][k] * 127.0 - base.qnrm[v][k], &en.st.normal_components_clamped);
    nonzero |= qn[v][0] || qn[v][1] || qn[v][2];
  }
  en.finish(error);  // a frame equal to the base is measured too
  if (nonzero) return true;
  t.qpos.resize(at);
  if (normals) t.qnrm.resize(at);
  return false;
}

// Frame f's position deltas from the base into `out`, then (with target normals) its normal
// deltas: 3 floats a vertex each. Whether any is non-zero.
bool write_deltas(Encoder& en, const Base& base, const FloatFrame& frame, const std::vector<glm::vec3>& nrm,
                  std::byte* out) {
  std::byte* normals = out + 3 * sizeof(float) * std::size_t{en.nv};
  bool nonzero = false;
  for (uint32_t v = 0; v < en.nv; ++v) {
    const glm::vec3 dp = en.pos(frame, v) - base.pos[v];
    std::memcpy(out + sizeof dp * v, &dp, sizeof dp);
    nonzero |= dp != glm::vec3(0.0f);
    if (!en.o.target_normals) continue;
    const glm::vec3 dn = nrm[v] - base.nrm[v];
    std::memcpy(normals + sizeof dn * v, &dn, sizeof dn);
    nonzero |= dn != glm::vec3(0.0f);
  }
  return nonzero;
}

// Frame f's float deltas from the base as the target's own accessors, unless all zero. Written
// straight into the buffer; with meshopt (a VAT's targets) through a vector, view by view.
bool float_target(Encoder& en, const Base& base, const FloatFrame& frame, const std::vector<glm::vec3>& nrm,
                  std::map<std::string, int>& target, TargetScratch& s) {
  const bool normals = en.o.target_normals;
  const std::size_t n = 3 * std::size_t{en.nv};
  if (en.b.in_place()) {
    if (!write_deltas(en, base, frame, nrm, en.b.open(normals ? 2 * n : n))) {
      en.b.drop();
      return false;
    }
    target["POSITION"] = en.b.close(0, n, TINYGLTF_TYPE_VEC3, 3, true);
    if (normals) target["NORMAL"] = en.b.close(n, n, TINYGLTF_TYPE_VEC3, 3, false);
    return true;
  }
  s.deltas.resize(normals ? 2 * n : n);
  if (!write_deltas(en, base, frame, nrm, reinterpret_cast<std::byte*>(s.deltas.data()))) return false;
  const std::span<const float> d(s.deltas);
  target["POSITION"] = en.b.floats(d.first(n), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
  if (normals) target["NORMAL"] = en.b.floats(d.subspan(n), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  return true;
}

void quantised_target_accessors(Encoder& en, const Targets& t, tinygltf::Primitive& prim) {
  const std::size_t count = prim.targets.size();
  if (count == 0) return;
  const bool normals = en.o.target_normals;
  const int pos_view = en.b.int_view(t.qpos, 3), nrm_view = normals ? en.b.int_view(t.qnrm, 3) : -1;
  for (std::size_t k = 0; k < count; ++k) {
    prim.targets[k]["POSITION"] = en.b.int_accessor(pos_view, t.qpos, k * en.nv, en.nv, TINYGLTF_COMPONENT_TYPE_SHORT,
                                                    false, TINYGLTF_TYPE_VEC3, 3, true);
    if (normals)
      prim.targets[k]["NORMAL"] = en.b.int_accessor(nrm_view, t.qnrm, k * en.nv, en.nv, TINYGLTF_COMPONENT_TYPE_BYTE,
                                                    true, TINYGLTF_TYPE_VEC3, 3, false);
  }
}

// One morph target per frame other than the base, unless it equals the base exactly.
void morph_targets(Encoder& en, const Base& base, EncodedMesh& out) {
  const FrameSource& frames = en.mesh.frames;
  out.target_of_frame.assign(frames.size(), -1);
  TargetScratch scratch;
  Targets quantised;
  if (out.quantised) {  // every target's deltas, one after another: grown once, not copied as it grows
    reserve_prefaulted(quantised.qpos, std::size_t{en.nv} * frames.size());
    if (en.o.target_normals) reserve_prefaulted(quantised.qnrm, std::size_t{en.nv} * frames.size());
  }
  for (uint32_t f = 0; f < frames.size(); ++f) {
    if (f == en.geo.base) continue;
    const FloatFrame& frame = frames.get(f, scratch.frame);
    frame_normals(frame, en.geo.expanded, en.st.normals_repaired, scratch.xyz_normals, scratch.normals);
    const std::vector<glm::vec3>& nrm = scratch.normals;
    std::map<std::string, int> target;
    if (!(out.quantised ? quantised_target(en, base, frame, f, nrm, quantised)
                        : float_target(en, base, frame, nrm, target, scratch))) {
      ++en.st.zero_targets_dropped;  // this frame shows as all weights zero
      continue;
    }
    out.target_of_frame[f] = static_cast<int>(out.prim.targets.size());
    out.prim.targets.push_back(std::move(target));
    out.target_names.emplace_back(frames.name(f).empty() ? "frame" + std::to_string(f) : frames.name(f));
  }
  if (out.quantised) quantised_target_accessors(en, quantised, out.prim);
  en.st.targets += static_cast<uint32_t>(out.prim.targets.size());
}

}  // namespace

EncodedMesh encode_mesh(Builder& b, const MeshInput& mesh, const Geometry& geo, const GltfOptions& o, GltfStats& st) {
  EncodedMesh out;
  // Draco cannot hold morph targets (its extension covers the base primitive only), so it is
  // used for a single frame and skipped, with a flag for the caller to report, otherwise.
  const bool vat = mesh.texcoord1.size() == mesh.model->num_xyz && mesh.model->num_xyz > 0;
  out.draco = o.compression == GltfCompression::draco && mesh.frames.size() == 1 && !vat;
  st.draco_skipped |= o.compression == GltfCompression::draco && !out.draco;
  out.quantised = (o.quantize || o.compression == GltfCompression::meshopt) && !out.draco && !vat;
  Encoder en{b, mesh, geo, o, st, out.quantised ? quantisation_grid(mesh, geo, o.scale) : Grid{}, geo.vertices()};
  out.grid = en.grid;
  st.vertices_in += mesh.model->num_xyz;
  st.degenerate_dropped += geo.expanded.degenerate_dropped;
  st.vertices_out += en.nv;
  st.triangles += static_cast<uint32_t>(geo.indices.size() / 3);

  out.prim.mode = TINYGLTF_MODE_TRIANGLES;
  Base base;
  base.pos.resize(en.nv);
  FloatFrame scratch;
  const FloatFrame& base_frame = mesh.frames.get(geo.base, scratch);
  for (uint32_t v = 0; v < en.nv; ++v) base.pos[v] = en.pos(base_frame, v);
  std::vector<glm::vec3> xyz_normals;
  frame_normals(base_frame, geo.expanded, st.normals_repaired, xyz_normals, base.nrm);
  if (out.quantised) {
    base_quantised(en, base, out.prim);
  } else if (out.draco && !base_draco(en, base, out.prim)) {
    out.draco = false;
    st.draco_skipped = true;  // Draco refused the mesh: written uncompressed
  }
  if (!out.quantised && !out.draco) base_float(en, base, out.prim);
  if (vat) second_texcoords(en, out.prim);
  if (out.prim.indices < 0) out.prim.indices = b.indices(geo.indices, en.nv);
  morph_targets(en, base, out);
  return out;
}

}  // namespace md2::gltf
