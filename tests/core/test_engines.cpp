// The engine verdicts, rule by rule: for every rule of every engine's table a file built here
// sits just inside the rule (it does not apply) and one just outside (it applies and, when it
// ends loading, decides the verdict). Each case names the engine source line it follows.
#include <algorithm>
#include <functional>
#include <set>

#include <gtest/gtest.h>

#include "core/engines/engine_rules.hpp"  // internal: each renderer's table on its own
#include "support/helpers.hpp"

namespace {

using namespace md2test;
using md2::EngineOutcome;
namespace F = md2::field;

using Mutation = std::function<void(Bytes&)>;

struct RuleCase {
  std::string_view engine, rule, follows;
  Mutation inside, outside;
  std::function<Bytes()> base = [] { return md2::encode(tiny_model()); };
  std::string_view renderer = {};  // only that renderer's table; empty: every table with the rule
};

int32_t at(const Bytes& b, uint64_t field) { return get_i32(b, static_cast<std::size_t>(field)); }
void set(Bytes& b, uint64_t field, int32_t v) { put_i32(b, static_cast<std::size_t>(field), v); }
int32_t size32(const Bytes& b) { return static_cast<int32_t>(b.size()); }
Mutation field_is(uint64_t field, int32_t v) {
  return [=](Bytes& b) { set(b, field, v); };
}
Mutation truncate_to(std::size_t n) {
  return [=](Bytes& b) { b.resize(n); };
}
Mutation nothing() {
  return [](Bytes&) {};
}
// The section at `ofs_field` moved so that it ends `past` bytes after the end of the file.
Mutation section_ends_past(uint64_t ofs_field, int32_t length, int32_t past) {
  return [=](Bytes& b) { set(b, ofs_field, size32(b) - length + past); };
}
// First triangle's first xyz index, first st pair, first vertex normal, first glcmd index.
std::size_t tri0(const Bytes& b) { return static_cast<std::size_t>(at(b, F::ofs_tris)); }
std::size_t st0(const Bytes& b) { return static_cast<std::size_t>(at(b, F::ofs_st)); }
std::size_t normal0(const Bytes& b) { return static_cast<std::size_t>(at(b, F::ofs_frames)) + 40 + 3; }
std::size_t glcmd0(const Bytes& b) { return static_cast<std::size_t>(at(b, F::ofs_glcmds)); }

// tiny_model() with its skins, its triangles or its frames replaced.
md2::Model tiny_with(std::function<void(md2::Model&)> change) {
  md2::Model m = tiny_model();
  change(m);
  return m;
}
// n triangles over the same three vertices, each corner with its own st pair: 3n distinct
// (index_xyz, s, t) corners, as q2pro's remap counts them; `frames` frames.
md2::Model corners_model(int n, int frames) {
  md2::Model m = tiny_model();
  m.skinwidth = m.skinheight = 256;
  m.st.clear();
  m.tris.clear();
  for (int i = 0; i < 3 * n; ++i) m.st.push_back({static_cast<int16_t>(i % 256), static_cast<int16_t>(i / 256)});
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<uint16_t>(3 * i);
    m.tris.push_back({{0, 2, 1}, {k, static_cast<uint16_t>(k + 2), static_cast<uint16_t>(k + 1)}});
  }
  m.frames.resize(static_cast<std::size_t>(frames), m.frames[0]);
  m.glcmds = md2::make_glcmds(m);
  return m;
}
md2::Model xyz_model(uint32_t n) {  // n vertices, the first triangle only
  return tiny_with([n](md2::Model& m) {
    m.num_xyz = n;
    for (md2::Frame& f : m.frames) f.verts.resize(n, f.verts[0]);
  });
}
md2::Model strip_model(std::size_t verts) {  // one glcmd strip of `verts` vertices
  return tiny_with([verts](md2::Model& m) {
    md2::GlCmd c;
    for (std::size_t i = 0; i < verts; ++i) c.verts.push_back({0.0f, 0.0f, static_cast<uint32_t>(i % 3)});
    m.glcmds = {c};
  });
}
// The skin names moved to the end of the file: `names` names of 64 bytes, the last one 64
// letters with no NUL when `unterminated`. When `ends_on_block` the file (and ofs_end) ends on
// a multiple of 32, so the hunk block ends with the last name and has no zero slack after it.
Mutation skins_at_end(int names, bool unterminated, bool ends_on_block = false) {
  return [=](Bytes& b) {
    while (b.size() % 32 != 0) b.push_back(std::byte{0});
    if (!ends_on_block) b.resize(b.size() + 4);
    const int32_t ofs = size32(b);
    for (int i = 0; i < names; ++i) {
      Bytes name(64, std::byte{0});
      const bool last = i == names - 1;
      for (std::size_t k = 0; k < (last && unterminated ? 64u : 6u); ++k) name[k] = std::byte{'a'};
      b.insert(b.end(), name.begin(), name.end());
    }
    set(b, F::ofs_skins, ofs);
    set(b, F::num_skins, names);
    set(b, F::ofs_end, size32(b));
  };
}

