// build_model: an ImportedMesh laid out as an MD2. Source vertices whose positions are equal in
// every frame are one MD2 vertex (a texture seam splits a glTF vertex, never an MD2 one),
// texcoords become st pairs on the skin's texel grid, each frame's normals the nearest of the
// 162 and its positions quantised with its own bounds (quantize_frame), triangles wound
// clockwise as Quake draws them, frames named after their clips, and glcmds built.
#include <algorithm>
#include <bit>
#include <cctype>
#include <climits>
#include <cmath>
#include <map>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "core/common/internal.hpp"

namespace md2 {
namespace {

Diagnostic over(const std::string& what, uint64_t n, uint64_t limit) {
  return {Code::IMPORT_OVER_LIMIT, Severity::error, 0, {what, std::to_string(n), std::to_string(limit)}};
}

bool well_formed(const ImportedMesh& m, std::vector<Diagnostic>& out) {
  const std::size_t n = m.texcoords.size();
  const bool frames_ok = !m.frames.empty() && std::all_of(m.frames.begin(), m.frames.end(), [&](const FloatFrame& f) {
    return f.positions.size() == n && (f.normals.empty() || f.normals.size() == n);
  });
  const bool indices_ok =
      m.indices.size() % 3 == 0 && std::all_of(m.indices.begin(), m.indices.end(), [&](uint32_t i) { return i < n; });
  if (m.indices.empty() || !frames_ok || !indices_ok) {
    out.push_back(
        {Code::IMPORT_NO_GEOMETRY, Severity::error, 0, {": the mesh's frames, texcoords and triangles do not agree"}});
    return false;
  }
  if (m.frames.size() > Limits{}.max_frames) out.push_back(over("frames", m.frames.size(), Limits{}.max_frames));
  if (m.indices.size() / 3 > static_cast<std::size_t>(Limits{}.max_tris))
    out.push_back(over("triangles", m.indices.size() / 3, Limits{}.max_tris));
  return out.empty();
}

// A source vertex's identity: its position in every frame (-0 and +0 alike).
struct Track {
  const ImportedMesh* m;
  std::size_t hash(uint32_t v) const {
    std::size_t h = 1469598103934665603ull;
    for (const FloatFrame& f : m->frames)
      for (int k = 0; k < 3; ++k) h = (h ^ std::bit_cast<uint32_t>(f.positions[v][k] + 0.0f)) * 1099511628211ull;
    return h;
  }
  bool same(uint32_t a, uint32_t b) const {
    return std::all_of(m->frames.begin(), m->frames.end(),
                       [&](const FloatFrame& f) { return f.positions[a] == f.positions[b]; });
  }
};

}  // namespace

std::vector<uint32_t> detail::weld_positions(const ImportedMesh& m, std::span<const uint32_t> indices,
                                             uint32_t& count) {
  const Track track{&m};
  std::vector<uint32_t> xyz(m.texcoords.size(), UINT32_MAX);
  std::unordered_map<std::size_t, std::vector<uint32_t>> seen;  // hash -> first source vertex of each MD2 vertex
  count = 0;
  for (const uint32_t v : indices) {
    if (xyz[v] != UINT32_MAX) continue;
    std::vector<uint32_t>& bucket = seen[track.hash(v)];
    for (const uint32_t other : bucket)
      if (track.same(v, other)) xyz[v] = xyz[other];
    if (xyz[v] == UINT32_MAX) xyz[v] = count++, bucket.push_back(v);
  }
  return xyz;
}

namespace {

St to_st(glm::vec2 uv, int32_t w, int32_t h) {
  auto one = [](float x, int32_t size) {
    const double v = std::round(static_cast<double>(x) * size);
    return static_cast<int16_t>(std::clamp(v, -32768.0, 32767.0));
  };
  return {one(uv.x, w), one(uv.y, h)};
}

// Each frame's normal per MD2 vertex: the sum of its source vertices' (normalised), or
// area-weighted face normals when the source has none or they cancel.
std::vector<glm::vec3> frame_normals(const FloatFrame& f, const std::vector<uint32_t>& xyz,
                                     const std::vector<Triangle>& tris, const std::vector<glm::vec3>& pos) {
  std::vector<glm::vec3> n(pos.size(), glm::vec3(0.0f)), faces(pos.size(), glm::vec3(0.0f));
  if (!f.normals.empty())
    for (std::size_t v = 0; v < xyz.size(); ++v)
      if (xyz[v] != UINT32_MAX) n[xyz[v]] += f.normals[v];
  for (const Triangle& t : tris) {  // MD2 triangles are clockwise seen from outside
    const glm::vec3 a = pos[t.xyz[0]], b = pos[t.xyz[1]], c = pos[t.xyz[2]];
    const glm::vec3 fn = glm::cross(c - a, b - a);
    for (const uint16_t i : t.xyz) faces[i] += fn;
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (glm::length(n[i]) < 1e-6f) n[i] = faces[i];
    n[i] = detail::normalize_or(n[i], glm::vec3(0.0f, 0.0f, 1.0f));
  }
  return n;
}

// A clip's stem: printable, cut once so that its largest frame number still fits the MD2's 15
// characters (with a '_' before the number when the stem ends in a digit), and unlike every
// earlier clip's (a "_2", "_3", ... suffix), so md2tool's clip grouping finds each clip again.
std::string clip_stem(const Clip& c, std::vector<std::string>& used) {
  std::string name = c.name.empty() ? "frame" : c.name;
  for (char& ch : name)
    if (static_cast<unsigned char>(ch) < 0x21 || static_cast<unsigned char>(ch) > 0x7e) ch = '_';
  const std::size_t digits = std::to_string(c.last - c.first + 1).size();
  for (int n = 1;; ++n) {
    const std::string suffix = n == 1 ? "" : "_" + std::to_string(n);
    const std::size_t room = 15 - std::min<std::size_t>(digits + 1 + suffix.size(), 15);
    std::string stem = name.substr(0, room) + suffix;
    if (!stem.empty() && std::isdigit(static_cast<unsigned char>(stem.back()))) stem += '_';
    if (std::find(used.begin(), used.end(), stem) == used.end()) return used.push_back(stem), stem;
  }
}

// Frame names: each clip's stem and a number from 1.
std::vector<std::string> frame_names(const ImportedMesh& m) {
  std::vector<std::string> names(m.frames.size()), used;
  for (const Clip& c : m.clips) {
    const std::string stem = clip_stem(c, used);
    for (uint32_t f = c.first; f <= c.last && f < names.size(); ++f) names[f] = stem + std::to_string(f - c.first + 1);
  }
  for (std::size_t f = 0; f < names.size(); ++f)
    if (names[f].empty()) names[f] = "frame" + std::to_string(f + 1);
  return names;
}

// An upper bound of the bytes encode() writes: they must fit its int32 offsets.
uint64_t file_bound(const Model& m, std::size_t frames) {
  const uint64_t framesize = kFrameHeaderSize + uint64_t{m.num_xyz} * kVertexSize;
  const uint64_t glcmd_bound = m.tris.size() * 3 * 12 + m.tris.size() * 8 + 4;  // at most a strip per triangle
  const uint64_t total = kHeaderSize + m.skins.size() * kSkinNameSize + m.st.size() * kStSize +
                         m.tris.size() * kTriangleSize + frames * framesize + glcmd_bound;
  return total;
}

}  // namespace

BuildResult build_model(const ImportedMesh& m, const BuildOptions& o) {
  BuildResult r;
  if (!well_formed(m, r.diagnostics)) return r;
  Model md;
  md.skinwidth = std::max(1, o.skin_width);
  md.skinheight = std::max(1, o.skin_height);
  if (!o.skin_name.empty()) md.skins.push_back(o.skin_name.substr(0, kSkinNameSize - 1));
  const std::vector<uint32_t> xyz = detail::weld_positions(m, m.indices, md.num_xyz);
  std::map<std::pair<int16_t, int16_t>, uint16_t> st_index;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    Triangle tri;
    const uint32_t corners[3] = {m.indices[t], m.indices[t + 2], m.indices[t + 1]};  // clockwise
    for (int k = 0; k < 3; ++k) {
      const St st = to_st(m.texcoords[corners[k]], md.skinwidth, md.skinheight);
      const auto [it, fresh] = st_index.try_emplace({st.s, st.t}, static_cast<uint16_t>(md.st.size()));
      if (fresh) md.st.push_back(st);
      tri.xyz[static_cast<std::size_t>(k)] = static_cast<uint16_t>(xyz[corners[k]]);
      tri.st[static_cast<std::size_t>(k)] = it->second;
    }
    if (tri.xyz[0] != tri.xyz[1] && tri.xyz[1] != tri.xyz[2] && tri.xyz[0] != tri.xyz[2]) md.tris.push_back(tri);
    if (md.st.size() > static_cast<std::size_t>(Limits{}.max_st)) break;
  }
  // q2pro registers a model with fewer than 3 st pairs as empty and draws nothing
  // (src/refresh/models.c MOD_LoadMD2); an untextured mesh shares one pair, so pad with copies.
  while (!md.st.empty() && md.st.size() < 3) md.st.push_back(md.st.back());
  if (md.num_xyz > static_cast<uint32_t>(Limits{}.max_xyz))
    r.diagnostics.push_back(over("MD2 vertices", md.num_xyz, Limits{}.max_xyz));
  if (md.st.size() > static_cast<std::size_t>(Limits{}.max_st))
    r.diagnostics.push_back(over("texcoord pairs", md.st.size(), Limits{}.max_st));
  if (md.tris.empty())
    r.diagnostics.push_back({Code::IMPORT_NO_GEOMETRY, Severity::error, 0, {": every triangle is degenerate"}});
  else if (file_bound(md, m.frames.size()) > INT32_MAX)
    r.diagnostics.push_back(over("bytes of the MD2 file", file_bound(md, m.frames.size()), INT32_MAX));
  if (!r.diagnostics.empty()) return r;
  const std::vector<std::string> names = frame_names(m);
  std::vector<glm::vec3> pos(md.num_xyz);
  for (std::size_t f = 0; f < m.frames.size(); ++f) {
    for (std::size_t v = 0; v < xyz.size(); ++v)
      if (xyz[v] != UINT32_MAX) pos[xyz[v]] = m.frames[f].positions[v];
    md.frames.push_back(quantize_frame(names[f], pos, frame_normals(m.frames[f], xyz, md.tris, pos)));
  }
  md.glcmds = make_glcmds(md);
  r.model = std::move(md);
  return r;
}

std::vector<EngineVerdict> engine_verdicts(const Model& model) {
  const std::vector<std::byte> bytes = encode(model);
  return decode(bytes).engines;
}

}  // namespace md2
