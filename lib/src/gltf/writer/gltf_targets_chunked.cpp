// The morph targets of compressed output (--compress meshopt), computed and compressed range
// by range. The targets' two views (positions I16x4, normals I8x4, every target's one after
// another) are cut into ranges of vertices; each range has the deltas of the frames it
// covers computed into a scratch of its own (a cache's worth: ~16k vertices, 200 KB) and
// encoded there and then (ChunkedStream), on the Builder's helpers. So the deltas of every
// frame are never held at once (1.4 MB for a 198-frame player: most of a convert's fresh
// memory, which costs more than computing it on a virtual machine), and every thread shares
// the codec. The bytes are those of the views encoded whole (gltf_targets.cpp), which is what
// a frame equal to the base falls back to: its target is dropped and every later one moves.
// A frame a range shares with the one before it is computed by both for their own vertices;
// its stats, bounds and whether it is kept are the range's that holds its first vertex.
#include <array>

#include "core/common/internal.hpp"  // core: xyz_normals
#include "gltf/common/parallel.hpp"
#include "gltf_targets.hpp"
#include "meshopt_stream.hpp"

namespace md2::gltf {

namespace {

constexpr std::size_t kMostRangeVertices = 16384;
constexpr std::size_t kRangesPerThread = 4;  // so that a helper that starts late still finds some

// A target's positions: what its range found (kept: some delta is not zero).
struct SlotResult {
  uint8_t kept = 0;
  std::array<int16_t, 3> lo{}, hi{};
};

struct Ranges {
  ChunkedStream pos, nrm;
  std::vector<SlotResult> slots;
  std::vector<GltfStats> stats;  // per range: of the frames whose first vertex it holds
  std::vector<uint8_t> ok;       // per range: encoded
};

std::size_t range_vertices(std::size_t total, unsigned threads) {
  const std::size_t ranges = kRangesPerThread * threads;
  return std::min(kMostRangeVertices, std::max<std::size_t>((total + ranges - 1) / ranges, 1));
}

void record(const RunScratch& s, bool nonzero, SlotResult& out) {
  out.kept = nonzero ? 1 : 0;
  out.lo = {s.qd[0][0], s.qd[0][1], s.qd[0][2]};
  out.hi = out.lo;
  for (const I16x4& d : s.qd)
    for (std::size_t k = 0; k < 3; ++k) {
      out.lo[k] = std::min(out.lo[k], d[k]);
      out.hi[k] = std::max(out.hi[k], d[k]);
    }
}

// Vertices [from, to) of the slot's frame (view vertex numbers) from its per-source deltas
// into the range's scratch, which starts at view vertex `at`.
template <typename T, typename A>
void scatter(const std::vector<T>& per_source, const Sources& src, std::size_t slot_at, std::size_t from,
             std::size_t to, std::size_t at, std::vector<T, A>& out) {
  for (std::size_t v = from; v < to; ++v) out[v - at] = per_source[src.of[v - slot_at]];
}

// Range r: the deltas of the frames it covers (its lead's among them), then both views' bytes.
void encode_range(const Encoder& shared, const Base& base, Ranges& rs, const std::array<std::byte*, 2>& rooms,
                  std::size_t r) {
  const std::size_t nv = shared.nv, a = rs.pos.first(r), b = rs.pos.last(r), at = a - rs.pos.lead(r);
  const bool normals = shared.o.target_normals;
  GltfStats elsewhere;  // frames whose first vertex is another range's: counted there
  const Encoder own{shared.b, shared.mesh, shared.geo, shared.o, rs.stats[r], shared.grid, shared.nv};
  const Encoder other{shared.b, shared.mesh, shared.geo, shared.o, elsewhere, shared.grid, shared.nv};
  std::vector<I16x4, UninitAllocator<I16x4>> qd(b - at);
  std::vector<I8x4, UninitAllocator<I8x4>> qn(normals ? b - at : 0);
  RunScratch s;
  const Sources& src = shared.geo.sources;
  for (std::size_t slot = at / nv; slot * nv < b; ++slot) {
    const bool owned = slot * nv >= a;
    const Encoder& en = owned ? own : other;
    const uint32_t f = frame_of_slot(slot, shared.geo.base);
    const FloatFrame& frame = en.mesh.frames.get(f, s.frame);
    xyz_normals(frame, en.geo.expanded, en.st.normals_repaired, s.xyz_normals);
    const bool nonzero = source_deltas(en, base, frame, f, src, normals, s);
    if (owned) record(s, nonzero, rs.slots[slot]);
    const std::size_t from = std::max(at, slot * nv), to = std::min(b, (slot + 1) * nv);
    scatter(s.qd, src, slot * nv, from, to, at, qd);
    if (normals) scatter(s.qn, src, slot * nv, from, to, at, qn);
  }
  rs.ok[r] = rs.pos.encode(r, reinterpret_cast<const std::byte*>(qd.data()), rooms[0]) &&
             (!normals || rs.nrm.encode(r, reinterpret_cast<const std::byte*>(qn.data()), rooms[1]));
}

bool all_kept_and_encoded(const Ranges& rs) {
  for (const uint8_t ok : rs.ok)
    if (!ok) return false;
  for (const SlotResult& s : rs.slots)
    if (!s.kept) return false;
  return true;
}

// An accessor per target into each view, as quantised_targets makes them.
void accessors(Encoder& en, const Ranges& rs, const std::vector<int>& views, std::vector<Target>& targets) {
  for (std::size_t t = 0; t < rs.slots.size(); ++t) {
    Target& target = targets.emplace_back();
    Accessor p = view_accessor(views[0], t * en.nv * sizeof(I16x4), TINYGLTF_COMPONENT_TYPE_SHORT, false,
                               TINYGLTF_TYPE_VEC3, en.nv);
    p.minValues.assign(rs.slots[t].lo.begin(), rs.slots[t].lo.end());
    p.maxValues.assign(rs.slots[t].hi.begin(), rs.slots[t].hi.end());
    target["POSITION"] = en.b.accessor(std::move(p));
    if (en.o.target_normals)
      target["NORMAL"] = en.b.accessor(view_accessor(views[1], t * en.nv * sizeof(I8x4), TINYGLTF_COMPONENT_TYPE_BYTE,
                                                     true, TINYGLTF_TYPE_VEC3, en.nv));
  }
}

ChunkedStream positions(std::size_t total, unsigned threads) {
  return {total, sizeof(I16x4), range_vertices(total, threads)};
}
ChunkedStream normals(std::size_t total, unsigned threads) {
  return {total, sizeof(I8x4), range_vertices(total, threads)};
}

}  // namespace

std::size_t chunked_room(std::size_t vertices, unsigned threads) {  // with open_room()'s slack
  return vertices ? positions(vertices, threads).room() + normals(vertices, threads).room() + 8 : 0;
}

bool chunked_targets(Encoder& en, const Base& base, std::size_t count, std::vector<Target>& targets,
                     std::vector<uint8_t>& kept) {
  const std::size_t total = count * en.nv;
  if (total == 0 || en.geo.sources.first.empty()) return false;
  Helpers& helpers = en.b.helpers();
  Ranges rs{positions(total, helpers.size() + 1), normals(total, helpers.size() + 1), {}, {}, {}};
  if (rs.pos.ranges() != rs.nrm.ranges()) return false;  // blocks of other sizes: not cut alike
  rs.slots.resize(count);
  rs.stats.resize(rs.pos.ranges());
  rs.ok.resize(rs.pos.ranges());
  const bool normals = en.o.target_normals;
  const std::array<const ChunkedStream*, 2> streams{&rs.pos, &rs.nrm};
  const std::size_t n = normals ? 2 : 1;
  const std::vector<std::byte*> rooms = en.b.open_room(std::span(streams).first(n));
  const std::array<std::byte*, 2> room{rooms[0], normals ? rooms[1] : nullptr};
  helpers.for_each(rs.pos.ranges(), [&](std::size_t r) { encode_range(en, base, rs, room, r); });
  if (!all_kept_and_encoded(rs)) {
    en.b.drop_room();
    return false;
  }
  const std::array<VertexData, 2> data{{{nullptr, total * sizeof(I16x4), sizeof(I16x4), 6, nullptr},
                                        {nullptr, total * sizeof(I8x4), sizeof(I8x4), 3, nullptr}}};
  const std::vector<int> views = en.b.close_room(std::span(streams).first(n), std::span(data).first(n));
  for (const GltfStats& s : rs.stats) merge_run_stats(en.st, s);
  accessors(en, rs, views, targets);
  kept.assign(count, 1);
  return true;
}

}  // namespace md2::gltf