std::vector<RuleCase> q2pro_cases() {
  return {
      {"q2pro", "file_too_large", "src/common/files.c:1873 FS_LoadFileEx (MAX_LOADFILE)",
       [](Bytes& b) { b.resize(0x8001000); }, [](Bytes& b) { b.resize(0x8001001); }},
      {"q2pro", "file_too_small", "models.c:343 MOD_LoadMD2", truncate_to(68), truncate_to(67)},
      {"q2pro", "unknown_format", "models.c:352 MOD_LoadMD2", field_is(F::version, 8), field_is(F::version, 9)},
      {"q2pro", "unknown_format", "models.c:350 MOD_LoadMD2 (ident)", nothing(), field_is(F::ident, 0x33504449)},
      {"q2pro", "empty_model", "models.c:356 MOD_LoadMD2 (num_st < 3)", field_is(F::num_st, 3), field_is(F::num_st, 2)},
      {"q2pro", "empty_model", "models.c:356 MOD_LoadMD2 (num_xyz < 3)", field_is(F::num_xyz, 3),
       field_is(F::num_xyz, 2)},
      {"q2pro", "empty_model", "models.c:356 MOD_LoadMD2 (num_tris < 1)", field_is(F::num_tris, 1),
       field_is(F::num_tris, 0)},
      {"q2pro", "empty_model", "models.c:356 MOD_LoadMD2 (num_frames < 1)", field_is(F::num_frames, 1),
       field_is(F::num_frames, 0)},
      {"q2pro", "too_many_tris", "models.c:268 (TESS_MAX_INDICES / 3)", field_is(F::num_tris, 6144),
       field_is(F::num_tris, 6145)},
      {"q2pro", "too_many_tris", "models.c:268 (uint32: a negative count is huge)", nothing(),
       field_is(F::num_tris, -1)},
      {"q2pro", "too_many_st", "models.c:269 (INT_MAX / 4)", field_is(F::num_st, 536870911),
       field_is(F::num_st, 536870912)},
      {"q2pro", "too_many_xyz", "models.c:270 (MD2_MAX_VERTS)", field_is(F::num_xyz, 2048), field_is(F::num_xyz, 2049)},
      {"q2pro", "too_many_frames", "models.c:271 (MD2_MAX_FRAMES)", field_is(F::num_frames, 1024),
       field_is(F::num_frames, 1025)},
      {"q2pro", "too_many_skins", "models.c:272 (MD2_MAX_SKINS)", field_is(F::num_skins, 32),
       field_is(F::num_skins, 33)},
      {"q2pro", "frame_size_small", "models.c:274", field_is(F::framesize, 52), field_is(F::framesize, 51)},
      {"q2pro", "frame_size_big", "models.c:275 (MD2_MAX_FRAMESIZE)", field_is(F::framesize, 8232),
       field_is(F::framesize, 8233)},
      {"q2pro", "tris_bounds", "models.c:277", section_ends_past(F::ofs_tris, 12, 0),
       section_ends_past(F::ofs_tris, 12, 2)},
      {"q2pro", "st_bounds", "models.c:278", section_ends_past(F::ofs_st, 12, 0), section_ends_past(F::ofs_st, 12, 2)},
      {"q2pro", "frames_bounds", "models.c:279", section_ends_past(F::ofs_frames, 104, 0),
       section_ends_past(F::ofs_frames, 104, 4)},
      {"q2pro", "skins_bounds", "models.c:280 (checked with no skins)",
       [](Bytes& b) { set(b, F::num_skins, 0), set(b, F::ofs_skins, size32(b)); },
       [](Bytes& b) { set(b, F::num_skins, 0), set(b, F::ofs_skins, size32(b) + 1); }},
      {"q2pro", "tris_align", "models.c:282", nothing(), [](Bytes& b) { set(b, F::ofs_tris, at(b, F::ofs_tris) + 1); }},
      {"q2pro", "st_align", "models.c:283", nothing(), [](Bytes& b) { set(b, F::ofs_st, at(b, F::ofs_st) + 1); }},
      {"q2pro", "frames_align", "models.c:284", nothing(),
       [](Bytes& b) { set(b, F::ofs_frames, at(b, F::ofs_frames) + 2); }},
      {"q2pro", "frame_size_align", "models.c:285", field_is(F::framesize, 52), field_is(F::framesize, 54)},
      {"q2pro", "skin_width", "models.c:287 (MAX_TEXTURE_SIZE)", field_is(F::skinwidth, 8192),
       field_is(F::skinwidth, 8193)},
      {"q2pro", "skin_width", "models.c:287", field_is(F::skinwidth, 1), field_is(F::skinwidth, 0)},
      {"q2pro", "skin_height", "models.c:288 (MAX_TEXTURE_SIZE)", field_is(F::skinheight, 8192),
       field_is(F::skinheight, 8193)},
      {"q2pro", "drop_bad_tris", "models.c:377 MOD_LoadMD2", [](Bytes& b) { put_u16(b, tri0(b), 2); },
       [](Bytes& b) { put_u16(b, tri0(b), 3); },
       [] { return md2::encode(tiny_with([](md2::Model& m) {
              m.tris.push_back({{0, 1, 2}, {0, 1, 2}});
            })); }},
      {"q2pro", "too_few_indices", "models.c:390 MOD_LoadMD2", [](Bytes& b) { put_u16(b, tri0(b) + 6, 2); },
       [](Bytes& b) { put_u16(b, tri0(b) + 6, 3); }},
      {"q2pro", "too_many_verts", "models.c:420 MOD_LoadMD2 (TESS_MAX_VERTICES)",
       [](Bytes& b) { set(b, F::num_tris, 2048); }, nothing(),
       [] { return md2::encode(corners_model(2049, 1)); }},  // 6144 / 6147 corners
      // GPU lerp: 8 * corners * frames + 8 * corners, each rounded to 64, within MOD_MAXSIZE_GPU
      // (16 MiB). 2049 corners: 1022 frames take 16,769,088 bytes, 1023 take 16,785,472.
      {"q2pro", "out_of_memory", "models.c:302 MOD_AllocMesh (MOD_MAXSIZE_GPU)",
       [](Bytes& b) { set(b, F::num_frames, 1022); }, nothing(), [] { return md2::encode(corners_model(683, 1023)); },
       "gpu"},
      // Legacy: every allocation on one 8 MiB hunk: 508 frames take 8,374,400 bytes, 509 take
      // 8,390,848 (mesh 64, frames 52 each, vertices, tcoords, indices, one skin 64 + 64).
      {"q2pro", "out_of_memory", "models.c:302 MOD_AllocMesh (MOD_MAXSIZE_CPU)",
       [](Bytes& b) { set(b, F::num_frames, 508); }, nothing(), [] { return md2::encode(corners_model(683, 509)); },
       "cpu"},
      {"q2pro", "skin_name_unterminated", "models.c:458 MOD_LoadMD2 (Q_memccpy)", skins_at_end(1, false),
       skins_at_end(1, true)},
      {"q2pro", "bad_normal_index", "models.c:499 MOD_LoadMD2 (NUMVERTEXNORMALS)",
       [](Bytes& b) { put_u8(b, normal0(b), 161); }, [](Bytes& b) { put_u8(b, normal0(b), 162); }},
      {"q2pro", "glcmds_not_read", "models.c (num_glcmds, ofs_glcmds, ofs_end never read)", nothing(),
       field_is(F::ofs_end, 100000)},
      {"q2pro", "glcmds_not_read", "models.c (glcmds never read)", nothing(),
       [](Bytes& b) { put_i32(b, glcmd0(b) + 12, 7); }},
  };
}

