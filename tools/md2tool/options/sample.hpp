// md2tool make-sample's options, with their defaults.
#pragma once

#include <string>

namespace md2tool {

struct SampleOptions {
  std::string out_dir = "sample";
  bool player = false;  // --player: players/robot/ as a Quake 2 player folder
};

}  // namespace md2tool
