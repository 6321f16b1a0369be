// A model's skins as PNG: found (skins.hpp), read, decoded (PCX in the game's palette, other
// formats through stb or OpenImageIO), and pictures that are not skins left out.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/context.hpp"
#include "inputs/inputs.hpp"
#include "md2/md2.hpp"

namespace md2tool {

struct PlayerFolder;

// Skin images as PNG: --skin files, else the lookup beside the model and in --game-dir.
// Warnings are printed (--strict makes them errors).
struct SkinArgs {
  const std::vector<std::string>& files;
  const std::string& game_dir;
  bool strict;
  const std::string* palette = nullptr;  // --palette: for PCX skins that carry none
};
// A model inside a PAK finds its skins inside that PAK (it acts as the game folder); a
// player's body takes every skin of its folder (player.hpp). -v says which game folder.
// Each returns an exit code: kExitOk, kExitBadInput, or kExitUnavailable for a skin only
// OpenImageIO reads when its module cannot be loaded.
struct GameDir;
// The palette a PCX without one of its own is drawn in, and a truecolour skin quantised to:
// --palette, else the game folder's pics/colormap.pcx (its pak*.pak first, as id's file system
// searches), else the built-in Quake 2 palette. A --palette that is not a palette is an error
// (reported; nullopt: the input fails); a broken colormap.pcx a warning (an error with --strict).
std::optional<md2::Palette> engine_palette(const SkinArgs& args, const GameDir& game, const Context& ctx);
// `found`, when given, gets the lookup itself (each skin's file and the lookup's diagnostics),
// for a caller that shows how the skins were found (catalog).
struct SkinLookup;
int resolve_skins(const SkinArgs& args, const Input& model, const md2::DecodeResult& decoded, const Context& ctx,
                  std::vector<md2::GltfSkin>& out, SkinLookup* found = nullptr);
// A player's weapon: a VWep's own image (w_railgun.*), else the folder's weapon.* image
// (md2::player_weapon_skin), else the skins its MD2 names.
int resolve_weapon_skins(const SkinArgs& args, const Input& weapon, const md2::DecodeResult& decoded,
                         const PlayerFolder& player, const Context& ctx, std::vector<md2::GltfSkin>& out);

}  // namespace md2tool