// Cases that id's and Yamagi's loaders share (the same checks in the same words), named once.
std::vector<RuleCase> id_family_cases(std::string_view e) {
  return {
      {e, "ident_past_file", "Mod_ForName: LittleLong(*(unsigned *)buf)", truncate_to(4), truncate_to(3)},
      {e, "not_idp2", "Mod_ForName: unknown fileid", nothing(), field_is(F::ident, 0x33504449)},
      {e, "version_past_file", "Mod_Load*: pinmodel->version", [](Bytes& b) { b.resize(8); }, truncate_to(7)},
      {e, "bad_version", "Mod_Load*: version != ALIAS_VERSION", field_is(F::version, 8), field_is(F::version, 7)},
      {e, "header_past_file", "Mod_Load*: the header copy", truncate_to(68), truncate_to(67)},
      {e, "header_past_block", "Hunk_Alloc(ofs_end), rounded to 32", field_is(F::ofs_end, 65),
       field_is(F::ofs_end, 64)},
      {e, "skin_too_tall", "Mod_Load*: skinheight > MAX_LBM_HEIGHT", field_is(F::skinheight, 480),
       field_is(F::skinheight, 481)},
      {e, "no_vertices", "Mod_Load*: num_xyz <= 0", field_is(F::num_xyz, 1), field_is(F::num_xyz, 0)},
      {e, "too_many_vertices", "Mod_Load*: num_xyz > MAX_VERTS", field_is(F::num_xyz, 2048),
       field_is(F::num_xyz, 2049)},
      {e, "no_st", "Mod_Load*: num_st <= 0", field_is(F::num_st, 1), field_is(F::num_st, 0)},
      {e, e == "quake2" ? "no_triangles" : "no_tris", "Mod_Load*: num_tris <= 0", field_is(F::num_tris, 1),
       field_is(F::num_tris, 0)},
      {e, "no_frames", "Mod_Load*: num_frames <= 0", field_is(F::num_frames, 1), field_is(F::num_frames, 0)},
      {e, "st_copy", "Mod_Load*: the st loop (file)", section_ends_past(F::ofs_st, 12, 0),
       section_ends_past(F::ofs_st, 12, 2)},
      {e, "st_copy", "Mod_Load*: the st loop (hunk block)", field_is(F::ofs_end, 129), field_is(F::ofs_end, 128)},
      {e, "tris_copy", "Mod_Load*: the triangle loop", section_ends_past(F::ofs_tris, 12, 0),
       section_ends_past(F::ofs_tris, 12, 2)},
      {e, "frames_copy", "Mod_Load*: the frame loop", section_ends_past(F::ofs_frames, 104, 0),
       section_ends_past(F::ofs_frames, 104, 4)},
      {e, "frames_copy", "Mod_Load*: the frame loop (framesize as the stride)", field_is(F::framesize, 52),
       [](Bytes& b) { set(b, F::framesize, at(b, F::ofs_end)); }},
      {e, "frames_overlap", "Mod_Load*: framesize never checked", field_is(F::framesize, 52),
       field_is(F::framesize, 48)},
      {e, "glcmds_copy", "Mod_Load*: the glcmd loop", section_ends_past(F::ofs_glcmds, 44, 0),
       section_ends_past(F::ofs_glcmds, 44, 4)},
      {e, "skins_negative", "Mod_Load*: memcpy(num_skins * MAX_SKINNAME)", field_is(F::num_skins, 0),
       field_is(F::num_skins, -1)},
      {e, "skins_copy", "Mod_Load*: memcpy of the skin names", section_ends_past(F::ofs_skins, 64, 0),
       section_ends_past(F::ofs_skins, 64, 4)},
      {e, "skin_name_unterminated", "FindImage: strlen / Q_strlcpy of the name", nothing(),
       [](Bytes& b) { std::fill(b.begin() + 68, b.begin() + 132, std::byte{'a'}); }},  // st (0, 0) follows: a NUL
      {e, "skin_name_past_block", "FindImage: the name's NUL in the hunk block", skins_at_end(1, true),
       skins_at_end(1, true, true)},
      {e, "glcmds_none", "R_DrawAliasFrameLerp: if (!count) break", nothing(),
       [](Bytes& b) { put_i32(b, glcmd0(b), 0); }},
      {e, "glcmds_none", "R_DrawAliasFrameLerp (num_glcmds 0)", nothing(), field_is(F::num_glcmds, 0)},
      {e, "glcmds_unterminated", "R_DrawAliasFrameLerp: the walk ignores num_glcmds", nothing(),
       [](Bytes& b) { set(b, F::num_glcmds, at(b, F::num_glcmds) - 1); }},
      {e, "glcmd_index", "R_DrawAliasFrameLerp: s_lerped[order[2]]", [](Bytes& b) { put_i32(b, glcmd0(b) + 12, 2); },
       [](Bytes& b) { put_i32(b, glcmd0(b) + 12, 3); }},
      {e, "glcmd_index", "R_DrawAliasFrameLerp: s_lerped[order[2]] (negative)", nothing(),
       [](Bytes& b) { put_i32(b, glcmd0(b) + 12, -1); }},
      {e, "normal_index_shell", "LerpVerts: r_avertexnormals[lightnormalindex] with a shell",
       [](Bytes& b) { put_u8(b, normal0(b), 161); }, [](Bytes& b) { put_u8(b, normal0(b), 162); }},
  };
}

