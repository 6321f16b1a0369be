// The engines' MD2 loaders as data: what each rule looks at (EngineFacts, gathered once from the
// raw bytes with bounded reads) and one table of rules per engine renderer, in the order its
// loader checks them. Not part of the public API; engines.cpp evaluates the tables.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>
#include <initializer_list>

#include "md2/core.hpp"

namespace md2::detail {

// A section as an engine computes it from the header: [ofs, ofs + count * size) in 64 bits,
// with the int32 fields taken as the engine's C code takes them (signed in id's and Yamagi's
// dmdl_t, unsigned in q2pro's dmd2header_t).
struct Extent {
  int64_t begin = 0, end = 0;
  bool inside(uint64_t size) const { return begin >= 0 && end >= begin && static_cast<uint64_t>(end) <= size; }
};

// What the rules look at. Content facts are gathered only where the engines could read them
// from the file; a rule that needs one checks its *_known flag (an earlier rule in every table
// handles the case where it is not known).
struct EngineFacts {
  std::span<const std::byte> bytes;
  uint64_t size = 0;
  Header h{};                                                       // zero beyond the end of a short file
  uint64_t u(int32_t v) const { return static_cast<uint32_t>(v); }  // as a uint32_t field reads

  // Triangles, when ofs_tris >= 0 and the section lies in the file: those with an index_xyz >=
  // num_xyz or an index_st >= num_st (uint16 compares; q2pro drops them), the distinct (index_xyz,
  // s, t) corners of the others (q2pro's remap: st compared by value), and how many triangles
  // index past MAX_VERTS or past num_st (which id's software renderer reads without a check).
  bool tris_known = false;
  uint32_t bad_tris = 0, good_tris = 0, unique_corners = 0;
  uint32_t tris_xyz_past_num_xyz = 0, tris_st_past_num_st = 0;

  // The glcmd list as the GL renderers walk it from ofs_glcmds (when it lies in the file): it
  // ends at a 0 count; each vertex is s, t (floats) and an int index into the lerped vertices.
  bool glcmds_known = false;
  bool glcmds_terminated = false;  // a 0 count within num_glcmds ints
  int64_t glcmd_max_index = -1;    // the largest index the walk met (before it stopped)
  bool glcmd_negative_index = false;
  uint32_t glcmd_vertices = 0;   // vertices drawn before the terminator
  bool glcmds_empty = false;     // the first count is 0: nothing is drawn
  int64_t glcmd_max_count = 0;   // the largest |count| met
  bool glcmd_count_one = false;  // a strip or fan of one vertex

  // Normal indices >= 162 in the frames' vertices (when the frames lie in the file), over every
  // vertex and over those q2pro reads (the good triangles' corners).
  bool frames_known = false;
  uint64_t bad_normals = 0;
  bool frames_finite = true;  // every scale and translate finite

  // st pairs outside [0, skinwidth] x [0, skinheight] (when the st section lies in the file).
  bool st_known = false;
  uint32_t st_outside_skin = 0;

  // Skin names (when the section lies in the file): the first with no NUL in its 64 bytes.
  bool skins_known = false;
  int64_t first_unterminated_skin = -1;
  bool skin_name_past_block = false;  // its strlen finds no NUL in id's / Yamagi's hunk block

