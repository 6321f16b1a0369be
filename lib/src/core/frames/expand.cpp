// Expand: weld on (xyz, st) pairs. faerie.md2: 654 triangles, 366 xyz, 487 st -> 503 vertices
// (not the 1962 that one vertex per corner would give).
#include <unordered_map>

#include "md2/core.hpp"

namespace md2 {

ExpandedMesh expand(const Model& m) {
  ExpandedMesh out;
  std::unordered_map<uint64_t, uint32_t> index_of;
  index_of.reserve(m.tris.size() * 2);
  out.indices.reserve(m.tris.size() * 3);
  for (const Triangle& t : m.tris) {
    if (t.xyz[0] == t.xyz[1] || t.xyz[1] == t.xyz[2] || t.xyz[0] == t.xyz[2]) {
      ++out.degenerate_dropped;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const uint64_t key = (uint64_t{t.xyz[k]} << 16) | t.st[k];
      auto [it, inserted] = index_of.try_emplace(key, static_cast<uint32_t>(out.xyz.size()));
      if (inserted) {
        out.xyz.push_back(t.xyz[k]);
        out.st.push_back(t.st[k]);
      }
      out.indices.push_back(it->second);
    }
  }
  return out;
}

}  // namespace md2