std::vector<RuleCase> quake2_cases() {
  std::vector<RuleCase> c = id_family_cases("quake2");
  const std::vector<RuleCase> own = {
      {"quake2", "hunk_round_overflow", "q_shlinux.c:40 Hunk_Alloc: (size + 31) & ~31",
       field_is(F::ofs_end, 0x7FFFFFE0), field_is(F::ofs_end, 0x7FFFFFE1)},
      {"quake2", "hunk_overflow", "q_shlinux.c:41 Hunk_Alloc (Hunk_Begin(0x200000))", field_is(F::ofs_end, 0x200000),
       field_is(F::ofs_end, 0x200001)},
      {"quake2", "hunk_block_empty", "q_shlinux.c:40 Hunk_Alloc", field_is(F::ofs_end, 1), field_is(F::ofs_end, 0)},
      {"quake2", "skins_array_overflow", "gl_model.c:1034 mod->skins[i] (MAX_MD2SKINS)", skins_at_end(32, false),
       skins_at_end(33, false)},
      {"quake2", "finalverts_overflow", "r_alias.c:255 R_AliasPreparePoints (finalverts)",
       [](Bytes& b) { b = md2::encode(xyz_model(2002)); }, [](Bytes& b) { b = md2::encode(xyz_model(2003)); }},
      {"quake2", "tri_index", "r_alias.c:289 R_AliasPreparePoints (index_xyz)",
       [](Bytes& b) { put_u16(b, tri0(b), 2); }, [](Bytes& b) { put_u16(b, tri0(b), 3); }},
      {"quake2", "tri_index", "r_alias.c:297 R_AliasPreparePoints (index_st)",
       [](Bytes& b) { put_u16(b, tri0(b) + 6, 2); }, [](Bytes& b) { put_u16(b, tri0(b) + 6, 3); }},
      {"quake2", "normal_index", "r_alias.c:764 R_AliasTransformFinalVerts",
       [](Bytes& b) { put_u8(b, normal0(b), 161); }, [](Bytes& b) { put_u8(b, normal0(b), 255); }},
      {"quake2", "frame_not_finite", "r_alias.c:827 R_AliasProjectAndClipTestFinalVert",
       [](Bytes& b) { put_f32(b, static_cast<std::size_t>(at(b, F::ofs_frames)), 1e30f); },
       [](Bytes& b) {
         put_f32(b, static_cast<std::size_t>(at(b, F::ofs_frames)), std::numeric_limits<float>::infinity());
       }},
      {"quake2", "st_outside_skin", "r_polyse.c:1183 d_ptex (unclamped)", [](Bytes& b) { put_i16(b, st0(b), 8); },
       [](Bytes& b) { put_i16(b, st0(b), 9); }},
      {"quake2", "st_outside_skin", "r_polyse.c:1183 d_ptex (negative)", [](Bytes& b) { put_i16(b, st0(b), 0); },
       [](Bytes& b) { put_i16(b, st0(b), -1); }},
      {"quake2", "no_skins", "r_alias.c:855 R_AliasSetupSkin, 1092 NULL skin found", field_is(F::num_skins, 1),
       field_is(F::num_skins, 0)},
  };
  c.insert(c.end(), own.begin(), own.end());
  return c;
}