  bool entity_skin = false;  // EngineScene: the entity gives the skin (a player's body)
};

EngineFacts gather_engine_facts(std::span<const std::byte> bytes);

// The bytes a loader copies for each section, [begin, end) as it computes them (64 bits, so
// nothing wraps). Frames run from ofs_frames by framesize, which may be negative, and each
// copies 40 + 4 * num_xyz bytes.
Extent st_extent(const Header& h);
Extent tris_extent(const Header& h);
Extent glcmds_extent(const Header& h);
Extent skins_extent(const Header& h, int64_t num_skins);
Extent frames_extent(const Header& h);
// begin >= 0 and end <= limit.
inline bool within(const Extent& e, int64_t limit) { return e.begin >= 0 && e.end <= limit; }
std::string shown(const Extent& e);  // "[begin, end)"

// id's and Yamagi's loaders copy each section from the file buffer (exactly the file) to the
// same offset of one hunk block of ofs_end bytes, which Hunk_Alloc rounds up to 32.
int64_t hunk_block(const Header& h);
// Why such a copy is undefined (a read outside the file, a write outside the block), if it is.
std::optional<std::string> copy_outside(const EngineFacts& f, const Extent& e, const char* what);

// One rule: when `check` returns a reason, the rule applies. `outcome` is what it alone makes
// the engine do; refuses, undefined and draws_nothing end loading (later rules are not reached).
struct EngineRule {
  std::string_view id;
  std::string_view source;  // file and function (and line) at the pinned commit
  EngineOutcome outcome;
  std::string_view condition;  // for the docs, in header-field terms
  std::string_view message;    // what the engine prints, for the docs ("" when silent)
  std::optional<std::string> (*check)(const EngineFacts&);
};

struct EngineTable {
  std::string_view engine, renderer, version, loader;
  std::vector<EngineRule> rules;
};
// Rule lists that renderers of one engine share, joined in loader order.
std::vector<EngineRule> join(std::initializer_list<std::span<const EngineRule>> parts);

// Evaluates one table: its rules in order until one ends loading (engines.cpp).
EngineVerdict evaluate(const EngineTable& t, const EngineFacts& f);

// The checks id's and Yamagi's tables share (engine_id_family.cpp), one function each.
namespace id_family {
inline constexpr int32_t kMaxVerts = 2048, kMaxLbmHeight = 480;  // qfiles.h MAX_VERTS, MAX_LBM_HEIGHT
std::optional<std::string> ident_past_file(const EngineFacts& f);
std::optional<std::string> version_past_file(const EngineFacts& f);
std::optional<std::string> bad_version(const EngineFacts& f);
std::optional<std::string> header_past_file(const EngineFacts& f);
std::optional<std::string> header_past_block(const EngineFacts& f);
std::optional<std::string> skin_too_tall(const EngineFacts& f);
std::optional<std::string> no_vertices(const EngineFacts& f);
std::optional<std::string> too_many_vertices(const EngineFacts& f);
std::optional<std::string> no_st(const EngineFacts& f);
std::optional<std::string> no_triangles(const EngineFacts& f);
std::optional<std::string> no_frames(const EngineFacts& f);
std::optional<std::string> st_copy(const EngineFacts& f);
std::optional<std::string> tris_copy(const EngineFacts& f);
std::optional<std::string> frames_copy(const EngineFacts& f);
std::optional<std::string> frames_overlap(const EngineFacts& f);
std::optional<std::string> glcmds_copy(const EngineFacts& f);
std::optional<std::string> skins_negative(const EngineFacts& f);
std::optional<std::string> glcmds_unterminated(const EngineFacts& f);
std::optional<std::string> glcmd_index(const EngineFacts& f);
std::optional<std::string> normal_index_shell(const EngineFacts& f);
std::optional<std::string> normal_index_soft(const EngineFacts& f);
std::optional<std::string> no_skins(const EngineFacts& f);
}  // namespace id_family

std::span<const EngineTable> quake2_tables();  // id 3.21: ref_gl, ref_soft
std::span<const EngineTable> yamagi_tables();
std::span<const EngineTable> q2pro_tables();  // GPU lerp and CPU (legacy) pipelines
// Each engine's limits (md2::EngineLimits), from the constants its table checks.
EngineLimits quake2_limits();
EngineLimits yamagi_limits();
EngineLimits q2pro_limits();

// Shared by the tables.
inline std::string num(int64_t v) { return std::to_string(v); }
std::optional<std::string> when(bool applies, std::string reason);

}  // namespace md2::detail
