// Declarations shared between the library's stages; not part of the public API.
#pragma once

#include "md2/md2.hpp"

namespace md2::detail {

// The largest |position| a decoded frame may have: far inside float range, so that no stage
// (differences between frames, interpolation, bounds) overflows to infinity. decode refuses
// frames past it and quantize_frame never writes one.
inline constexpr double kMaxCoordinate = 1e30;

// Which engines would load the file, from the header and what decode found.
std::vector<EngineVerdict> judge_engines(const DecodeResult& result);

}  // namespace md2::detail
