// md2tool info's options, with their defaults (the flags and --help read them).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shared.hpp"

namespace md2tool {

struct InfoOptions {
  BatchOptions batch;
  std::vector<std::string> files;
  bool json = false;
  bool strict = false;
  bool frames = false;
  std::string clips = "auto";
};

}  // namespace md2tool
