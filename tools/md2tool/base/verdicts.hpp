// How an engine verdict is shown: one line of text (info, convert's warnings) and a JSON
// object (info --json, batch reports).
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "md2/md2.hpp"

namespace md2tool {

// An outcome as md2tool says it: "loads", "loads, changed", "draws nothing", "refuses", ...
std::string_view outcome_words(md2::EngineOutcome o);
// "q2pro: refuses: Too many tris [src/refresh/models.c MOD_ValidateMD2]"
std::string verdict_text(const md2::EngineVerdict& e);
// The engine and renderer as one name: "quake2" or "quake2 (soft)".
std::string verdict_engine(const md2::EngineVerdict& e);
nlohmann::ordered_json verdict_json(const md2::EngineVerdict& e);

}  // namespace md2tool
