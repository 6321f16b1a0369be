// glTF/OBJ -> MD2 fitting (convert's default; --no-fit turns it off): the engines --engines
// names, their limits (md2::engine_limits, from the constants their loaders check), and what
// fitting changed, each a warning with its code (so --strict refuses it).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "base/context.hpp"
#include "options/convert.hpp"

namespace md2tool {

struct FitPlan {
  bool on = true;
  std::vector<std::string> engines;  // the targets
  md2::EngineLimits limits;          // theirs, tightened by --max-triangles / --max-vertices
};
FitPlan fit_plan(const ConvertOptions& o);

// More frames than the targets take: IMPORT_FIT_FRAMES (an error: no frame is dropped).
std::optional<md2::Diagnostic> check_frames(const md2::ImportedMesh& mesh, const FitPlan& plan);
// Simplifies the mesh in place when its counts are over the limits: IMPORT_FIT_MESH, with the
// figures in `stats` for --json; an error when no simplification fits.
std::vector<md2::Diagnostic> fit_mesh(md2::ImportedMesh& mesh, const FitPlan& plan, JobStats* stats);
// Scales w x h down into the targets' skin limits, aspect kept: IMPORT_FIT_SKIN.
std::optional<md2::Diagnostic> fit_skin_size(int32_t& w, int32_t& h, const FitPlan& plan, JobStats* stats);
// The engines' verdicts on the bytes to be written. An engine that would not draw them is a
// warning (an error with --strict); fitting, a targeted one is an error; none drawing is one.
std::vector<md2::Diagnostic> judge(std::span<const std::byte> bytes, bool strict, const FitPlan& plan);

}  // namespace md2tool
