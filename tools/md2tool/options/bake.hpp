// md2tool bake-frames' options, with their defaults (the flags and --help read them).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shared.hpp"

namespace md2tool {

struct BakeOptions {
  BatchOptions batch;
  std::vector<std::string> files;
  std::string format = "obj";  // obj (a sequence), gltf (a flipbook .glb/.gltf), md2, vat
  std::string output;          // -o for gltf/md2 with one input
  std::string out_dir = ".";
  double rate = 0;                  // output frames per second; 0: from --frame-time
  std::string frame_time;           // e.g. 33ms, 0.033s; default 1/30 s
  std::string anim_time = "100ms";  // time between keyframes (clips files: 1000 / fps)
  std::string clips = "auto";
  std::vector<std::string> only;  // --clip NAME
  bool q2pro = false;
  bool json = false;
  bool strict = false;
  float scale = 1.0f / 32.0f;
  std::string game_dir;
  std::vector<std::string> skins;
  std::string palette;                // --palette FILE
  WeaponArgs weapon;                  // player folders: the weapon is baked beside the body
  std::string vat_mode = "absolute";  // --format vat: absolute, offset
  std::string vat_format = "exr";     // exr, png16, png8
  uint32_t vat_max_width = 8192;
  bool vat_flags_given = false;  // any --vat-* flag (set once parsed; an error without --format vat)
};

}  // namespace md2tool
