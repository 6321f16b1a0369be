// Which engine would load a file. Limits are the engines' own (qfiles.h, r_model.c, q2pro's
// MD2_Validate); each verdict gives the first reason it would refuse, or what it would do.
#include <string>

#include "internal.hpp"

namespace md2::detail {
namespace {

bool has(const DecodeResult& r, Code c) {
  for (const Diagnostic& d : r.diagnostics)
    if (d.code == c) return true;
  return false;
}

bool structural_error(const DecodeResult& r) {
  for (const Diagnostic& d : r.diagnostics)
    if (code_info(d.code).severity == Severity::error) return true;
  return false;
}

// The checks the original Quake 2 GL renderer makes (Mod_LoadAliasModel). It checks no offset,
// so a file that fails our structural checks would make it read outside the buffer.
std::string quake2_refusal(const DecodeResult& r) {
  const Header& h = r.header;
  if (h.version != kVersion) return "wrong version";
  if (structural_error(r)) return "malformed header or sections (it would read outside the file)";
  if (h.skinheight > 480) return "skin height " + std::to_string(h.skinheight) + " > 480";
  if (h.num_xyz < 1 || h.num_xyz > 2048) return "num_xyz " + std::to_string(h.num_xyz) + " outside 1..2048";
  if (h.num_skins > 32) return "num_skins " + std::to_string(h.num_skins) + " > 32 overflows its skin table";
  if (r.dropped_triangles > 0 || has(r, Code::MD2_GLCMD_INDEX_OUT_OF_RANGE) ||
      has(r, Code::MD2_GLCMD_OVERRUN) || has(r, Code::MD2_GLCMD_UNTERMINATED))
    return "out-of-range indices or glcmds (it does not check them)";
  return {};
}

std::string q2pro_refusal(const DecodeResult& r) {
  const Header& h = r.header;
  if (h.version != kVersion) return "wrong version";
  if (has(r, Code::MD2_NO_USABLE_TRIANGLES)) return "no triangle is left after dropping bad ones";
  if (structural_error(r)) return "malformed header or sections";
  if (h.num_tris > 4096) return "num_tris " + std::to_string(h.num_tris) + " > 4096";
  if (h.num_xyz > 2048) return "num_xyz " + std::to_string(h.num_xyz) + " > 2048";
  if (h.num_st > 2048) return "num_st " + std::to_string(h.num_st) + " > 2048";
  if (h.num_frames > 1024) return "num_frames " + std::to_string(h.num_frames) + " > 1024";
  if (h.num_skins > 32) return "num_skins " + std::to_string(h.num_skins) + " > 32";
  if (h.skinwidth > 640 || h.skinheight > 480)
    return "skin " + std::to_string(h.skinwidth) + "x" + std::to_string(h.skinheight) + " > 640x480";
  return {};
}

}  // namespace

std::vector<EngineVerdict> judge_engines(const DecodeResult& r) {
  std::vector<EngineVerdict> out;
  std::string q2 = quake2_refusal(r);
  EngineVerdict quake2{"quake2", q2.empty(), q2};
  if (quake2.loads && has(r, Code::MD2_NO_GLCMDS)) quake2.reason = "loads, but draws nothing (no glcmds)";
  out.push_back(quake2);

  // Yamagi Quake II makes the original checks plus ofs_end within the file, which our
  // structural checks already cover.
  EngineVerdict yamagi{"yamagi", q2.empty(), q2};
  out.push_back(yamagi);

  std::string qp = q2pro_refusal(r);
  EngineVerdict q2pro{"q2pro", qp.empty(), qp};
  if (q2pro.loads && r.dropped_triangles > 0)
    q2pro.reason = "loads, dropping " + std::to_string(r.dropped_triangles) + " triangles";
  out.push_back(q2pro);
  return out;
}

}  // namespace md2::detail
