// Decode: header arithmetic first (q2pro's order), then the sections, then semantic checks.
// Nothing is read or allocated from a count until that count has been checked against the
// decoder's limits and the section's end (computed in 64 bits) against the file's length.
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <unordered_set>

#include <glm/common.hpp>

#include "core/common/internal.hpp"
#include "md2/core.hpp"
#include "core/common/reader.hpp"

namespace md2 {
namespace {

using detail::kMaxCoordinate;
using detail::Reader;

std::string str(int64_t v) { return std::to_string(v); }
std::string hex2(unsigned v) {
  char buf[4];
  std::snprintf(buf, sizeof buf, "%02X", v & 0xFFu);
  return buf;
}

class Decoder {
 public:
  Decoder(std::span<const std::byte> bytes, const DecodeOptions& options) : r_(bytes), opt_(options) {}

  DecodeResult run() {
    res_.file_size = r_.size();
    if (!r_.has(0, kHeaderSize)) {
      add(Code::MD2_TRUNCATED_HEADER, r_.size(), {str(static_cast<int64_t>(r_.size()))});
      return finish(std::nullopt);
    }
    res_.header_read = true;
    read_header();
    if (!check_header()) return finish(std::nullopt);
    Model m;
    m.skinwidth = h().skinwidth;
    m.skinheight = h().skinheight;
    m.num_xyz = static_cast<uint32_t>(h().num_xyz);
    read_skins(m);
    read_st(m);
    read_tris(m);
    if (!read_frames(m)) return finish(std::nullopt);
    read_glcmds(m);
    check_trailing();
    if (m.tris.empty()) {
      add(Code::MD2_NO_USABLE_TRIANGLES, static_cast<uint64_t>(h().ofs_tris), {str(h().num_tris)});
    }
    return finish(std::move(m));
  }

 private:
  const Header& h() const { return res_.header; }

  void add(Code code, uint64_t offset, std::vector<std::string> args) {
    Severity s = code_info(code).severity;
    if (opt_.strict && s == Severity::warning) s = Severity::error;
    res_.diagnostics.push_back({code, s, offset, std::move(args)});
  }

  DecodeResult finish(std::optional<Model> m) {
    if (m && res_.count(Severity::error) == 0) res_.model = std::move(m);
    if (!opt_.judge_engines) return std::move(res_);
    res_.engines = judge_engines(r_.bytes(), opt_.scene);
    if (!res_.model) note_engines_that_load();
    return std::move(res_);
  }

  // md2tool will not convert the file; say which engines register it all the same, and how.
  void note_engines_that_load() {
    uint64_t first_error = 0;
    for (const Diagnostic& d : res_.diagnostics)
      if (d.severity == Severity::error) {
        first_error = d.offset;
        break;
      }
    for (const EngineVerdict& e : res_.engines) {
      if (!e.loads) continue;
      std::string who(e.engine);
      if (!e.renderer.empty()) who += " (" + std::string(e.renderer) + ")";
      const std::string how = e.outcome == EngineOutcome::draws_nothing ? "registers it and draws nothing"
                              : e.outcome == EngineOutcome::loads       ? "loads it"
                                                                        : "loads it changed";
      res_.diagnostics.push_back(
          {Code::MD2_ENGINE_LOADS,
           Severity::note,
           first_error,
           {who, how, e.reason.empty() ? "its loader checks nothing md2tool refuses here" : e.reason,
            std::string(e.source)}});
    }
  }

  void read_header() {
    int32_t* fields[] = {&res_.header.ident,      &res_.header.version,    &res_.header.skinwidth,
                         &res_.header.skinheight, &res_.header.framesize,  &res_.header.num_skins,
                         &res_.header.num_xyz,    &res_.header.num_st,     &res_.header.num_tris,
                         &res_.header.num_glcmds, &res_.header.num_frames, &res_.header.ofs_skins,
                         &res_.header.ofs_st,     &res_.header.ofs_tris,   &res_.header.ofs_frames,
                         &res_.header.ofs_glcmds, &res_.header.ofs_end};
    for (std::size_t i = 0; i < std::size(fields); ++i) *fields[i] = r_.at<int32_t>(4 * i);
  }

