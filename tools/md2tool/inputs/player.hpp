// Quake 2 player folders (players/NAME/) as files: which of them form the player is the library's
// rule (md2::player_files, md2/content.hpp); this keeps the files it picked.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gamefs.hpp"
#include "inputs.hpp"
#include "md2/core.hpp"

namespace md2tool {

struct PlayerFolder {
  std::string name;                    // the folder's name (players/male -> male)
  std::vector<FileRef> listing;        // the folder's files, as md2::player_files saw them
  md2::PlayerFiles files;              // the rule's picks, indexing `listing`
  std::optional<FileRef> weapon;       // weapon.md2
  std::vector<FileRef> vweps;          // w_*.md2 (source ports' per-weapon models) and a_*.md2 (id's a_grenades)
  std::vector<FileRef> skins;          // every skin image but icons and weapon skins, by name; one per stem
  std::vector<FileRef> icons;          // *_i images
  std::optional<FileRef> weapon_skin;  // weapon.* (pcx first)
  std::vector<FileRef> vwep_skins;     // images named like a w_*.md2 or a_*.md2 (w_railgun.pcx)
  std::vector<FileRef> left_out;       // other formats (and letter cases) of a skin's stem, not shown
};

// The player folder `body` belongs to: its file is tris.md2 (any case) in a folder that sits in
// players/, or holds weapon.md2 or a *_i icon. Null for any other model.
std::shared_ptr<const PlayerFolder> find_player(const Input& body, const Folder& folder);
// The player's weapon and VWeps as the engines draw them beside the body: each by its own bytes,
// with its own skins.
struct PartVerdicts {
  std::string file;   // as shown
  std::string error;  // why it could not be read
  std::vector<md2::EngineVerdict> engines;
};
std::vector<PartVerdicts> judge_player_parts(const PlayerFolder& p);

// The models of the folder that are not the player's (a stray "tris (1).md2"): a listing of the
// folder leaves them out (report_model_skipped).
std::vector<FileRef> stray_models(const PlayerFolder& p);

// The file names of `files`, for the library's rules.
std::vector<std::string> filenames(const std::vector<FileRef>& files);

}  // namespace md2tool
