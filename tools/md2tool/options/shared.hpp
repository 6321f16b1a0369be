// The option groups several commands share: the batch flags and the player-folder weapon flags.
// Plain data with their defaults; the flags that set them are declared in inputs/batch.cpp
// (add_batch_flags) and resolve/weapon.cpp (add_weapon_flags).
#pragma once

#include <string>

namespace md2tool {

struct BatchOptions {
  bool recursive = false;
  unsigned jobs = 0;  // 0: the number of cores
  bool fail_fast = false;
  bool keep_going = false;      // --keep-going: the default, accepted so scripts can spell it out
  bool json = false;            // one JSON object per input (the command's own, or a generic one), then a summary
  std::string files_from;       // --files-from LIST: more inputs, from a file or "-" (standard input)
  bool null_separated = false;  // -0, --null: the list is NUL-separated (find -print0)
  std::string relative_to;      // --relative-to DIR: outputs mirror each input's path below DIR
};

// Player folders: --no-weapon leaves the weapon out; --weapon NAME draws that w_*.md2 or a_*.md2
// (its file name or stem, any case: w_railgun) instead of weapon.md2.
struct WeaponArgs {
  bool no_weapon = false;
  std::string weapon;
};

}  // namespace md2tool
