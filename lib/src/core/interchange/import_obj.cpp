// OBJ sequence import: one OBJ text per frame back to an ImportedMesh, the inverse of write_obj.
//
// OBJ indexes positions (v), texcoords (vt) and normals (vn) separately per face corner; an
// ImportedMesh has one index. The first frame fixes the mesh: one vertex per distinct
// (v, vt, vn) corner in order of first use, faces fanned (0, i, i+1) in the file's
// counter-clockwise order. Every later frame must repeat those faces corner for corner and the
// same texcoords; it only gives new positions and normals (an OBJ sequence is how Blender's
// exporter, convert and bake-frames write an animation). Frames are read one at a time, so only
// the first frame's text structure and the output are held, whatever the sequence's length.
//
// Leniency policy: comments ('#' to the end of a line), o, g, s, usemtl, l, p, vp and any
// statement we do not know are skipped; a v line's w or vertex colours and a vt line's w are
// ignored. Refused (IMPORT_OBJ_SYNTAX at the line's offset): a number that cannot be read, a
// value that is not finite or over 1e30, a face of fewer than three corners, an index of 0, an
// index that names no vertex defined above the face (every exporter writes v, vt and vn before
// the faces that use them; negative indices count back from the face). Nothing is allocated
// from a number in the file: every array grows one line at a time, so the text's size bounds
// it, and the triangle count is checked as the faces come.
//
// The library opens no file, so it cannot read the .mtl that holds map_Kd: image_name is the
// first frame's mtllib file name (the rest of its line), and the caller (tools/) reads that
// .mtl and finds its map_Kd.
#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <optional>
#include <string>
#include <unordered_map>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "core/common/internal.hpp"
#include "md2/core.hpp"

namespace md2 {
namespace {

using Error = std::optional<Diagnostic>;

constexpr double kMaxValue = detail::kMaxCoordinate;  // as decode allows in a frame's positions
// The MD2 decoder's own bound: a sequence over it could never be written back.
constexpr uint64_t kMaxTriangles = static_cast<uint64_t>(Limits{}.max_tris);

struct Corner {
  int32_t v = -1, vt = -1, vn = -1;  // 0-based; -1: absent
  bool operator==(const Corner&) const = default;
};

struct Line {
  std::string_view text;  // without its comment and line ending
  uint64_t offset = 0;    // of the line's first byte
  uint64_t number = 0;    // 1-based
};

// One OBJ file as read: its own arrays, and its faces fanned into triangles.
struct ObjText {
  std::vector<glm::vec3> v, vn;
  std::vector<glm::vec2> vt;
  std::vector<Corner> corners;        // three per triangle, while under kMaxTriangles
  std::vector<uint32_t> tri_face;     // per triangle: its face line (an index into face_offset)
  std::vector<uint64_t> face_offset;  // per face line: its byte offset
  uint64_t triangles = 0;             // all of them, stored or not
  std::optional<std::string> mtllib;
};

Diagnostic syntax(std::string_view name, const Line& line, std::string what) {
  return diagnostic(Code::IMPORT_OBJ_SYNTAX, line.offset,
                    {std::string(name), std::to_string(line.number), std::move(what)});
}

Diagnostic mismatch(std::string_view name, uint64_t offset, std::string what) {
  return diagnostic(Code::IMPORT_OBJ_MISMATCH, offset, {std::string(name), std::move(what)});
}

Diagnostic over_limit(std::string what, uint64_t count, uint64_t limit) {
  return diagnostic(Code::IMPORT_OVER_LIMIT, 0, {std::move(what), std::to_string(count), std::to_string(limit)});
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// The next whitespace-separated word of `rest`, consumed; empty at the end.
std::string_view next_word(std::string_view& rest) {
  rest = trim(rest);
  std::size_t n = 0;
  while (n < rest.size() && !is_space(rest[n])) ++n;
  const std::string_view word = rest.substr(0, n);
  rest.remove_prefix(n);
  return word;
}

// A real number, whole word, finite and within kMaxValue; an error text otherwise.
std::optional<std::string> parse_value(std::string_view word, float& out) {
  if (word.size() > 1 && word[0] == '+' && word[1] != '-') word.remove_prefix(1);  // from_chars has no '+'
  double d = 0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), d);
  if (ec == std::errc::result_out_of_range) return "the value " + std::string(word) + " is over 1e30";
  if (ec != std::errc() || end != word.data() + word.size())
    return "the number '" + std::string(word.substr(0, 40)) + "' cannot be read";
  if (!std::isfinite(d)) return "the value " + std::string(word) + " is not finite";
  if (std::fabs(d) > kMaxValue) return "the value " + std::string(word) + " is over 1e30";
  out = static_cast<float>(d);
  return std::nullopt;
}

// out.size() values; the first `required` must be there, the others default to 0.
Error parse_values(std::string_view rest, std::span<float> out, std::size_t required, std::string_view name,
                   const Line& line) {
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::string_view word = next_word(rest);
    if (word.empty()) {
      if (i < required) return syntax(name, line, "expected " + std::to_string(required) + " numbers");
      out[i] = 0.0f;
      continue;
    }
    if (auto what = parse_value(word, out[i])) return syntax(name, line, std::move(*what));
  }
  return std::nullopt;  // further words (v's w or colours, vt's w) are ignored
}

