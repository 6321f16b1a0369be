// Declarations shared between the library's stages; not part of the public API.
#pragma once

#include "md2/md2.hpp"

namespace md2::detail {

// Which engines would load the file, from the header and what decode found.
std::vector<EngineVerdict> judge_engines(const DecodeResult& result);

}  // namespace md2::detail