std::vector<RuleCase> yamagi_cases() {
  std::vector<RuleCase> c = id_family_cases("yamagi");
  const std::vector<RuleCase> own = {
      {"yamagi", "ofs_end_out_of_file", "models.c:59 Mod_LoadMD2", [](Bytes& b) { set(b, F::ofs_end, size32(b)); },
       [](Bytes& b) { set(b, F::ofs_end, size32(b) + 1); }},
      {"yamagi", "ofs_end_out_of_file", "models.c:59 Mod_LoadMD2 (negative)", field_is(F::ofs_end, 65),
       field_is(F::ofs_end, -1)},
      {"yamagi", "too_many_skins", "models.c:115 Mod_LoadMD2 (MAX_MD2SKINS)", skins_at_end(32, false),
       skins_at_end(33, false)},
      {"yamagi", "glcmds_last_read", "models.c:183 poutcmd[num_glcmds - 1]",
       [](Bytes& b) { set(b, F::num_glcmds, 0), set(b, F::ofs_glcmds, 4); },
       [](Bytes& b) { set(b, F::num_glcmds, 0), set(b, F::ofs_glcmds, 2); }},
      {"yamagi", "glcmds_last_nonzero", "models.c:183 Mod_LoadMD2", nothing(),
       [](Bytes& b) { set(b, F::num_glcmds, at(b, F::num_glcmds) - 1); }},
      {"yamagi", "skins_clamp_undone", "models.c:120 vs the st loop over header bytes 20..23",
       [](Bytes& b) { skins_at_end(33, false)(b), set(b, F::ofs_st, 24); },
       [](Bytes& b) { skins_at_end(33, false)(b), set(b, F::ofs_st, 20); }},
      {"yamagi", "glcmd_count_gl1", "gl1_buffer.c:357 R_SetBufferIndices (one vertex)",
       [](Bytes& b) { b = md2::encode(strip_model(2)); }, [](Bytes& b) { b = md2::encode(strip_model(1)); }},
      {"yamagi", "glcmd_count_gl1", "gl1_buffer.c:361 (MAX_VERTICES 16384)",
       [](Bytes& b) { b = md2::encode(strip_model(16384)); }, [](Bytes& b) { b = md2::encode(strip_model(16385)); }},
      {"yamagi", "glcmd_count_gl3", "gl3_mesh.c:278 DrawAliasFrameLerp (GLushort loop)",
       [](Bytes& b) { b = md2::encode(strip_model(65536)); }, [](Bytes& b) { b = md2::encode(strip_model(65537)); }},
      {"yamagi", "tri_index_soft", "sw_alias.c:271 R_AliasPreparePoints", [](Bytes& b) { put_u16(b, tri0(b), 2); },
       [](Bytes& b) { put_u16(b, tri0(b), 3); }},
      {"yamagi", "skin_size_soft", "sw_alias.c:550 R_AliasSetupSkin", field_is(F::skinwidth, 1),
       field_is(F::skinwidth, 0)},
      {"yamagi", "st_outside_skin_soft", "sw_alias.c:279, sw_polyset.c:785",
       [](Bytes& b) { put_i16(b, st0(b) + 2, 8); }, [](Bytes& b) { put_i16(b, st0(b) + 2, 9); }},
      {"yamagi", "normal_index_soft", "sw_alias.c:429 R_AliasTransformFinalVerts",
       [](Bytes& b) { put_u8(b, normal0(b), 161); }, [](Bytes& b) { put_u8(b, normal0(b), 162); }},
      {"yamagi", "no_skins_soft", "sw_alias.c:533 R_AliasSetupSkin, R_DrawAliasModel:792", field_is(F::num_skins, 1),
       field_is(F::num_skins, 0)},
  };
  c.insert(c.end(), own.begin(), own.end());
  return c;
}

