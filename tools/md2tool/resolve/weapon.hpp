// A player's weapon, loaded beside its body for the commands that write or draw models.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/context.hpp"
#include "inputs/inputs.hpp"
#include "inputs/load.hpp"
#include "options/shared.hpp"
#include "skin_images.hpp"

namespace CLI {
class App;
}

namespace md2tool {

// --weapon and --no-weapon on a command that writes or draws models.
void add_weapon_flags(CLI::App* command, WeaponArgs& o);

struct Weapon {
  Input input;
  Loaded loaded;
  std::vector<md2::GltfSkin> skins;
  const md2::Model& model() const { return *loaded.result.model; }
};

// The weapon drawn with a player's body: weapon.md2, or --weapon's w_*.md2 or a_*.md2. Sets `out` to
// nothing for a model that is not a player's body, a player without one, or --no-weapon.
// Returns an exit code after printing why when it cannot be used: kExitUsage for a --weapon
// the folder lacks, kExitBadInput for an unreadable or invalid weapon. A frame count other
// than the body's is a warning (PLAYER_WEAPON_FRAMES): the weapon holds its last frame.
// `skins` null: no skins are looked up (untextured drawing, MD2 output).
int load_weapon(const Input& body, const md2::Model& body_model, const WeaponArgs& w, bool strict,
                const SkinArgs* skins, const Context& ctx, std::optional<Weapon>& out);

// Whether load_weapon looks for a weapon at all: a player's body without --no-weapon that has
// weapon.md2 or names one with --weapon. False: it sets nothing and says nothing.
bool wants_weapon(const Input& body, const WeaponArgs& w);

// The weapon's frame shown with the body's frame k: its own k, or its last when it has fewer.
inline uint32_t weapon_frame(const md2::Model& weapon, uint32_t k) {
  return std::min<uint32_t>(k, static_cast<uint32_t>(weapon.frames.size() - 1));
}

}  // namespace md2tool