  // Ident, version, counts against limits, skin size, framesize, section extents, ofs_end, in
  // that order. True when all hold.
  bool check_header() {
    if (!check_ident()) return false;  // not an MD2 at all: the rest would only be noise
    bool ok = check_version();
    const bool counts_ok = check_counts();
    ok = check_skin_size() && ok;
    if (!counts_ok || !check_framesize()) return false;  // extents below need sane counts
    return check_sections() && ok;
  }

  bool check_ident() {
    if (h().ident == kIdent) return true;
    char shown[16];
    std::snprintf(shown, sizeof shown, "0x%08X", static_cast<uint32_t>(h().ident));
    add(Code::MD2_BAD_IDENT, field::ident, {shown});
    return false;
  }

  bool check_version() {
    if (h().version == kVersion) return true;
    add(Code::MD2_BAD_VERSION, field::version, {str(h().version)});
    return false;
  }

  bool check_counts() {
    const Header& hd = h();
    const Limits& lim = opt_.limits;
    struct CountField {
      const char* name;
      int32_t value;
      uint64_t at;
      int32_t limit;
      bool may_be_zero;
    };
    const CountField counts[] = {
        {"num_skins", hd.num_skins, field::num_skins, lim.max_skins, true},
        {"num_xyz", hd.num_xyz, field::num_xyz, lim.max_xyz, false},
        {"num_st", hd.num_st, field::num_st, lim.max_st, false},
        {"num_tris", hd.num_tris, field::num_tris, lim.max_tris, false},
        {"num_glcmds", hd.num_glcmds, field::num_glcmds, lim.max_glcmds, true},
        {"num_frames", hd.num_frames, field::num_frames, lim.max_frames, false},
    };
    bool ok = true;
    for (const CountField& c : counts) {
      if (c.value < 0) {
        add(Code::MD2_NEGATIVE_COUNT, c.at, {c.name, str(c.value)});
        ok = false;
      } else if (c.value > c.limit) {
        add(Code::MD2_COUNT_OVER_LIMIT, c.at, {c.name, str(c.value), str(c.limit)});
        ok = false;
      } else if (c.value == 0 && !c.may_be_zero) {
        add(Code::MD2_EMPTY_SECTION, c.at, {c.name});
        ok = false;
      }
    }
    return ok;
  }

  bool check_skin_size() {
    const Header& hd = h();
    const int32_t most = opt_.limits.max_skin_size;
    const bool width_bad = hd.skinwidth < 1 || hd.skinwidth > most;
    if (!width_bad && hd.skinheight >= 1 && hd.skinheight <= most) return true;
    add(Code::MD2_BAD_SKIN_SIZE, width_bad ? field::skinwidth : field::skinheight,
        {str(hd.skinwidth), str(hd.skinheight), str(most)});
    return false;
  }

  bool check_framesize() {
    const Header& hd = h();
    const int64_t min_framesize =
        static_cast<int64_t>(kFrameHeaderSize) + static_cast<int64_t>(kVertexSize) * hd.num_xyz;
    if (hd.framesize < min_framesize) {
      add(Code::MD2_BAD_FRAMESIZE, field::framesize, {str(hd.framesize), str(min_framesize)});
      return false;
    }
    if (hd.framesize > min_framesize) {
      add(Code::MD2_FRAMESIZE_PADDED, field::framesize, {str(hd.framesize), str(min_framesize)});
    }
    return true;
  }

