// A model's clips: the --clips modes and clips files.
#pragma once

#include <string>
#include <vector>

#include "base/context.hpp"
#include "md2/md2.hpp"

namespace md2tool {

const char* clip_mode_name(md2::ClipMode m);
// The --clips values: auto, stem, q2player, none.
std::vector<std::string> clip_mode_names();
md2::ClipMode parse_clip_mode(const std::string& name);  // name is one of clip_mode_names()

// Clips for a model from --clips (a mode or a clips file) at `fps`; false when a clips file
// cannot be read or has errors (printed).
bool is_clip_mode(const std::string& s);
bool resolve_clips(const std::string& clips, float fps, const md2::Model& m, const Context& ctx,
                   std::vector<md2::Clip>& out);

}  // namespace md2tool
