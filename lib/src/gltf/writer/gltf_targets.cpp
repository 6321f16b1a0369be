// The glTF writer's morph targets: one per frame other than the base (unless it equals the
// base), as float deltas written straight into the buffer, or as quantised deltas in one view
// per attribute for all targets (KHR_mesh_quantization; with meshopt, compressed).
//
// Every frame's deltas are written into a slot of their own first (slot s: the s-th frame
// other than the base), so that contiguous runs of frames can be encoded on the scene's helper
// threads (gltf.cpp starts them for quantised or compressed output of some size, with
// o.threads > 1). Slots of frames equal to the base are closed up afterwards, in order,
// and the runs' stats merged (sums and maxima): the output is the same bytes on any number of
// threads.
#include <algorithm>
#include <cstring>
#include <map>

#include "core/common/internal.hpp"  // core: xyz_normals
#include "gltf/common/parallel.hpp"
#include "gltf_targets.hpp"

namespace md2::gltf {

namespace {

// Where the frames' deltas go: `first` holds float positions then normals (3 floats a vertex
// each), or quantised positions (I16x4); `second` quantised normals (I8x4). Slot s of a stream
// starts s * its per-slot bytes in.
struct Slots {
  std::byte* first = nullptr;
  std::byte* second = nullptr;
  std::size_t first_bytes = 0, second_bytes = 0;  // per slot
  Bounds3* bounds = nullptr;                      // float: each slot's position bounds, found as they are written
};

// Frame f's quantised deltas, per xyz vertex (source_deltas), copied to every output vertex.
bool quantised_deltas(const Encoder& en, const Base& base, const FloatFrame& frame, uint32_t f, const Sources& src,
                      RunScratch& s, I16x4* qd, I8x4* qn) {
  const bool nonzero = source_deltas(en, base, frame, f, src, qn != nullptr, s);
  for (uint32_t v = 0; v < en.nv; ++v) qd[v] = s.qd[src.of[v]];
  if (qn)
    for (uint32_t v = 0; v < en.nv; ++v) qn[v] = s.qn[src.of[v]];
  return nonzero;
}

// Frame f's float position deltas from the base into `out`, then (with target normals) its
// normal deltas: 3 floats a vertex each. Whether any is non-zero.
// Their bounds into `bounds`, compared in vertex order as Builder's bounds pass would.
bool float_deltas(const Encoder& en, const Base& base, const FloatFrame& frame, const std::vector<glm::vec3>& nrm,
                  std::byte* out, Bounds3& bounds) {
  std::byte* normals = out + 3 * sizeof(float) * std::size_t{en.nv};
  bool nonzero = false;
  for (uint32_t v = 0; v < en.nv; ++v) {
    const glm::vec3 dp = en.pos(frame, v) - base.pos[v];
    std::memcpy(out + sizeof dp * v, &dp, sizeof dp);
    nonzero |= dp != glm::vec3(0.0f);
    for (int c = 0; c < 3; ++c) {
      const auto k = static_cast<std::size_t>(c);
      bounds.lo[k] = v == 0 || dp[c] < bounds.lo[k] ? dp[c] : bounds.lo[k];
      bounds.hi[k] = v == 0 || dp[c] > bounds.hi[k] ? dp[c] : bounds.hi[k];
    }
    if (!en.o.target_normals) continue;
    const glm::vec3 dn = nrm[v] - base.nrm[v];
    std::memcpy(normals + sizeof dn * v, &dn, sizeof dn);
    nonzero |= dn != glm::vec3(0.0f);
  }
  return nonzero;
}

// One thread's run of frames [first, last): its own stats (an Encoder over them) and, per
// frame other than the base, whether it was kept.
struct Run {
  uint32_t first = 0, last = 0;
  GltfStats st;
  std::vector<uint8_t> kept;
};

// `src`: quantised only.
void encode_run(const Encoder& shared, const Base& base, const Sources* src, const Slots& slots, Run& run) {
  const Encoder en{shared.b, shared.mesh, shared.geo, shared.o, run.st, shared.grid, shared.nv};
  const uint32_t b = en.geo.base;
  RunScratch s;
  for (uint32_t f = run.first; f < run.last; ++f) {
    if (f == b) continue;
    const std::size_t slot = f - (f > b ? 1 : 0);
    const FloatFrame& frame = en.mesh.frames.get(f, s.frame);
    std::byte* out = slots.first + slot * slots.first_bytes;
    bool kept;
    if (src) {
      xyz_normals(frame, en.geo.expanded, run.st.normals_repaired, s.xyz_normals);
      I8x4* qn = slots.second ? reinterpret_cast<I8x4*>(slots.second + slot * slots.second_bytes) : nullptr;
      kept = quantised_deltas(en, base, frame, f, *src, s, reinterpret_cast<I16x4*>(out), qn);
    } else {
      frame_normals(frame, en.geo.expanded, run.st.normals_repaired, s.xyz_normals, s.normals);
      kept = float_deltas(en, base, frame, s.normals, out, slots.bounds[slot]);
    }
    run.kept.push_back(kept ? 1 : 0);
  }
}

// Runs of frames per thread: enough that a helper that starts late still finds some left.
constexpr uint32_t kRunsPerThread = 8;

// Every frame's slot filled, run by run on this thread and the helpers; per slot, kept.
std::vector<uint8_t> fill_slots(Encoder& en, const Base& base, const Sources* src, const Slots& slots) {
  const auto frames = static_cast<uint32_t>(en.mesh.frames.size());
  Helpers& helpers = en.b.helpers();
  const std::size_t n = helpers.any() ? std::min<std::size_t>(frames, kRunsPerThread * (helpers.size() + 1)) : 1;
  std::vector<Run> runs(n);
  for (std::size_t r = 0; r < n; ++r)
    runs[r].first = static_cast<uint32_t>(frames * r / n), runs[r].last = static_cast<uint32_t>(frames * (r + 1) / n);
  helpers.for_each(n, [&](std::size_t r) { encode_run(en, base, src, slots, runs[r]); });
  std::vector<uint8_t> kept;
  for (const Run& r : runs) {  // in order, for the kept flags
    merge_run_stats(en.st, r.st);
    kept.insert(kept.end(), r.kept.begin(), r.kept.end());
  }
  return kept;
}

// The kept slots moved down over the dropped ones, in order: how many there are.
std::size_t close_up(const Slots& slots, const std::vector<uint8_t>& kept) {
  std::size_t to = 0;
  for (std::size_t s = 0; s < kept.size(); ++s) {
    if (!kept[s]) continue;
    if (to != s) {
      std::memmove(slots.first + to * slots.first_bytes, slots.first + s * slots.first_bytes, slots.first_bytes);
      if (slots.bounds) slots.bounds[to] = slots.bounds[s];
      if (slots.second)
        std::memmove(slots.second + to * slots.second_bytes, slots.second + s * slots.second_bytes, slots.second_bytes);
    }
    ++to;
  }
  return to;
}

// Float targets: their accessors over the kept slots, in the buffer already (in place) or
// copied from `area` view by view (meshopt: a VAT's targets).
void float_accessors(Encoder& en, std::size_t kept, const std::vector<float>& area, const std::vector<Bounds3>& bounds,
                     std::vector<Target>& targets) {
  const bool normals = en.o.target_normals;
  const std::size_t n = 3 * std::size_t{en.nv}, per = normals ? 2 * n : n;
  for (std::size_t k = 0; k < kept; ++k) {
    Target& t = targets.emplace_back();
    if (en.b.in_place()) {
      t["POSITION"] = en.b.close(k * per, n, TINYGLTF_TYPE_VEC3, 3, true, &bounds[k]);
      if (normals) t["NORMAL"] = en.b.close(k * per + n, n, TINYGLTF_TYPE_VEC3, 3, false);
      continue;
    }
    const std::span<const float> d = std::span(area).subspan(k * per, per);
    t["POSITION"] = en.b.floats(d.first(n), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
    if (normals) t["NORMAL"] = en.b.floats(d.subspan(n), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  }
}

// Float targets: every slot written, then the kept ones closed up and given accessors.
std::vector<uint8_t> float_targets(Encoder& en, const Base& base, std::size_t count, std::vector<Target>& targets) {
  const std::size_t n = 3 * std::size_t{en.nv}, per = en.o.target_normals ? 2 * n : n;
  std::vector<float> area;  // meshopt only: the buffer takes views encoded
  std::byte* at = nullptr;
  if (en.b.in_place()) {
    at = en.b.open(count * per);
  } else {
    area.resize(count * per);
    at = reinterpret_cast<std::byte*>(area.data());
  }
  std::vector<Bounds3> bounds(count);
  const Slots slots{at, nullptr, per * sizeof(float), 0, bounds.data()};
  std::vector<uint8_t> kept = fill_slots(en, base, nullptr, slots);
  const std::size_t k = close_up(slots, kept);
  if (en.b.in_place()) en.b.shrink_open(k * per);
  float_accessors(en, k, area, bounds, targets);
  return kept;
}

// Quantised targets: one view per attribute over every kept target (the two compressed side
// by side with threads), an accessor per target into each.
// Compressed, they are computed and encoded range by range (chunked_targets) unless a frame
// equals the base.
std::vector<uint8_t> quantised_targets(Encoder& en, const Base& base, std::size_t count, std::vector<Target>& targets) {
  if (std::vector<uint8_t> kept; !en.b.in_place() && chunked_targets(en, base, count, targets, kept)) return kept;
  const bool normals = en.o.target_normals;
  // The largest vectors of a convert: faulted in at once, and not zeroed (every slot is
  // written whole before it is read).
  std::vector<I16x4, UninitAllocator<I16x4>> qpos;
  std::vector<I8x4, UninitAllocator<I8x4>> qnrm;
  reserve_prefaulted(qpos, en.nv * count);
  qpos.resize(en.nv * count);
  if (normals) reserve_prefaulted(qnrm, en.nv * count), qnrm.resize(en.nv * count);
  const Slots slots{reinterpret_cast<std::byte*>(qpos.data()),
                    normals ? reinterpret_cast<std::byte*>(qnrm.data()) : nullptr, en.nv * sizeof(I16x4),
                    en.nv * sizeof(I8x4)};
  std::vector<uint8_t> kept = fill_slots(en, base, &en.geo.sources, slots);
  const std::size_t k = close_up(slots, kept);
  if (k == 0) return kept;
  qpos.resize(en.nv * k);
  if (normals) qnrm.resize(en.nv * k);
  const std::array<VertexData, 2> data{{{qpos.data(), qpos.size() * sizeof(I16x4), sizeof(I16x4), 6, nullptr},
                                        {qnrm.data(), qnrm.size() * sizeof(I8x4), sizeof(I8x4), 3, nullptr}}};
  const std::vector<int> views = en.b.vertex_views(std::span(data).first(normals ? 2 : 1));
  for (std::size_t t = 0; t < k; ++t) {
    Target& target = targets.emplace_back();
    target["POSITION"] = en.b.int_accessor(views[0], qpos, t * en.nv, en.nv, TINYGLTF_COMPONENT_TYPE_SHORT, false,
                                           TINYGLTF_TYPE_VEC3, 3, true);
    if (normals)
      target["NORMAL"] = en.b.int_accessor(views[1], qnrm, t * en.nv, en.nv, TINYGLTF_COMPONENT_TYPE_BYTE, true,
                                           TINYGLTF_TYPE_VEC3, 3, false);
  }
  return kept;
}

}  // namespace

void morph_targets(Encoder& en, const Base& base, EncodedMesh& out) {
  const FrameSource& frames = en.mesh.frames;
  out.target_of_frame.assign(frames.size(), -1);
  const std::size_t count = frames.size() - 1;  // a slot per frame but the base
  if (count == 0) return;
  std::vector<Target> targets;
  const std::vector<uint8_t> kept =
      out.quantised ? quantised_targets(en, base, count, targets) : float_targets(en, base, count, targets);
  for (uint32_t f = 0, s = 0; f < frames.size(); ++f) {
    if (f == en.geo.base) continue;
    if (!kept[s++]) {
      ++en.st.zero_targets_dropped;  // this frame shows as all weights zero
      continue;
    }
    out.target_of_frame[f] = static_cast<int>(out.prim.targets.size());
    out.prim.targets.push_back(std::move(targets[out.prim.targets.size()]));
    out.target_names.emplace_back(frames.name(f).empty() ? "frame" + std::to_string(f) : frames.name(f));
  }
  en.st.targets += static_cast<uint32_t>(out.prim.targets.size());
}

}  // namespace md2::gltf