  bool check_sections() {
    const Header& hd = h();
    struct Section {
      const char* name;
      int32_t ofs;
      uint64_t at;
      int64_t count;
      int64_t item_size;
    };
    const Section sections[] = {
        {"skins", hd.ofs_skins, field::ofs_skins, hd.num_skins, kSkinNameSize},
        {"st", hd.ofs_st, field::ofs_st, hd.num_st, kStSize},
        {"tris", hd.ofs_tris, field::ofs_tris, hd.num_tris, kTriangleSize},
        {"frames", hd.ofs_frames, field::ofs_frames, hd.num_frames, hd.framesize},
        {"glcmds", hd.ofs_glcmds, field::ofs_glcmds, hd.num_glcmds, 4},
    };
    const int64_t file_size = static_cast<int64_t>(r_.size());
    bool ok = true;
    for (const Section& s : sections) {
      if (s.count == 0) continue;  // an empty section may point anywhere
      if (s.ofs < static_cast<int64_t>(kHeaderSize)) {
        add(Code::MD2_SECTION_INSIDE_HEADER, s.at, {s.name, str(s.ofs)});
        ok = false;
        continue;
      }
      // count <= 2^24 and item_size <= 40 + 4 * 65536, so the product fits in 64 bits.
      const int64_t end = static_cast<int64_t>(s.ofs) + s.count * s.item_size;
      if (end > file_size) {
        add(Code::MD2_SECTION_OUT_OF_BOUNDS, s.at, {s.name, str(s.ofs), str(end), str(file_size)});
        ok = false;
      }
    }
    if (hd.ofs_end < 0 || hd.ofs_end > file_size) {
      add(Code::MD2_OFS_END_OUT_OF_BOUNDS, field::ofs_end, {str(hd.ofs_end), str(file_size)});
      ok = false;
    }
    return ok;
  }

  void read_skins(Model& m) {
    m.skins.reserve(static_cast<std::size_t>(h().num_skins));
    for (int32_t i = 0; i < h().num_skins; ++i) {
      const uint64_t at = static_cast<uint64_t>(h().ofs_skins) + kSkinNameSize * i;
      std::string name;
      bool terminated = false;
      for (std::size_t k = 0; k < kSkinNameSize; ++k) {
        const char c = static_cast<char>(r_.at<uint8_t>(at + k));
        if (c == '\0') {
          terminated = true;
          break;
        }
        name += c;
      }
      // A skin name is a path we may later open: it must be terminated and plain text.
      if (!terminated) {
        add(Code::MD2_SKIN_NAME_UNTERMINATED, at, {str(i)});
        name.clear();
      } else if (name.empty()) {
        add(Code::MD2_SKIN_NAME_EMPTY, at, {str(i)});
      } else {
        for (std::size_t k = 0; k < name.size(); ++k) {
          const auto u = static_cast<unsigned char>(name[k]);
          if (u < 0x20 || u > 0x7E) {
            add(Code::MD2_SKIN_NAME_NOT_PRINTABLE, at + k, {str(i), hex2(u)});
            name.clear();
            break;
          }
        }
      }
      m.skins.push_back(std::move(name));
    }
  }

  void read_st(Model& m) {
    m.st.resize(static_cast<std::size_t>(h().num_st));
    uint32_t outside = 0;
    int64_t first = -1;
    for (int32_t i = 0; i < h().num_st; ++i) {
      const uint64_t at = static_cast<uint64_t>(h().ofs_st) + kStSize * i;
      St st{r_.at<int16_t>(at), r_.at<int16_t>(at + 2)};
      m.st[i] = st;
      if (st.s < 0 || st.s > h().skinwidth || st.t < 0 || st.t > h().skinheight) {
        if (outside++ == 0) first = i;
      }
    }
    if (outside > 0) {
      const St& f = m.st[static_cast<std::size_t>(first)];
      add(Code::MD2_ST_OUTSIDE_SKIN, static_cast<uint64_t>(h().ofs_st) + kStSize * first,
          {str(outside), str(h().skinwidth), str(h().skinheight), str(first), str(f.s), str(f.t)});
    }
  }

  void read_tris(Model& m) {
    m.tris.reserve(static_cast<std::size_t>(h().num_tris));
    uint32_t bad = 0, degenerate = 0;
    int64_t first_bad = -1, first_degenerate = -1;
    for (int32_t i = 0; i < h().num_tris; ++i) {
      const uint64_t at = static_cast<uint64_t>(h().ofs_tris) + kTriangleSize * i;
      Triangle t;
      for (int k = 0; k < 3; ++k) {
        t.xyz[k] = r_.at<uint16_t>(at + 2 * k);
        t.st[k] = r_.at<uint16_t>(at + 6 + 2 * k);
      }
      bool in_range = true;
      for (int k = 0; k < 3; ++k) {
        // Some models carry 0xFFFF indices; q2pro drops such triangles, and so do we.
        if (t.xyz[k] >= h().num_xyz || t.st[k] >= h().num_st) in_range = false;
      }
      if (!in_range) {
        if (bad++ == 0) first_bad = i;
        continue;
      }
      if (t.xyz[0] == t.xyz[1] || t.xyz[1] == t.xyz[2] || t.xyz[0] == t.xyz[2]) {
        if (degenerate++ == 0) first_degenerate = i;
      }
      m.tris.push_back(t);
    }
    res_.dropped_triangles = bad;
    if (bad > 0) {
      add(Code::MD2_TRIANGLE_INDEX_OUT_OF_RANGE, static_cast<uint64_t>(h().ofs_tris) + kTriangleSize * first_bad,
          {str(bad), str(h().num_xyz), str(h().num_st), str(first_bad)});
    }
    if (degenerate > 0) {
      add(Code::MD2_DEGENERATE_TRIANGLE, static_cast<uint64_t>(h().ofs_tris) + kTriangleSize * first_degenerate,
          {str(degenerate), str(first_degenerate)});
    }
  }

