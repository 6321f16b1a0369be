// md2tool catalog's options, with their defaults (the flags and --help read them).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shared.hpp"

namespace md2tool {

struct CatalogOptions {
  BatchOptions batch;
  std::vector<std::string> files;
  std::string output;        // -o SITE: the folder the site is written in
  uint32_t size = 256;       // the still's side in pixels (the index shows it at 64)
  uint32_t anim_size = 160;  // the animated preview's side
  bool no_animation = false;
  std::string compress = "meshopt";  // the .glb: meshopt or none (float buffers)
  std::string clips = "auto";
  std::string game_dir;
  std::string palette;
  bool strict = false;
  bool force = false;  // redraw and reconvert every model, whatever the manifest says
  std::string viewer;  // --viewer DIR: a copy of the three npm package; empty: pages without a 3D view
};

}  // namespace md2tool
