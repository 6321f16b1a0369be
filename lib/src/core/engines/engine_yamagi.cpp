// Yamagi Quake II's MD2 loader and renderers as data: yquake2/yquake2 at 69599f5 (2026-08-08).
// Every renderer (gl1, gl3, soft) loads through one Mod_LoadMD2
// (src/client/refresh/files/models.c), which copies each section into a hunk block of ofs_end
// bytes at the same offset it has in the file and checks only ofs_end against the file. A
// refusal prints one line and the caller drops to the console ("Mod_ForName: Failed to load").
// The renderers differ in what they draw from: gl1 and gl3 walk the glcmds, soft the triangles.
#include <algorithm>

#include "engine_rules.hpp"

namespace md2::detail {
namespace {

using enum EngineOutcome;

constexpr int32_t kMaxSkins = 32;  // files.h MAX_MD2SKINS
constexpr const char* kLoad = "src/client/refresh/files/models.c Mod_LoadMD2";

int64_t skins_kept(const Header& h) { return std::min(h.num_skins, kMaxSkins); }
// A section copied over header bytes 20..23 writes the file's num_skins back over the clamp.
bool covers_num_skins(const Extent& e) { return e.begin < 24 && e.end > 20; }

const EngineRule kLoader[] = {
    {"ident_past_file", "src/client/refresh/gl1/gl1_model.c Mod_ForName", undefined, "file shorter than 4 bytes", "",
     id_family::ident_past_file},
    {"not_idp2", "src/client/refresh/gl1/gl1_model.c Mod_ForName", refuses, "ident not IDP2",
     "Mod_ForName: unknown fileid for NAME",
     [](const EngineFacts& f) { return when(f.h.ident != kIdent, "Mod_ForName: unknown fileid"); }},
    {"version_past_file", kLoad, undefined, "file shorter than 8 bytes", "", id_family::version_past_file},
    {"bad_version", kLoad, refuses, "version != 8", "Mod_LoadMD2: NAME has wrong version number (V should be 8)",
     id_family::bad_version},
    {"header_past_file", kLoad, undefined, "file shorter than the 68-byte header", "", id_family::header_past_file},
    {"ofs_end_out_of_file", kLoad, refuses, "ofs_end < 0 or ofs_end > file length",
     "Mod_LoadMD2: model NAME file size(N) too small, should be OFS_END",
     [](const EngineFacts& f) {
       return when(f.h.ofs_end < 0 || static_cast<uint64_t>(f.h.ofs_end) > f.size,
                   "file size(" + num(static_cast<int64_t>(f.size)) + ") too small, should be " + num(f.h.ofs_end));
     }},
    {"header_past_block", kLoad, undefined, "ofs_end <= 64 (the header is written past the block)", "",
     id_family::header_past_block},
    {"skin_too_tall", kLoad, refuses, "skinheight > MAX_LBM_HEIGHT (480)",
     "Mod_LoadMD2: model NAME has a skin taller than 480", id_family::skin_too_tall},
    {"no_vertices", kLoad, refuses, "num_xyz <= 0", "Mod_LoadMD2: model NAME has no vertices", id_family::no_vertices},
    {"too_many_vertices", kLoad, refuses, "num_xyz > MAX_VERTS (2048)", "Mod_LoadMD2: model NAME has too many vertices",
     id_family::too_many_vertices},
    {"no_st", kLoad, refuses, "num_st <= 0", "Mod_LoadMD2: model NAME has no st vertices", id_family::no_st},
    {"no_tris", kLoad, refuses, "num_tris <= 0", "Mod_LoadMD2: model NAME has no triangles", id_family::no_triangles},
    {"no_frames", kLoad, refuses, "num_frames <= 0", "Mod_LoadMD2: model NAME has no frames", id_family::no_frames},
    {"too_many_skins", kLoad, loads_changed, "num_skins > MAX_MD2SKINS (32)",
     "NAME has too many skins (N > 32), extra sprites will be ignored",
     [](const EngineFacts& f) {
       return when(f.h.num_skins > kMaxSkins,
                   "num_skins " + num(f.h.num_skins) + " cut to 32 (too many skins, extra sprites will be ignored)");
     }},
    {"st_copy", kLoad, undefined, "st section outside the file or the hunk block (ofs_end rounded up to 32)", "",
     id_family::st_copy},
    {"tris_copy", kLoad, undefined, "tris section outside the file or the hunk block", "", id_family::tris_copy},
    {"frames_copy", kLoad, undefined,
     "a frame (ofs_frames + i * framesize, 40 + 4 * num_xyz bytes) outside the file or the hunk block", "",
     id_family::frames_copy},
    {"frames_overlap", kLoad, loads_changed, "framesize < 40 + 4 * num_xyz (never checked; the stride)", "",
     id_family::frames_overlap},
    {"glcmds_copy", kLoad, undefined, "num_glcmds > 0 and the glcmds outside the file or the hunk block", "",
     id_family::glcmds_copy},
    {"glcmds_last_read", kLoad, undefined,
     "the int at ofs_glcmds + 4 * (num_glcmds - 1) outside the file or the hunk block", "",
     [](const EngineFacts& f) {
       const Extent last{f.h.ofs_glcmds + 4 * (int64_t{f.h.num_glcmds} - 1),
                         f.h.ofs_glcmds + 4 * int64_t{f.h.num_glcmds}};
       return when(!within(last, std::min<int64_t>(hunk_block(f.h), static_cast<int64_t>(f.size))),
                   "reads its last glcmd at " + num(last.begin) + ", outside the hunk block");
     }},
    {"glcmds_last_nonzero", kLoad, loads, "the last glcmd int is not 0",
     "Mod_LoadMD2: Entity NAME has possible last element issues with N verts.",
     [](const EngineFacts& f) {
       return when(f.h.num_glcmds > 0 && f.glcmds_known && !f.glcmds_terminated, "warns: possible last element issues");
     }},
    {"skins_negative", kLoad, undefined, "num_skins < 0", "", id_family::skins_negative},
    {"skins_copy", kLoad, undefined, "skins section (at most 32 names) outside the file or the hunk block", "",
     [](const EngineFacts& f) { return copy_outside(f, skins_extent(f.h, skins_kept(f.h)), "skin names"); }},
    {"skins_clamp_undone", kLoad, undefined,
     "num_skins > 32 and st, tris, a frame or glcmds copied over header bytes 20..23", "",
     [](const EngineFacts& f) {
       const Header& h = f.h;
       const bool over = covers_num_skins(st_extent(h)) || covers_num_skins(tris_extent(h)) ||
                         covers_num_skins(frames_extent(h)) || (h.num_glcmds > 0 && covers_num_skins(glcmds_extent(h)));
       return when(h.num_skins > kMaxSkins && over,
                   "a section copied over num_skins undoes the cut to 32: skins[32] is written past its end");
     }},
    {"skin_name_past_block", "src/common/shared/shared.c Q_strlcpy (from R_FindImage)", undefined,
     "a skin name with no NUL in its 64 bytes nor in the rest of the hunk block", "",
     [](const EngineFacts& f) {
       return when(
           f.skins_known && f.first_unterminated_skin >= 0 && f.first_unterminated_skin < kMaxSkins &&
               f.skin_name_past_block,
           "Q_strlcpy of skin " + num(f.first_unterminated_skin) + "'s name runs past the end of the hunk block");
     }},
    {"skin_name_unterminated", "src/common/shared/shared.c Q_strlcpy (from R_FindImage)", loads_changed,
     "a skin name with no NUL in its 64 bytes (it runs on to the next NUL in the hunk block)", "",
     [](const EngineFacts& f) {
       return when(f.skins_known && f.first_unterminated_skin >= 0 && f.first_unterminated_skin < kMaxSkins,
                   "skin " + num(f.first_unterminated_skin) +
                       "'s name runs on past its 64 bytes to the next NUL (another name is looked up)");
     }},
};

// gl1 and gl3 draw from the glcmds alone (R_DrawAliasFrameLerp / DrawAliasFrameLerp), walking
// them until a 0 count whatever num_glcmds says.
const EngineRule kGlDraw[] = {
    {"glcmds_none", "src/client/refresh/gl1/gl1_mesh.c R_DrawAliasFrameLerp", draws_nothing,
     "num_glcmds 0, or the first count is 0", "",
     [](const EngineFacts& f) {
       return when(f.h.num_glcmds == 0 || (f.glcmds_known && f.glcmds_empty), "no glcmds: draws nothing");
     }},
    {"glcmds_unterminated", "src/client/refresh/gl1/gl1_mesh.c R_DrawAliasFrameLerp", undefined,
     "no 0 count within num_glcmds ints", "", id_family::glcmds_unterminated},
    {"glcmd_index", "src/client/refresh/gl1/gl1_mesh.c R_DrawAliasFrameLerp", undefined,
     "a glcmd vertex index < 0 or >= num_xyz", "", id_family::glcmd_index},
    {"normal_index_shell", "src/client/refresh/gl1/gl1_mesh.c R_LerpVerts", loads_changed,
     "a vertex normal index >= 162", "", id_family::normal_index_shell},
};

const EngineRule kGl1Draw[] = {
    {"glcmd_count_gl1", "src/client/refresh/gl1/gl1_buffer.c R_SetBufferIndices", undefined,
     "a strip or fan of 1 vertex, or more than MAX_VERTICES (16384)", "",
     [](const EngineFacts& f) {
       return when(f.glcmd_count_one || f.glcmd_max_count > 16384,
                   f.glcmd_count_one ? "a one-vertex strip or fan runs R_SetBufferIndices past its index buffer"
                                     : "a glcmd of " + num(f.glcmd_max_count) + " vertices overflows gl_buf (16384)");
     }},
};

const EngineRule kGl3Draw[] = {
    {"glcmd_count_gl3", "src/client/refresh/gl3/gl3_mesh.c DrawAliasFrameLerp", undefined,
     "a strip or fan of more than 65536 vertices", "",
     [](const EngineFacts& f) {
       return when(f.glcmd_max_count > 65536,
                   "a glcmd of " + num(f.glcmd_max_count) + " vertices: its GLushort loop never ends");
     }},
};

// soft draws the triangles (R_AliasPreparePoints) with st scaled by the skin size.
const EngineRule kSoftDraw[] = {
    {"tri_index_soft", "src/client/refresh/soft/sw_alias.c R_AliasPreparePoints", undefined,
     "a triangle index_xyz outside 0..num_xyz-1 or index_st outside 0..num_st-1", "",
     [](const EngineFacts& f) {
       const uint32_t n = f.tris_xyz_past_num_xyz + f.tris_st_past_num_st;
       return when(f.tris_known && n > 0,
                   "triangles with an index past num_xyz or num_st read and write outside finalverts / st");
     }},
    {"skin_size_soft", "src/client/refresh/soft/sw_alias.c R_AliasSetupSkin", undefined,
     "skinwidth <= 0 or skinheight <= 0", "",
     [](const EngineFacts& f) {
       return when(f.h.skinwidth <= 0 || f.h.skinheight <= 0,
                   "divides by skin size " + num(f.h.skinwidth) + "x" + num(f.h.skinheight));
     }},
    {"st_outside_skin_soft", "src/client/refresh/soft/sw_alias.c R_AliasPreparePoints, sw_polyset.c R_ProcessLeftEdge",
     undefined, "an st pair outside [0, skinwidth] x [0, skinheight]", "",
     [](const EngineFacts& f) {
       return when(f.st_outside_skin > 0,
                   num(f.st_outside_skin) + " st pairs outside the skin are read as texels outside it (unclamped)");
     }},
    {"normal_index_soft", "src/client/refresh/soft/sw_alias.c R_AliasTransformFinalVerts", undefined,
     "a vertex normal index >= 162", "", id_family::normal_index_soft},
    {"no_skins_soft", "src/client/refresh/soft/sw_alias.c R_AliasSetupSkin, R_DrawAliasModel", draws_nothing,
     "num_skins 0 (and no skin given by the entity, as players have)", "R_DrawAliasModel NAME: NULL skin found",
     id_family::no_skins},
};

}  // namespace

EngineLimits yamagi_limits() {
  EngineLimits l;
  l.max_xyz = id_family::kMaxVerts;
  l.max_skin_height = id_family::kMaxLbmHeight;
  return l;
}

std::span<const EngineTable> yamagi_tables() {
  static const char* version = "yquake2/yquake2 69599f5 (2026-08-08)";
  static const EngineTable tables[] = {
      {"yamagi", "gl1", version, kLoad, join({kLoader, kGlDraw, kGl1Draw})},
      {"yamagi", "gl3", version, kLoad, join({kLoader, kGlDraw, kGl3Draw})},
      {"yamagi", "soft", version, kLoad, join({kLoader, kSoftDraw})},
  };
  return tables;
}

}  // namespace md2::detail