  // What the frames share, counted while they are read and reported once at the first.
  struct FrameTally {
    uint32_t bad_normals = 0, empty_names = 0, duplicates = 0;
    int64_t first_bad_normal = -1, first_empty = -1, first_duplicate = -1;
    int64_t first_bad_normal_frame = -1, first_bad_normal_vertex = -1;
    std::unordered_set<std::string> seen;
  };

  uint64_t frame_at(std::size_t i) const {
    return static_cast<uint64_t>(h().ofs_frames) + static_cast<uint64_t>(h().framesize) * i;
  }

  bool read_frames(Model& m) {
    const auto n = static_cast<std::size_t>(h().num_frames);
    m.frames.resize(n);
    FrameTally t;
    for (std::size_t i = 0; i < n; ++i) {
      Frame& f = m.frames[i];
      if (!read_placement(f, frame_at(i))) {
        add(Code::MD2_FRAME_NOT_FINITE, frame_at(i), {str(static_cast<int64_t>(i))});
        return false;
      }
      read_frame_name(f, i, t);
      read_frame_verts(f, i, t);
    }
    report_frames(m, t);
    return true;
  }

  // Scale and translate. Positions run from translate to 255 * scale + translate. Keep both
  // ends (and so the differences between frames) far inside float range so no later stage
  // overflows to infinity (found by fuzzing). The bound is on positions, not on |scale| and
  // |translate|, because interpolating and re-quantising keep positions inside it.
  bool read_placement(Frame& f, uint64_t at) const {
    bool finite = true;
    for (int k = 0; k < 3; ++k) {
      f.scale[k] = r_.at<float>(at + 4 * k);
      f.translate[k] = r_.at<float>(at + 12 + 4 * k);
      const double t = f.translate[k], end = t + 255.0 * static_cast<double>(f.scale[k]);
      if (!std::isfinite(f.scale[k]) || !std::isfinite(f.translate[k]) ||
          !(std::fabs(t) <= kMaxCoordinate && std::fabs(end) <= kMaxCoordinate))
        finite = false;
    }
    return finite;
  }

  void read_frame_name(Frame& f, std::size_t i, FrameTally& t) {
    const uint64_t name_at = frame_at(i) + 24;
    for (std::size_t k = 0; k < kFrameNameSize; ++k) {
      // A 16-character name fills the field with no terminator; engines accept that.
      const auto u = r_.at<uint8_t>(name_at + k);
      if (u == 0) break;
      if (u < 0x20 || u > 0x7E) {
        add(Code::MD2_FRAME_NAME_NOT_PRINTABLE, name_at + k, {str(static_cast<int64_t>(i)), hex2(u)});
        break;
      }
      f.name += static_cast<char>(u);
    }
    if (f.name.empty()) {
      if (t.empty_names++ == 0) t.first_empty = static_cast<int64_t>(i);
    } else if (!t.seen.insert(f.name).second) {
      if (t.duplicates++ == 0) t.first_duplicate = static_cast<int64_t>(i);
    }
  }

