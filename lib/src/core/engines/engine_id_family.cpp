// The checks id's Mod_LoadAliasModel and Yamagi's Mod_LoadMD2 (its descendant) make in the same
// words, and the draws their GL and software renderers share: one function each, named in both
// engines' tables (engine_quake2.cpp, engine_yamagi.cpp), which give each its own source.
#include "engine_rules.hpp"

namespace md2::detail::id_family {

std::optional<std::string> ident_past_file(const EngineFacts& f) {
  return when(f.size < 4, "reads the ident past the end of the file");
}

std::optional<std::string> version_past_file(const EngineFacts& f) {
  return when(f.size < 8, "reads the version past the end of the file");
}

std::optional<std::string> bad_version(const EngineFacts& f) {
  return when(f.h.version != kVersion, "has wrong version number (" + num(f.h.version) + " should be 8)");
}

std::optional<std::string> header_past_file(const EngineFacts& f) {
  return when(f.size < kHeaderSize, "reads the header past the end of the file");
}

std::optional<std::string> header_past_block(const EngineFacts& f) {
  return when(hunk_block(f.h) < static_cast<int64_t>(kHeaderSize),
              "writes the 68-byte header into a " + num(hunk_block(f.h)) + "-byte hunk block");
}

std::optional<std::string> skin_too_tall(const EngineFacts& f) {
  return when(f.h.skinheight > kMaxLbmHeight, "has a skin taller than 480");
}

std::optional<std::string> no_vertices(const EngineFacts& f) { return when(f.h.num_xyz <= 0, "has no vertices"); }

std::optional<std::string> too_many_vertices(const EngineFacts& f) {
  return when(f.h.num_xyz > kMaxVerts, "has too many vertices (" + num(f.h.num_xyz) + " > 2048)");
}

std::optional<std::string> no_st(const EngineFacts& f) { return when(f.h.num_st <= 0, "has no st vertices"); }

std::optional<std::string> no_triangles(const EngineFacts& f) { return when(f.h.num_tris <= 0, "has no triangles"); }

std::optional<std::string> no_frames(const EngineFacts& f) { return when(f.h.num_frames <= 0, "has no frames"); }

std::optional<std::string> st_copy(const EngineFacts& f) { return copy_outside(f, st_extent(f.h), "st"); }

std::optional<std::string> tris_copy(const EngineFacts& f) { return copy_outside(f, tris_extent(f.h), "triangles"); }

std::optional<std::string> frames_copy(const EngineFacts& f) { return copy_outside(f, frames_extent(f.h), "frames"); }

std::optional<std::string> frames_overlap(const EngineFacts& f) {
  const int64_t need = 40 + int64_t{4} * f.h.num_xyz;
  return when(f.h.framesize < need && f.h.num_frames > 1,
              "framesize " + num(f.h.framesize) + " < " + num(need) + ": frames overlap and are read garbled");
}

std::optional<std::string> glcmds_copy(const EngineFacts& f) {
  return f.h.num_glcmds > 0 ? copy_outside(f, glcmds_extent(f.h), "glcmds") : std::nullopt;
}

std::optional<std::string> skins_negative(const EngineFacts& f) {
  return when(f.h.num_skins < 0, "memcpy of num_skins * 64 < 0 bytes of skin names");
}

std::optional<std::string> glcmds_unterminated(const EngineFacts& f) {
  return when(!f.glcmds_terminated, "the glcmd walk runs past num_glcmds (no 0 count)");
}

std::optional<std::string> glcmd_index(const EngineFacts& f) {
  return when(f.glcmd_negative_index || f.glcmd_max_index >= f.h.num_xyz,
              "a glcmd vertex index outside 0.." + num(int64_t{f.h.num_xyz} - 1) + " reads past s_lerped / the frame");
}

std::optional<std::string> normal_index_shell(const EngineFacts& f) {
  return when(f.bad_normals > 0,
              num(static_cast<int64_t>(f.bad_normals)) +
                  " normal indices >= 162: lit from the shadedots padding; read past r_avertexnormals[162] "
                  "when drawn with a powerup shell");
}

std::optional<std::string> normal_index_soft(const EngineFacts& f) {
  return when(f.bad_normals > 0,
              num(static_cast<int64_t>(f.bad_normals)) + " normal indices >= 162 read past r_avertexnormals[162]");
}

std::optional<std::string> no_skins(const EngineFacts& f) {
  return when(f.h.num_skins == 0 && !f.entity_skin,
              "no skins: NULL skin found, draws nothing (unless the entity names a skin, as players do)");
}

}  // namespace md2::detail::id_family