// One index of a corner: 1-based, or negative counting back from the last of `count` defined.
std::optional<std::string> resolve(std::string_view word, std::size_t count, const char* kind, int32_t& out) {
  int64_t raw = 0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), raw);
  if (ec != std::errc() || end != word.data() + word.size())
    return "the index '" + std::string(word.substr(0, 40)) + "' cannot be read";
  if (raw == 0) return std::string(kind) + " index 0 (OBJ indices start at 1)";
  const int64_t n = static_cast<int64_t>(count);
  const int64_t i = raw > 0 ? raw - 1 : n + raw;
  if (i < 0 || i >= n || i > INT32_MAX)
    return std::string(kind) + " index " + std::string(word) + " is out of range (" + std::to_string(count) + " " +
           kind + " defined above)";
  out = static_cast<int32_t>(i);
  return std::nullopt;
}

// `v`, `v/vt`, `v//vn` or `v/vt/vn`.
std::optional<std::string> parse_corner(std::string_view word, const ObjText& obj, Corner& c) {
  const std::size_t a = word.find('/');
  const std::size_t b = a == std::string_view::npos ? a : word.find('/', a + 1);
  if (b != std::string_view::npos && word.find('/', b + 1) != std::string_view::npos)
    return "the corner '" + std::string(word.substr(0, 40)) + "' cannot be read";
  const std::string_view v = word.substr(0, a);
  const std::string_view vt = a == std::string_view::npos ? std::string_view() : word.substr(a + 1, b - a - 1);
  const std::string_view vn = b == std::string_view::npos ? std::string_view() : word.substr(b + 1);
  c = {};
  if (auto what = resolve(v, obj.v.size(), "v", c.v)) return what;
  if (!vt.empty())
    if (auto what = resolve(vt, obj.vt.size(), "vt", c.vt)) return what;
  if (!vn.empty())
    if (auto what = resolve(vn, obj.vn.size(), "vn", c.vn)) return what;
  return std::nullopt;
}

// An `f` line, fanned (0, i, i+1). Triangles past kMaxTriangles are counted, not kept.
Error parse_face(std::string_view rest, std::string_view name, const Line& line, ObjText& obj) {
  std::vector<Corner> corners;
  for (std::string_view word = next_word(rest); !word.empty(); word = next_word(rest)) {
    Corner c;
    if (auto what = parse_corner(word, obj, c)) return syntax(name, line, std::move(*what));
    corners.push_back(c);
  }
  if (corners.size() < 3)
    return syntax(name, line, "a face of " + std::to_string(corners.size()) + " corners (at least 3)");
  const auto face = static_cast<uint32_t>(obj.face_offset.size());
  obj.face_offset.push_back(line.offset);
  for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
    if (++obj.triangles > kMaxTriangles) continue;
    obj.corners.insert(obj.corners.end(), {corners[0], corners[i], corners[i + 1]});
    obj.tri_face.push_back(face);
  }
  return std::nullopt;
}

Error parse_line(const Line& line, std::string_view name, ObjText& obj) {
  std::string_view rest = line.text;
  const std::string_view keyword = next_word(rest);
  std::array<float, 3> x{};
  if (keyword == "v" || keyword == "vn") {
    if (Error e = parse_values(rest, x, 3, name, line)) return e;
    (keyword == "v" ? obj.v : obj.vn).push_back({x[0], x[1], x[2]});
  } else if (keyword == "vt") {
    if (Error e = parse_values(rest, std::span(x).first(2), 1, name, line)) return e;
    obj.vt.push_back({x[0], x[1]});
  } else if (keyword == "f") {
    return parse_face(rest, name, line, obj);
  } else if (keyword == "mtllib" && !obj.mtllib) {
    obj.mtllib = std::string(trim(rest));  // the whole rest: names with spaces are common
  }
  return std::nullopt;
}

