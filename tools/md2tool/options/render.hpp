// md2tool render-thumbnail's options, with their defaults (the flags and --help read them).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "md2/render.hpp"
#include "shared.hpp"

namespace md2tool {

struct RenderCmdOptions {
  BatchOptions batch;
  std::vector<std::string> files;
  std::string output;  // -o: one input only; its extension is the format
  std::string format;  // --format EXT for --out-dir outputs (default png, gif with --animate)
  int quality = 90;    // --quality: JPEG and WebP
  std::string out_dir = ".";
  std::string size = "256x256";
  std::string background = "#3b4049";  // or "transparent"
  float yaw = md2::RenderOptions{}.yaw;
  float pitch = md2::RenderOptions{}.pitch;
  bool ortho = false;
  bool no_texture = false;
  uint32_t frame = 0;
  std::string clip;  // --clip NAME: with --time, or --sheet
  double time = 0;   // seconds into the clip
  bool sheet = false;
  uint32_t columns = 0;  // 0: about square
  std::string clips = "auto";
  std::string game_dir;
  std::vector<std::string> skins;
  bool strict = false;
  std::string palette;     // --palette FILE
  std::string variant;     // --variant NAME: the skin drawn
  bool variants = false;   // --sheet --variants: one cell per skin
  bool animate = false;    // --animate: an animated GIF
  double rate = 0;         // --rate: frames a second of the animation (0: the clip's)
  bool all_clips = false;  // --all-clips: every clip in turn
  WeaponArgs weapon;
};

}  // namespace md2tool
