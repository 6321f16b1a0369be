// q2pro's MD2 loader as data: skullernet/q2pro at 3aa0d40 (2025-07-21), src/refresh/models.c,
// R_RegisterModel -> MOD_LoadMD2 -> MOD_ValidateMD2, in that order. Its header fields are
// uint32_t (inc/format/md2.h dmd2header_t), so a negative int32 is a huge count and fails the
// upper bound. Every refusal prints "Couldn't load NAME: MESSAGE" and the model is not
// registered (handle 0). It never reads num_glcmds, ofs_glcmds or ofs_end.
#include "engine_rules.hpp"

namespace md2::detail {
namespace {

using enum EngineOutcome;

constexpr uint64_t kMaxLoadFile = 0x8001000;                             // inc/common/files.h MAX_LOADFILE
constexpr uint32_t kTessMaxVertices = 6144;                              // src/refresh/gl.h TESS_MAX_VERTICES
constexpr uint32_t kTessMaxIndices = 18432;                              // src/refresh/gl.h TESS_MAX_INDICES
constexpr uint32_t kMaxVerts = 2048, kMaxFrames = 1024, kMaxSkins = 32;  // inc/format/md2.h
constexpr uint32_t kMaxFramesize = 44 + 4 * (kMaxVerts - 1);             // MD2_MAX_FRAMESIZE
constexpr uint32_t kMaxTextureSize = 8192;                               // src/refresh/images.h MAX_TEXTURE_SIZE
constexpr uint64_t kCpuHunk = 0x800000, kGpuHunk = 0x1000000;            // gl.h MOD_MAXSIZE_CPU / _GPU

uint64_t end_of(const EngineFacts& f, int32_t ofs, int32_t count, uint64_t item) {
  return uint64_t{f.u(ofs)} + uint64_t{f.u(count)} * item;
}
std::optional<std::string> bound(const EngineFacts& f, int32_t ofs, int32_t count, uint64_t item, const char* msg) {
  return when(end_of(f, ofs, count, item) > f.size, msg);
}
uint64_t round64(uint64_t n) { return (n + 63) / 64 * 64; }

// MOD_AllocMesh and MOD_LoadMD2's allocations, each rounded to the hunk's 64-byte alignment
// (src/unix/hunk.c Hunk_TryAlloc).
uint64_t vertex_bytes(const EngineFacts& f) {
  return round64(8ull * f.unique_corners * f.u(f.h.num_frames)) + round64(8ull * f.unique_corners);
}
uint64_t cpu_bytes(const EngineFacts& f) {
  const uint64_t skins = f.u(f.h.num_skins);
  return round64(56) + round64(52ull * f.u(f.h.num_frames)) + vertex_bytes(f) + round64(6ull * f.good_tris) +
         (skins ? round64(8 * skins) + round64(64 * skins) : 0);
}

constexpr const char* kLoad = "src/refresh/models.c MOD_LoadMD2";
constexpr const char* kValidate = "src/refresh/models.c MOD_ValidateMD2";

const EngineRule kHeader[] = {
    {"file_too_large", "src/common/files.c FS_LoadFileEx", refuses, "file longer than MAX_LOADFILE (134221824)",
     "File too large", [](const EngineFacts& f) { return when(f.size > kMaxLoadFile, "File too large"); }},
    {"file_too_small", "src/refresh/models.c R_RegisterModel, MOD_LoadMD2", refuses,
     "file shorter than the 68-byte header", "File too small",
     [](const EngineFacts& f) { return when(f.size < kHeaderSize, "File too small"); }},
    {"unknown_format", "src/refresh/models.c R_RegisterModel, MOD_LoadMD2", refuses,
     "ident not IDP2 (or IDP3/IDS2), or version != 8", "Unknown file format",
     [](const EngineFacts& f) { return when(f.h.ident != kIdent || f.h.version != kVersion, "Unknown file format"); }},
    {"empty_model", kLoad, draws_nothing, "num_tris < 1, num_st < 3, num_xyz < 3 or num_frames < 1 (unsigned)", "",
     [](const EngineFacts& f) {
       const Header& h = f.h;
       return when(h.num_tris == 0 || f.u(h.num_st) < 3 || f.u(h.num_xyz) < 3 || h.num_frames == 0,
                   "registered as an empty model (num_tris " + num(f.u(h.num_tris)) + ", num_st " + num(f.u(h.num_st)) +
                       ", num_xyz " + num(f.u(h.num_xyz)) + ", num_frames " + num(f.u(h.num_frames)) +
                       "): drawn as nothing, no error");
     }},
    {"too_many_tris", kValidate, refuses, "num_tris > TESS_MAX_INDICES / 3 (6144)", "Too many tris",
     [](const EngineFacts& f) { return when(f.u(f.h.num_tris) > kTessMaxIndices / 3, "Too many tris"); }},
    {"too_many_st", kValidate, refuses, "num_st > INT_MAX / 4", "Too many st",
     [](const EngineFacts& f) { return when(f.u(f.h.num_st) > 0x7FFFFFFFu / 4, "Too many st"); }},
    {"too_many_xyz", kValidate, refuses, "num_xyz > MD2_MAX_VERTS (2048)", "Too many xyz",
     [](const EngineFacts& f) { return when(f.u(f.h.num_xyz) > kMaxVerts, "Too many xyz"); }},
    {"too_many_frames", kValidate, refuses, "num_frames > MD2_MAX_FRAMES (1024)", "Too many frames",
     [](const EngineFacts& f) { return when(f.u(f.h.num_frames) > kMaxFrames, "Too many frames"); }},
    {"too_many_skins", kValidate, refuses, "num_skins > MD2_MAX_SKINS (32)", "Too many skins",
     [](const EngineFacts& f) { return when(f.u(f.h.num_skins) > kMaxSkins, "Too many skins"); }},
    {"frame_size_small", kValidate, refuses, "framesize < 40 + 4 * num_xyz", "Too small frame size",
     [](const EngineFacts& f) { return when(f.u(f.h.framesize) < 40 + 4 * f.u(f.h.num_xyz), "Too small frame size"); }},
    {"frame_size_big", kValidate, refuses, "framesize > MD2_MAX_FRAMESIZE (8232)", "Too big frame size",
     [](const EngineFacts& f) { return when(f.u(f.h.framesize) > kMaxFramesize, "Too big frame size"); }},
    {"tris_bounds", kValidate, refuses, "ofs_tris + 12 * num_tris > file length", "Bad tris offset",
     [](const EngineFacts& f) { return bound(f, f.h.ofs_tris, f.h.num_tris, 12, "Bad tris offset"); }},
    {"st_bounds", kValidate, refuses, "ofs_st + 4 * num_st > file length", "Bad st offset",
     [](const EngineFacts& f) { return bound(f, f.h.ofs_st, f.h.num_st, 4, "Bad st offset"); }},
    {"frames_bounds", kValidate, refuses, "ofs_frames + num_frames * framesize > file length", "Bad frames offset",
     [](const EngineFacts& f) {
       return bound(f, f.h.ofs_frames, f.h.num_frames, f.u(f.h.framesize), "Bad frames offset");
     }},
    {"skins_bounds", kValidate, refuses, "ofs_skins + 64 * num_skins > file length (checked with no skins too)",
     "Bad skins offset",
     [](const EngineFacts& f) { return bound(f, f.h.ofs_skins, f.h.num_skins, 64, "Bad skins offset"); }},
    {"tris_align", kValidate, refuses, "ofs_tris odd", "Odd tris offset",
     [](const EngineFacts& f) { return when(f.u(f.h.ofs_tris) % 2 != 0, "Odd tris offset"); }},
    {"st_align", kValidate, refuses, "ofs_st odd", "Odd st offset",
     [](const EngineFacts& f) { return when(f.u(f.h.ofs_st) % 2 != 0, "Odd st offset"); }},
    {"frames_align", kValidate, refuses, "ofs_frames not a multiple of 4", "Odd frames offset",
     [](const EngineFacts& f) { return when(f.u(f.h.ofs_frames) % 4 != 0, "Odd frames offset"); }},
    {"frame_size_align", kValidate, refuses, "framesize not a multiple of 4", "Odd frame size",
     [](const EngineFacts& f) { return when(f.u(f.h.framesize) % 4 != 0, "Odd frame size"); }},
    {"skin_width", kValidate, refuses, "skinwidth outside 1..MAX_TEXTURE_SIZE (8192)", "Bad skin width",
     [](const EngineFacts& f) {
       return when(f.u(f.h.skinwidth) < 1 || f.u(f.h.skinwidth) > kMaxTextureSize, "Bad skin width");
     }},
    {"skin_height", kValidate, refuses, "skinheight outside 1..MAX_TEXTURE_SIZE (8192)", "Bad skin height",
     [](const EngineFacts& f) {
       return when(f.u(f.h.skinheight) < 1 || f.u(f.h.skinheight) > kMaxTextureSize, "Bad skin height");
     }},
    {"drop_bad_tris", kLoad, loads_changed, "a triangle with index_xyz >= num_xyz or index_st >= num_st",
     "(developer only) NAME has N bad triangles",
     [](const EngineFacts& f) {
       return when(f.bad_tris > 0 && f.good_tris > 0,
                   "drops " + num(f.bad_tris) + " triangles with an index past num_xyz or num_st");
     }},
    {"too_few_indices", kLoad, refuses, "no triangle left after dropping those", "Too few valid indices",
     [](const EngineFacts& f) { return when(f.good_tris == 0, "Too few valid indices"); }},
    {"too_many_verts", kLoad, refuses, "more than TESS_MAX_VERTICES (6144) distinct (index_xyz, s, t) corners",
     "Too many verts",
     [](const EngineFacts& f) {
       return when(f.unique_corners > kTessMaxVertices,
                   "Too many verts (" + num(f.unique_corners) + " distinct corners > 6144)");
     }},
};

const EngineRule kTail[] = {
    {"skin_name_unterminated", kLoad, refuses, "a skin name with no NUL in its 64 bytes", "String truncation avoided",
     [](const EngineFacts& f) {
       return when(f.first_unterminated_skin >= 0,
                   "String truncation avoided (skin " + num(f.first_unterminated_skin) + ")");
     }},
    {"bad_normal_index", kLoad, loads_changed, "a vertex normal index >= 162", "",
     [](const EngineFacts& f) {
       return when(f.bad_normals > 0, num(f.bad_normals) + " vertex normals >= 162 become straight up");
     }},
    {"glcmds_not_read", kLoad, loads, "num_glcmds, ofs_glcmds and ofs_end are never read", "",
     [](const EngineFacts& f) {
       return when(!f.glcmds_known || !f.glcmds_terminated || f.glcmd_max_index >= f.h.num_xyz ||
                       f.glcmd_negative_index || f.h.ofs_end < 0 || f.u(f.h.ofs_end) > f.size,
                   "glcmds and ofs_end are bad but never read");
     }},
};

const EngineRule kGpuMemory[] = {
    {"out_of_memory", "src/refresh/models.c MOD_LoadMD2, MOD_AllocMesh", refuses,
     "GPU lerp: 8 * corners * num_frames + 8 * corners > MOD_MAXSIZE_GPU (16 MiB)", "Cannot allocate memory",
     [](const EngineFacts& f) {
       return when(vertex_bytes(f) > kGpuHunk, "Cannot allocate memory (" + num(static_cast<int64_t>(vertex_bytes(f))) +
                                                   " bytes of vertices > 16 MiB)");
     }},
};

const EngineRule kCpuMemory[] = {
    {"out_of_memory", "src/refresh/models.c MOD_LoadMD2, MOD_AllocMesh", refuses,
     "legacy pipeline: the model's allocations > MOD_MAXSIZE_CPU (8 MiB; about 8 * corners * num_frames)",
     "Cannot allocate memory",
     [](const EngineFacts& f) {
       return when(cpu_bytes(f) > kCpuHunk,
                   "Cannot allocate memory (" + num(static_cast<int64_t>(cpu_bytes(f))) + " bytes > 8 MiB)");
     }},
};

}  // namespace

// The two pipelines differ only in where the vertices go, so only in the memory rule.
EngineLimits q2pro_limits() {
  EngineLimits l;
  l.max_xyz = kMaxVerts;
  l.max_tris = kTessMaxIndices / 3;
  l.max_corners = kTessMaxVertices;
  l.max_frames = kMaxFrames;
  l.max_skin_width = l.max_skin_height = static_cast<int32_t>(kMaxTextureSize);
  return l;
}

std::span<const EngineTable> q2pro_tables() {
  static const EngineTable tables[] = {
      {"q2pro", "gpu", "skullernet/q2pro 3aa0d40 (2025-07-21)", kLoad, join({kHeader, kGpuMemory, kTail})},
      {"q2pro", "cpu", "skullernet/q2pro 3aa0d40 (2025-07-21)", kLoad, join({kHeader, kCpuMemory, kTail})},
  };
  return tables;
}

}  // namespace md2::detail
