// Quake 2 player folders (players/NAME/): tris.md2, often weapon.md2, one image per skin
// (NAME.pcx, ctf_b.pcx, ...), *_i icons and weapon.pcx. The engine picks a player's skin by
// folder and file name, not by the names inside the MD2 (which are often stale).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gamefs.hpp"

namespace md2tool {

struct PlayerFolder {
  std::string name;                    // the folder's name (players/male -> male)
  std::optional<FileRef> weapon;       // weapon.md2
  std::vector<FileRef> vweps;          // w_*.md2 (source ports' per-weapon models) and a_*.md2 (id's a_grenades)
  std::vector<FileRef> skins;          // every skin image but icons and weapon skins, by name; one per stem
  std::vector<FileRef> icons;          // *_i images
  std::optional<FileRef> weapon_skin;  // weapon.* (pcx first)
  std::vector<FileRef> vwep_skins;     // images named like a w_*.md2 (w_railgun.pcx)
  std::vector<FileRef> left_out;       // other formats (and letter cases) of a skin's stem, not shown
};

// Which of one stem's images (Yohko.pcx, yohko.png) is the skin: the replacement the source
// ports load before the .pcx, in q2pro's default r_texture_formats order (png, jpg, tga; Yamagi
// tries tga first), then the .pcx, then the other formats. Lower is preferred.
std::size_t skin_format_rank(const std::string& filename);

// The player folder `body` belongs to: its file is tris.md2 (any case) in a folder that sits in
// players/, or holds weapon.md2 or a *_i icon. Null for any other model.
std::shared_ptr<const PlayerFolder> find_player(const Input& body, const Folder& folder);
// True for the models of a player folder other than its body (weapon.md2, w_*.md2 VWeps and
// a_*.md2 attachments such as id's a_grenades.md2): a batch converts them with the body.
bool is_player_part(const std::string& filename);

}  // namespace md2tool
