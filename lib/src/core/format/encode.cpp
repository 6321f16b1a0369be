// Encode: model -> MD2 bytes, in the section order id's tools write (skins, st, tris, frames,
// glcmds), with framesize = 40 + 4 * num_xyz. Plus the two helpers writers need: glcmds from
// triangles, and quantisation of float frames.
#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "core/common/internal.hpp"
#include "md2/core.hpp"
#include "core/common/reader.hpp"

namespace md2 {

namespace {

int32_t n32(std::size_t n) { return static_cast<int32_t>(n); }

// The header of the sections in id's order, framesize = 40 + 4 * num_xyz.
Header header_for(const Model& m) {
  int32_t num_glcmds = 0;
  for (const GlCmd& c : m.glcmds) num_glcmds += n32(1 + 3 * c.verts.size());
  if (!m.glcmds.empty()) num_glcmds += 1;  // the terminating 0
  Header h;
  h.ident = kIdent;
  h.version = kVersion;
  h.skinwidth = m.skinwidth;
  h.skinheight = m.skinheight;
  h.framesize = n32(kFrameHeaderSize + kVertexSize * m.num_xyz);
  h.num_skins = n32(m.skins.size());
  h.num_xyz = n32(m.num_xyz);
  h.num_st = n32(m.st.size());
  h.num_tris = n32(m.tris.size());
  h.num_glcmds = num_glcmds;
  h.num_frames = n32(m.frames.size());
  h.ofs_skins = n32(kHeaderSize);
  h.ofs_st = h.ofs_skins + n32(kSkinNameSize * m.skins.size());
  h.ofs_tris = h.ofs_st + n32(kStSize * m.st.size());
  h.ofs_frames = h.ofs_tris + n32(kTriangleSize * m.tris.size());
  h.ofs_glcmds = h.ofs_frames + h.framesize * h.num_frames;
  h.ofs_end = h.ofs_glcmds + 4 * num_glcmds;
  return h;
}

void put_frames(detail::Writer& w, const Model& m) {
  for (const Frame& f : m.frames) {
    for (int k = 0; k < 3; ++k) w.put(f.scale[k]);
    for (int k = 0; k < 3; ++k) w.put(f.translate[k]);
    // A 16-character name fills the field without a terminator, which decode accepts.
    w.put_fixed_string(f.name.substr(0, kFrameNameSize), kFrameNameSize);
    for (const Vertex& v : f.verts) {
      w.put(v.v[0]);
      w.put(v.v[1]);
      w.put(v.v[2]);
      w.put(v.normal);
    }
  }
}

void put_glcmds(detail::Writer& w, const Model& m) {
  for (const GlCmd& c : m.glcmds) {
    const int32_t n = n32(c.verts.size());
    w.put(c.fan ? -n : n);
    for (const GlVertex& v : c.verts) {
      w.put(v.s);
      w.put(v.t);
      w.put(static_cast<int32_t>(v.xyz));
    }
  }
  if (!m.glcmds.empty()) w.put(int32_t{0});
}

}  // namespace

std::vector<std::byte> encode(const Model& m) {
  detail::Writer w;
  const Header h = header_for(m);
  for (int32_t v :
       {h.ident, h.version, h.skinwidth, h.skinheight, h.framesize, h.num_skins, h.num_xyz, h.num_st, h.num_tris,
        h.num_glcmds, h.num_frames, h.ofs_skins, h.ofs_st, h.ofs_tris, h.ofs_frames, h.ofs_glcmds, h.ofs_end})
    w.put(v);
  for (const std::string& s : m.skins) w.put_fixed_string(s.substr(0, kSkinNameSize - 1), kSkinNameSize);
  for (const St& st : m.st) {
    w.put(st.s);
    w.put(st.t);
  }
  for (const Triangle& t : m.tris) {
    for (uint16_t i : t.xyz) w.put(i);
    for (uint16_t i : t.st) w.put(i);
  }
  put_frames(w, m);
  put_glcmds(w, m);
  return w.take();
}

std::vector<GlCmd> make_glcmds(const Model& m) {
  // Greedy strips, as id's qdata built them: from each unused triangle, in each of its three
  // rotations, extend across shared edges with the same (xyz, st) pairs; keep the longest.
  // Each triangle is used exactly once, with its winding kept.
  using Corner = std::pair<uint16_t, uint16_t>;  // (xyz, st): an edge must match in both
  const std::size_t n = m.tris.size();
  std::vector<bool> used(n, false);
  const auto corner = [&](std::size_t tri, int k) { return Corner{m.tris[tri].xyz[k], m.tris[tri].st[k]}; };

  // Strip triangle p is (v[p], v[p+1], v[p+2]) for even p and (v[p+1], v[p], v[p+2]) for odd p,
  // so the triangle after the strip's end must run a -> b -> new in its own winding.
  const auto grow = [&](std::size_t start, int rot, std::vector<std::size_t>& tris) {
    std::vector<Corner> strip = {corner(start, rot), corner(start, (rot + 1) % 3), corner(start, (rot + 2) % 3)};
    tris = {start};
    for (;;) {
      const std::size_t len = strip.size();
      const bool odd = (len - 2) % 2 == 1;
      const Corner a = odd ? strip[len - 1] : strip[len - 2];
      const Corner b = odd ? strip[len - 2] : strip[len - 1];
      bool found = false;
      for (std::size_t j = 0; j < n && !found; ++j) {
        if (used[j] || std::find(tris.begin(), tris.end(), j) != tris.end()) continue;
        for (int k = 0; k < 3; ++k) {
          if (corner(j, k) == a && corner(j, (k + 1) % 3) == b) {
            strip.push_back(corner(j, (k + 2) % 3));
            tris.push_back(j);
            found = true;
            break;
          }
        }
      }
      if (!found) return strip;
    }
  };

  std::vector<GlCmd> out;
  for (std::size_t start = 0; start < n; ++start) {
    if (used[start]) continue;
    std::vector<Corner> best;
    std::vector<std::size_t> best_tris;
    for (int rot = 0; rot < 3; ++rot) {
      std::vector<std::size_t> tris;
      std::vector<Corner> strip = grow(start, rot, tris);
      if (strip.size() > best.size()) {
        best = std::move(strip);
        best_tris = std::move(tris);
      }
    }
    for (std::size_t t : best_tris) used[t] = true;
    GlCmd cmd;
    for (const auto& [xyz, st_index] : best) {
      const St& st = m.st[st_index];
      // The GL renderers sample texel centres: (st + 0.5) / size, as qdata wrote them.
      cmd.verts.push_back(
          {(st.s + 0.5f) / static_cast<float>(m.skinwidth), (st.t + 0.5f) / static_cast<float>(m.skinheight), xyz});
    }
    out.push_back(std::move(cmd));
  }
  return out;
}

Frame quantize_frame(std::string name, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals) {
  Frame f;
  f.name = std::move(name);
  glm::vec3 lo(0.0f), hi(0.0f);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    lo = i == 0 ? positions[i] : glm::min(lo, positions[i]);
    hi = i == 0 ? positions[i] : glm::max(hi, positions[i]);
  }
  // Positions past the decoder's bound are clamped to it, and the scale is rounded down until
  // 255 * scale + translate stays at or below the highest position: what this writes always
  // decodes again, even at the edge of float range.
  float bound = static_cast<float>(detail::kMaxCoordinate);
  if (static_cast<double>(bound) > detail::kMaxCoordinate) bound = std::nextafter(bound, 0.0f);
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::isfinite(lo[k]) ? std::clamp(lo[k], -bound, bound) : 0.0f;
    hi[k] = std::isfinite(hi[k]) ? std::clamp(hi[k], -bound, bound) : 0.0f;
  }
  f.translate = lo;
  f.scale = (hi - lo) / 255.0f;
  for (int k = 0; k < 3; ++k) {
    if (!(f.scale[k] > 0.0f) || !std::isfinite(f.scale[k])) {
      f.scale[k] = 1.0f;  // a flat axis (or a non-finite one): every byte is 0
      continue;
    }
    while (static_cast<double>(lo[k]) + 255.0 * static_cast<double>(f.scale[k]) > static_cast<double>(hi[k]))
      f.scale[k] = std::nextafter(f.scale[k], 0.0f);
  }
  f.verts.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    glm::vec3 q = glm::round((positions[i] - lo) / f.scale);
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(q[k])) q[k] = 0.0f;  // only a non-finite input gets here; no UB for it
    const glm::vec3 c = glm::clamp(q, glm::vec3(0.0f), glm::vec3(255.0f));
    f.verts[i].v = {static_cast<uint8_t>(c.x), static_cast<uint8_t>(c.y), static_cast<uint8_t>(c.z)};
    f.verts[i].normal = i < normals.size() ? nearest_normal(normals[i]) : 0;
  }
  return f;
}

}  // namespace md2