Error parse_obj(std::string_view text, std::string_view name, ObjText& obj) {
  Line line;
  for (std::size_t at = 0; at < text.size();) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    std::string_view t = text.substr(at, end - at);
    t = t.substr(0, t.find('#'));
    line = {t, at, line.number + 1};
    at = end + 1;
    if (Error e = parse_line(line, name, obj)) return e;
  }
  if (obj.triangles > kMaxTriangles)
    return over_limit("triangles in " + std::string(name), obj.triangles, kMaxTriangles);
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// The first frame's corners welded into vertices.
struct CornerHash {
  std::size_t operator()(const Corner& c) const {
    const auto h = std::hash<uint64_t>{};
    return h((static_cast<uint64_t>(static_cast<uint32_t>(c.v)) << 32) ^ static_cast<uint32_t>(c.vt)) ^
           (h(static_cast<uint32_t>(c.vn)) * 0x9E3779B97F4A7C15ull);
  }
};

struct Welded {
  std::vector<Corner> vertices;     // one per distinct corner, in order of first use
  std::vector<uint32_t> first_use;  // per vertex: the corner that introduced it
  std::vector<uint32_t> indices;    // per corner
};

Welded weld(const std::vector<Corner>& corners) {
  Welded w;
  std::unordered_map<Corner, uint32_t, CornerHash> seen;
  w.indices.reserve(corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const auto [it, added] = seen.try_emplace(corners[i], static_cast<uint32_t>(w.vertices.size()));
    if (added) {
      w.vertices.push_back(corners[i]);
      w.first_use.push_back(static_cast<uint32_t>(i));
    }
    w.indices.push_back(it->second);
  }
  return w;
}

bool every_corner_has_normal(const std::vector<Corner>& corners) {
  for (const Corner& c : corners)
    if (c.vn < 0) return false;
  return true;
}

// ---------------------------------------------------------------------------------------------
// glTF axes (x, y, z) = scale * Quake (y, z, x), as write_obj writes them (gltf_direction).

FloatFrame frame_of(const ObjText& obj, const Welded& w, bool normals, float scale, std::string_view name) {
  FloatFrame f;
  f.name = std::string(name);
  f.positions.reserve(w.vertices.size());
  for (const Corner& c : w.vertices) f.positions.push_back(quake_direction(obj.v[c.v]) / scale);
  if (!normals) return f;
  // Each frame's own vn index (Blender numbers every frame's normals anew): the one at the
  // vertex's first corner in this frame.
  f.normals.reserve(w.vertices.size());
  for (std::size_t i = 0; i < w.vertices.size(); ++i)
    f.normals.push_back(detail::normalize_or(quake_direction(obj.vn[obj.corners[w.first_use[i]].vn]), glm::vec3(0.0f)));
  return f;
}

// OBJ's texture origin is the bottom-left, an ImportedMesh's the top-left.
std::vector<glm::vec2> texcoords_of(const ObjText& obj, const Welded& w) {
  std::vector<glm::vec2> out;
  out.reserve(w.vertices.size());
  for (const Corner& c : w.vertices)
    out.push_back(c.vt < 0 ? glm::vec2(0.0f) : glm::vec2(obj.vt[c.vt].x, 1.0f - obj.vt[c.vt].y));
  return out;
}

// ---------------------------------------------------------------------------------------------
// A later frame against the first: the same v count, triangles corner for corner, texcoords.
uint64_t face_offset_of(const ObjText& obj, std::size_t triangle) {
  return triangle < obj.tri_face.size() ? obj.face_offset[obj.tri_face[triangle]] : 0;
}

// What the MD2 shares between frames: each corner's position and texcoord index. The normal's
// index may differ (Blender's exporter numbers each frame's normals anew); only whether there is one must not.
bool same_shared(const Corner& a, const Corner& b) { return a.v == b.v && a.vt == b.vt && (a.vn < 0) == (b.vn < 0); }

Error compare_faces(const ObjText& first, const ObjText& obj, std::string_view name) {
  const std::size_t n = std::min(first.corners.size(), obj.corners.size());
  for (std::size_t i = 0; i < n; ++i)
    if (!same_shared(first.corners[i], obj.corners[i])) return mismatch(name, face_offset_of(obj, i / 3), "its faces");
  if (first.corners.size() != obj.corners.size()) return mismatch(name, face_offset_of(obj, n / 3), "its faces");
  return std::nullopt;
}