  void read_frame_verts(Frame& f, std::size_t i, FrameTally& t) const {
    const auto nv = static_cast<std::size_t>(h().num_xyz);
    f.verts.resize(nv);
    const uint64_t verts_at = frame_at(i) + kFrameHeaderSize;
    for (std::size_t v = 0; v < nv; ++v) {
      Vertex& vx = f.verts[v];
      const uint64_t va = verts_at + kVertexSize * v;
      vx.v = {r_.at<uint8_t>(va), r_.at<uint8_t>(va + 1), r_.at<uint8_t>(va + 2)};
      vx.normal = r_.at<uint8_t>(va + 3);
      if (vx.normal >= kNumNormals && t.bad_normals++ == 0) {
        t.first_bad_normal = static_cast<int64_t>(va + 3);
        t.first_bad_normal_frame = static_cast<int64_t>(i);
        t.first_bad_normal_vertex = static_cast<int64_t>(v);
      }
    }
  }

  void report_frames(const Model& m, const FrameTally& t) {
    const auto name_at = [&](int64_t i) { return frame_at(static_cast<std::size_t>(i)) + 24; };
    if (t.bad_normals > 0) {
      add(Code::MD2_NORMAL_INDEX_OUT_OF_RANGE, static_cast<uint64_t>(t.first_bad_normal),
          {str(t.bad_normals), str(t.first_bad_normal_frame), str(t.first_bad_normal_vertex)});
    }
    if (t.empty_names > 0)
      add(Code::MD2_EMPTY_FRAME_NAME, name_at(t.first_empty), {str(t.empty_names), str(t.first_empty)});
    if (t.duplicates > 0) {
      add(Code::MD2_DUPLICATE_FRAME_NAME, name_at(t.first_duplicate),
          {str(t.duplicates), str(t.first_duplicate), m.frames[static_cast<std::size_t>(t.first_duplicate)].name});
    }
  }

  void read_glcmds(Model& m) {
    const int64_t n = h().num_glcmds;
    if (n == 0) {
      add(Code::MD2_NO_GLCMDS, field::num_glcmds, {});
      return;
    }
    const auto at = [&](int64_t i) { return static_cast<uint64_t>(h().ofs_glcmds) + 4 * static_cast<uint64_t>(i); };
    std::vector<GlCmd> cmds;
    int64_t i = 0;
    while (i < n) {
      const int32_t count = r_.at<int32_t>(at(i));
      if (count == 0) {
        m.glcmds = std::move(cmds);
        return;  // ints after the terminator are ignored, as the engines do
      }
      const int64_t verts = count < 0 ? -static_cast<int64_t>(count) : count;
      if (verts > (n - i - 1) / 3) {
        add(Code::MD2_GLCMD_OVERRUN, at(i), {str(verts), str(i), str(n)});
        return;
      }
      GlCmd cmd;
      cmd.fan = count < 0;
      cmd.verts.resize(static_cast<std::size_t>(verts));
      for (int64_t k = 0; k < verts; ++k) {
        const uint64_t va = at(i + 1 + 3 * k);
        GlVertex& gv = cmd.verts[static_cast<std::size_t>(k)];
        gv.s = r_.at<float>(va);
        gv.t = r_.at<float>(va + 4);
        const int32_t xyz = r_.at<int32_t>(va + 8);
        if (xyz < 0 || xyz >= h().num_xyz) {
          add(Code::MD2_GLCMD_INDEX_OUT_OF_RANGE, va + 8, {str(xyz), str(h().num_xyz)});
          return;
        }
        gv.xyz = static_cast<uint32_t>(xyz);
      }
      cmds.push_back(std::move(cmd));
      i += 1 + 3 * verts;
    }
    add(Code::MD2_GLCMD_UNTERMINATED, at(n - 1), {str(n)});
  }

  void check_trailing() {
    const auto end = static_cast<uint64_t>(h().ofs_end);
    if (end < r_.size())
      add(Code::MD2_TRAILING_BYTES, end, {str(static_cast<int64_t>(r_.size() - end)), str(h().ofs_end)});
  }

  Reader r_;
  const DecodeOptions& opt_;
  DecodeResult res_;
};

}  // namespace

std::size_t DecodeResult::count(Severity s) const {
  std::size_t n = 0;
  for (const Diagnostic& d : diagnostics) n += d.severity == s;
  return n;
}

DecodeResult decode(std::span<const std::byte> bytes, const DecodeOptions& options) {
  return Decoder(bytes, options).run();
}

}  // namespace md2