std::vector<RuleCase> all_cases() {
  std::vector<RuleCase> all;
  for (auto make : {q2pro_cases, quake2_cases, yamagi_cases}) {
    std::vector<RuleCase> c = make();
    all.insert(all.end(), c.begin(), c.end());
  }
  return all;
}

std::span<const md2::detail::EngineTable> tables_of(std::string_view engine) {
  if (engine == "quake2") return md2::detail::quake2_tables();
  if (engine == "yamagi") return md2::detail::yamagi_tables();
  return md2::detail::q2pro_tables();
}

const md2::detail::EngineRule* rule_in(const md2::detail::EngineTable& t, std::string_view id) {
  for (const md2::detail::EngineRule& r : t.rules)
    if (r.id == id) return &r;
  return nullptr;
}

bool fired(const md2::EngineVerdict& v, std::string_view rule) {
  for (const md2::EngineFinding& f : v.findings)
    if (f.rule == rule) return true;
  return false;
}

TEST(Engines, TheBaseFileLoadsCleanInEveryRenderer) {
  const Bytes b = md2::encode(tiny_model());
  const md2::detail::EngineFacts f = md2::detail::gather_engine_facts(b);
  for (std::string_view e : {"quake2", "yamagi", "q2pro"})
    for (const md2::detail::EngineTable& t : tables_of(e)) {
      const md2::EngineVerdict v = md2::detail::evaluate(t, f);
      EXPECT_EQ(v.outcome, EngineOutcome::loads) << e << " " << t.renderer << ": " << v.reason;
      EXPECT_TRUE(v.findings.empty()) << e << " " << t.renderer << ": " << v.findings.front().rule;
    }
}

