// id's Quake 2 3.21 as data: id-Software/Quake-2 at 372afde. ref_gl/gl_model.c and
// ref_soft/r_model.c's Mod_LoadAliasModel are the same statement for statement: the version,
// one Hunk_Alloc(ofs_end) in a 2 MiB hunk (Mod_ForName's Hunk_Begin(0x200000)), six count
// checks, then each section copied from the file buffer (exactly the file's length, no check)
// to the same offset in the hunk block (ofs_end rounded up to 32 bytes, no check either). A
// refusal is an ERR_DROP to the console; a hunk overflow is fatal (the game quits). The
// renderers differ in what they draw from: ref_gl the glcmds, ref_soft the triangles.
#include "engine_rules.hpp"

namespace md2::detail {
namespace {

using enum EngineOutcome;

constexpr int32_t kMaxSkins = 32;         // qfiles.h MAX_MD2SKINS
constexpr int64_t kAliasHunk = 0x200000;  // gl_model.c / r_model.c Mod_ForName: Hunk_Begin
constexpr int32_t kSoftMaxVerts = 2002;   // r_alias.c R_AliasPreparePoints: finalverts[2003], aligned
constexpr const char* kLoad = "ref_gl/gl_model.c, ref_soft/r_model.c Mod_LoadAliasModel";

const EngineRule kLoader[] = {
    {"ident_past_file", "ref_gl/gl_model.c Mod_ForName", undefined, "file shorter than 4 bytes", "",
     id_family::ident_past_file},
    {"not_idp2", "ref_gl/gl_model.c Mod_ForName", refuses, "ident not IDP2", "Mod_NumForName: unknown fileid for NAME",
     [](const EngineFacts& f) { return when(f.h.ident != kIdent, "Mod_NumForName: unknown fileid"); }},
    {"version_past_file", kLoad, undefined, "file shorter than 8 bytes", "", id_family::version_past_file},
    {"bad_version", kLoad, refuses, "version != 8", "NAME has wrong version number (V should be 8)",
     id_family::bad_version},
    {"header_past_file", kLoad, undefined, "file shorter than the 68-byte header", "", id_family::header_past_file},
    {"hunk_round_overflow", "linux/q_shlinux.c, win32/q_shwin.c Hunk_Alloc", undefined,
     "ofs_end > 0x7FFFFFE0 (size + 31 overflows an int)", "",
     [](const EngineFacts& f) {
       return when(f.h.ofs_end > 0x7FFFFFE0,
                   "Hunk_Alloc's (ofs_end + 31) & ~31 overflows an int (ofs_end " + num(f.h.ofs_end) + ")");
     }},
    {"hunk_overflow", "linux/q_shlinux.c, win32/q_shwin.c Hunk_Alloc", refuses, "ofs_end > 0x200000 (the alias hunk)",
     "Hunk_Alloc overflow (fatal)",
     [](const EngineFacts& f) {
       return when(f.h.ofs_end > kAliasHunk,
                   "Hunk_Alloc overflow: ofs_end " + num(f.h.ofs_end) + " > 2097152 (fatal: the game quits)");
     }},
    {"hunk_block_empty", "linux/q_shlinux.c Hunk_Alloc", undefined, "ofs_end <= 0", "",
     [](const EngineFacts& f) {
       return when(f.h.ofs_end <= 0, "Hunk_Alloc(" + num(f.h.ofs_end) + "): every byte is written outside the block");
     }},
    {"header_past_block", kLoad, undefined, "ofs_end <= 64 (the header is written past the block)", "",
     id_family::header_past_block},
    {"skin_too_tall", kLoad, refuses, "skinheight > MAX_LBM_HEIGHT (480)", "model NAME has a skin taller than 480",
     id_family::skin_too_tall},
    {"no_vertices", kLoad, refuses, "num_xyz <= 0", "model NAME has no vertices", id_family::no_vertices},
    {"too_many_vertices", kLoad, refuses, "num_xyz > MAX_VERTS (2048)", "model NAME has too many vertices",
     id_family::too_many_vertices},
    {"no_st", kLoad, refuses, "num_st <= 0", "model NAME has no st vertices", id_family::no_st},
    {"no_triangles", kLoad, refuses, "num_tris <= 0", "model NAME has no triangles", id_family::no_triangles},
    {"no_frames", kLoad, refuses, "num_frames <= 0", "model NAME has no frames", id_family::no_frames},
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
    {"skins_negative", kLoad, undefined, "num_skins < 0", "", id_family::skins_negative},
    {"skins_copy", kLoad, undefined, "skins section outside the file or the hunk block", "",
     [](const EngineFacts& f) { return copy_outside(f, skins_extent(f.h, f.h.num_skins), "skin names"); }},
    {"skins_array_overflow", "ref_gl/gl_model.c Mod_LoadAliasModel (mod->skins[MAX_MD2SKINS])", undefined,
     "num_skins > MAX_MD2SKINS (32)", "",
     [](const EngineFacts& f) {
       return when(f.h.num_skins > kMaxSkins,
                   "num_skins " + num(f.h.num_skins) + " writes past mod->skins[32] into the next model");
     }},
    {"skin_name_past_block", "ref_gl/gl_image.c GL_FindImage, ref_soft/r_image.c R_FindImage", undefined,
     "a skin name with no NUL in its 64 bytes nor in the rest of the hunk block", "",
     [](const EngineFacts& f) {
       return when(f.skins_known && f.first_unterminated_skin >= 0 && f.skin_name_past_block,
                   "strlen of skin " + num(f.first_unterminated_skin) + "'s name runs past the end of the hunk block");
     }},
    {"skin_name_unterminated", "ref_gl/gl_image.c GL_FindImage, ref_soft/r_image.c R_FindImage", loads_changed,
     "a skin name with no NUL in its 64 bytes (it runs on to the next NUL in the hunk block)", "",
     [](const EngineFacts& f) {
       return when(f.skins_known && f.first_unterminated_skin >= 0,
                   "skin " + num(f.first_unterminated_skin) +
                       "'s name runs on past its 64 bytes to the next NUL (another name is looked up)");
     }},
};

// ref_gl draws the glcmds alone (gl_mesh.c GL_DrawAliasFrameLerp), walking them from
// ofs_glcmds until a 0 count whatever num_glcmds says.
constexpr const char* kGlDraw = "ref_gl/gl_mesh.c GL_DrawAliasFrameLerp";
const EngineRule kGl[] = {
    {"glcmds_none", kGlDraw, draws_nothing, "num_glcmds <= 0, or the first count is 0", "",
     [](const EngineFacts& f) { return when(f.h.num_glcmds <= 0 || f.glcmds_empty, "no glcmds: draws nothing"); }},
    {"glcmds_unterminated", kGlDraw, undefined, "no 0 count within num_glcmds ints", "",
     id_family::glcmds_unterminated},
    {"glcmd_index", kGlDraw, undefined, "a glcmd vertex index < 0 or >= num_xyz", "", id_family::glcmd_index},
    {"normal_index_shell", "ref_gl/gl_mesh.c GL_LerpVerts", loads_changed, "a vertex normal index >= 162", "",
     id_family::normal_index_shell},
};

// ref_soft draws the triangles (r_alias.c R_AliasPreparePoints) into a stack array of 2003
// vertices, lit through r_avertexnormals for every vertex; it never reads the glcmds.
const EngineRule kSoft[] = {
    {"finalverts_overflow", "ref_soft/r_alias.c R_AliasPreparePoints", undefined,
     "num_xyz > 2002 (finalverts[2003], aligned to 32 bytes)", "",
     [](const EngineFacts& f) {
       return when(f.h.num_xyz > kSoftMaxVerts,
                   "num_xyz " + num(f.h.num_xyz) + " overflows the 2002-vertex stack array finalverts");
     }},
    {"tri_index", "ref_soft/r_alias.c R_AliasPreparePoints", undefined,
     "a triangle index_xyz outside 0..num_xyz-1 or index_st outside 0..num_st-1", "",
     [](const EngineFacts& f) {
       return when(f.tris_known && f.tris_xyz_past_num_xyz + f.tris_st_past_num_st > 0,
                   "triangles with an index past num_xyz or num_st read and write outside finalverts / st");
     }},
    {"normal_index", "ref_soft/r_alias.c R_AliasTransformFinalVerts", undefined, "a vertex normal index >= 162", "",
     id_family::normal_index_soft},
    {"frame_not_finite", "ref_soft/r_alias.c R_AliasProjectAndClipTestFinalVert", undefined,
     "a frame scale or translate not finite", "",
     [](const EngineFacts& f) {
       return when(!f.frames_finite, "a non-finite scale or translate is converted to int");
     }},
    {"st_outside_skin", "ref_soft/r_polyse.c (texel address, unclamped)", undefined,
     "an st pair outside [0, skinwidth] x [0, skinheight] (the header's size standing for the image's)", "",
     [](const EngineFacts& f) {
       return when(f.st_outside_skin > 0,
                   num(f.st_outside_skin) + " st pairs outside the skin are read as texels outside it");
     }},
    {"no_skins", "ref_soft/r_alias.c R_AliasSetupSkin, R_AliasDrawModel", draws_nothing,
     "num_skins 0 (and no skin given by the entity, as players have)", "R_AliasDrawModel NAME: NULL skin found",
     id_family::no_skins},
};

}  // namespace

EngineLimits quake2_limits() {
  EngineLimits l;
  l.max_xyz = kSoftMaxVerts;  // below MAX_VERTS (2048), which ref_gl allows
  l.max_skin_height = id_family::kMaxLbmHeight;
  l.max_file = kAliasHunk;
  return l;
}

std::span<const EngineTable> quake2_tables() {
  static const char* version = "id-Software/Quake-2 372afde (3.21)";
  static const EngineTable tables[] = {
      {"quake2", "gl", version, kLoad, join({kLoader, kGl})},
      {"quake2", "soft", version, kLoad, join({kLoader, kSoft})},
  };
  return tables;
}

}  // namespace md2::detail