// Texcoords compare within 1e-5 (a 25th of a texel on a 4096 skin): exporters recompute them.
Error compare_texcoords(const ObjText& first, const ObjText& obj, const Welded& w, std::string_view name) {
  for (std::size_t i = 0; i < w.vertices.size(); ++i) {
    const int32_t t = w.vertices[i].vt;
    if (t < 0) continue;
    const glm::vec2 d = glm::abs(first.vt[t] - obj.vt[t]);
    if (d.x > 1e-5f || d.y > 1e-5f) return mismatch(name, face_offset_of(obj, w.first_use[i] / 3), "its texcoords");
  }
  return std::nullopt;
}

Error compare(const ObjText& first, const ObjText& obj, const Welded& w, std::string_view name) {
  if (obj.v.size() != first.v.size()) return mismatch(name, 0, "its count of v lines");
  if (Error e = compare_faces(first, obj, name)) return e;
  return compare_texcoords(first, obj, w, name);
}

// ---------------------------------------------------------------------------------------------
// "run_0000.obj" -> "run": the file name without folders, extension, frame number and the
// separator before it.
std::string clip_name(std::string_view name) {
  const std::size_t slash = name.find_last_of("/\\");
  if (slash != std::string_view::npos) name.remove_prefix(slash + 1);
  if (const std::size_t dot = name.rfind('.'); dot != std::string_view::npos && dot > 0) name = name.substr(0, dot);
  const std::string_view stem = frame_stem(name);
  if (stem.size() != name.size()) {
    name = stem;
    while (!name.empty() && (name.back() == '_' || name.back() == '-' || name.back() == '.' || name.back() == ' '))
      name.remove_suffix(1);
  }
  return name.empty() ? std::string("frame") : std::string(name);
}

std::string_view name_at(std::span<const std::string_view> names, std::size_t i) {
  return i < names.size() ? names[i] : std::string_view("(unnamed OBJ)");
}

// The first frame: parsed, welded, checked against the bounds.
Error read_first(std::string_view text, std::string_view name, const ImportOptions& options, ObjText& obj, Welded& w) {
  if (Error e = parse_obj(text, name, obj)) return e;
  if (obj.corners.empty()) return diagnostic(Code::IMPORT_NO_GEOMETRY, 0, {": " + std::string(name) + " has no faces"});
  w = weld(obj.corners);
  if (w.vertices.size() > options.max_vertices) return over_limit("vertices", w.vertices.size(), options.max_vertices);
  return std::nullopt;
}

Error import_frames(std::span<const std::string_view> frames, std::span<const std::string_view> names,
                    const ImportOptions& options, ImportedMesh& mesh) {
  ObjText first;
  Welded w;
  if (Error e = read_first(frames[0], name_at(names, 0), options, first, w)) return e;
  const bool normals = every_corner_has_normal(first.corners);  // a later frame repeats the vn pattern
  mesh.texcoords = texcoords_of(first, w);
  mesh.indices = w.indices;
  mesh.image_name = first.mtllib.value_or("");
  mesh.frames.push_back(frame_of(first, w, normals, options.scale, name_at(names, 0)));
  for (std::size_t i = 1; i < frames.size(); ++i) {
    ObjText obj;
    if (Error e = parse_obj(frames[i], name_at(names, i), obj)) return e;
    if (Error e = compare(first, obj, w, name_at(names, i))) return e;
    mesh.frames.push_back(frame_of(obj, w, normals, options.scale, name_at(names, i)));
  }
  return std::nullopt;
}

}  // namespace

ImportResult import_obj_sequence(std::span<const std::string_view> frames, std::span<const std::string_view> names,
                                 const ImportOptions& options) {
  ImportResult r;
  if (frames.empty()) {
    r.diagnostics.push_back(diagnostic(Code::IMPORT_NO_GEOMETRY, 0, {": no OBJ files were given"}));
    return r;
  }
  if (frames.size() > options.max_frames) {
    r.diagnostics.push_back(over_limit("frames", frames.size(), options.max_frames));
    return r;
  }
  if (!(options.scale > 0.0f) || !std::isfinite(options.scale)) {
    r.diagnostics.push_back(diagnostic(Code::IMPORT_UNSUPPORTED, 0, {"a scale of 0 or less", "the options"}));
    return r;
  }
  ImportedMesh mesh;
  if (Error e = import_frames(frames, names, options, mesh)) {
    r.diagnostics.push_back(std::move(*e));
    return r;
  }
  mesh.clips.push_back({clip_name(name_at(names, 0)), 0, static_cast<uint32_t>(frames.size() - 1), options.fps, true});
  r.mesh = std::move(mesh);
  return r;
}

}  // namespace md2