TEST(Engines, EveryRuleSitsJustInsideAndJustOutside) {
  for (const RuleCase& c : all_cases()) {
    SCOPED_TRACE(std::string(c.engine) + " " + std::string(c.rule) + " (" + std::string(c.follows) + ")");
    Bytes in = c.base(), out = c.base();
    c.inside(in);
    c.outside(out);
    const md2::detail::EngineFacts fin = md2::detail::gather_engine_facts(in),
                                   fout = md2::detail::gather_engine_facts(out);
    int tables = 0;
    ASSERT_NE(in, out);
    for (const md2::detail::EngineTable& t : tables_of(c.engine)) {
      const md2::detail::EngineRule* r = rule_in(t, c.rule);
      if (!r || (!c.renderer.empty() && t.renderer != c.renderer)) continue;
      ++tables;
      const md2::EngineVerdict vin = md2::detail::evaluate(t, fin), vout = md2::detail::evaluate(t, fout);
      EXPECT_FALSE(fired(vin, c.rule)) << t.renderer << ": inside, yet " << vin.reason;
      ASSERT_TRUE(fired(vout, c.rule)) << t.renderer << ": outside, yet " << md2::to_string(vout.outcome) << " "
                                       << vout.reason;
      if (ends_loading(r->outcome)) {
        EXPECT_EQ(vout.outcome, r->outcome) << t.renderer;
        EXPECT_EQ(vout.findings.back().rule, c.rule) << t.renderer << ": decided by " << vout.findings.back().rule;
      }
    }
    EXPECT_GT(tables, 0) << "no table of " << c.engine << " has the rule";
  }
}

