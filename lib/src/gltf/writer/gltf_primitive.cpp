// The glTF writer's stream encoding for one mesh: its primitive's base attributes and its
// morph targets, as float, KHR_mesh_quantization integers (meshopt: the same, with the base
// normals octahedral-filtered) or KHR_draco_mesh_compression (draco.cpp encodes).
#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "core/common/internal.hpp"
#include "gltf/common/draco.hpp"
#include "gltf_encoder.hpp"

namespace md2::gltf {

namespace {

static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "vec3 arrays are read as packed floats");
std::span<const float> flatten(const std::vector<glm::vec3>& v) {
  return {reinterpret_cast<const float*>(v.data()), v.size() * 3};
}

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
  Accessor position = view_accessor(-1, 0, kFloat, false, TINYGLTF_TYPE_VEC3, enc.points);  // Draco's: no view
  position.minValues = {lo.x, lo.y, lo.z};
  position.maxValues = {hi.x, hi.y, hi.z};
  prim.attributes["POSITION"] = en.b.accessor(std::move(position));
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