TEST(Engines, EveryRuleOfEveryTableHasACase) {
  std::set<std::pair<std::string, std::string>> covered;
  for (const RuleCase& c : all_cases()) covered.insert({std::string(c.engine), std::string(c.rule)});
  for (std::string_view e : {"quake2", "yamagi", "q2pro"})
    for (const md2::detail::EngineTable& t : tables_of(e))
      for (const md2::detail::EngineRule& r : t.rules)
        EXPECT_TRUE(covered.count({std::string(e), std::string(r.id)}))
            << e << " " << t.renderer << ": " << r.id << " has no case";
}

// No skins at an offset past the end: id's and Yamagi's memcpy copies no bytes, so nothing is
// read outside the file and the model loads; q2pro checks the offset with no skins too.
TEST(EngineRules, AnEmptySkinsSectionPastTheEndReadsNothing) {
  Bytes b = md2::encode(tiny_with([](md2::Model& m) { m.skins.clear(); }));
  set(b, F::ofs_skins, size32(b) + 4);
  ASSERT_EQ(at(b, F::num_skins), 0);
  for (const md2::EngineVerdict& v : md2::judge_engines(b)) {
    for (const md2::EngineFinding& f : v.findings) EXPECT_NE(f.rule, "skins_copy") << v.engine << " " << v.renderer;
    if (v.engine == "q2pro")
      EXPECT_EQ(v.outcome, EngineOutcome::refuses) << v.reason;
    else
      EXPECT_TRUE(v.loads) << v.engine << " " << v.renderer << ": " << v.reason;
  }
}

// A player's body takes its skin from the entity (the client's info, the folder's skins): with
// none of its own, the software renderers still draw it when the scene says so, and only then.
TEST(EngineRules, ABodyWithNoSkinsIsDrawnWhenTheEntityGivesTheSkin) {
  const Bytes b = md2::encode(tiny_with([](md2::Model& m) { m.skins.clear(); }));
  const auto soft_outcome = [&](const md2::EngineScene& scene) {
    std::vector<std::string> out;
    for (const md2::EngineVerdict& v : md2::judge_engines(b, scene))
      out.push_back(std::string(v.engine) + " " + std::string(v.renderer) + " " +
                    std::string(md2::to_string(v.outcome)));
    return out;
  };
  const std::vector<std::string> alone = soft_outcome({});
  EXPECT_NE(std::find(alone.begin(), alone.end(), "quake2 soft draws_nothing"), alone.end())
      << ::testing::PrintToString(alone);
  EXPECT_NE(std::find(alone.begin(), alone.end(), "yamagi soft draws_nothing"), alone.end())
      << ::testing::PrintToString(alone);
  const std::vector<std::string> player = soft_outcome({.entity_skin = true});
  for (const std::string& v : player) EXPECT_TRUE(v.ends_with(" loads")) << v;
  const md2::DecodeResult d = md2::decode(b, {.scene = {.entity_skin = true}});
  for (const md2::EngineVerdict& v : d.engines)
    EXPECT_TRUE(v.draws()) << v.engine << " " << v.renderer << ": " << v.reason;
}

}  // namespace
