// Which files of a folder form a Quake 2 player, and which of its images each model wears.
#include <algorithm>
#include <utility>

#include "md2/content.hpp"

namespace md2 {

namespace {

bool same_stem(std::string_view a, std::string_view b) {
  return ascii_lower(path_stem(a)) == ascii_lower(path_stem(b));
}

// One image per stem (any letter case), the one the source ports show; the others left out.
void add_image(std::span<const std::string> names, PlayerFiles& p, uint32_t f) {
  for (uint32_t& have : p.skins)
    if (same_stem(names[have], names[f])) {
      if (skin_format_rank(names[f]) < skin_format_rank(names[have]))
        p.left_out.push_back(std::exchange(have, f));
      else
        p.left_out.push_back(f);
      return;
    }
  p.skins.push_back(f);
}

// One file of the folder sorted into its place; true for an icon.
bool classify(std::span<const std::string> names, uint32_t i, PlayerFiles& p) {
  const std::string n = ascii_lower(names[i]);
  const std::string stem(path_stem(n));
  if (n == "weapon.md2")
    p.weapon = i;
  else if (is_player_part(n))
    p.vweps.push_back(i);
  else if (!is_image_name(n))
    return false;
  else if (stem.ends_with("_i"))
    return p.icons.push_back(i), true;
  else if (stem == "weapon") {
    if (!p.weapon_skin || image_rank(n) < image_rank(names[*p.weapon_skin])) p.weapon_skin = i;
  } else
    add_image(names, p, i);
  return false;
}

}  // namespace

bool is_player_part(std::string_view filename) {
  const std::string n = ascii_lower(filename);
  return n == "weapon.md2" || ((n.starts_with("w_") || n.starts_with("a_")) && n.ends_with(".md2"));
}

std::optional<PlayerFiles> player_files(std::span<const std::string> filenames, std::string_view body_filename,
                                        bool in_players) {
  if (ascii_lower(body_filename) != "tris.md2") return std::nullopt;
  PlayerFiles p;
  bool icons = false;
  for (uint32_t i = 0; i < filenames.size(); ++i) icons = classify(filenames, i, p) || icons;
  if (!in_players && !p.weapon && !icons) return std::nullopt;
  // A VWep model's skin (w_railgun.pcx beside w_railgun.md2) is that weapon's, not the player's.
  std::erase_if(p.skins, [&](uint32_t s) {
    const bool vwep =
        std::any_of(p.vweps.begin(), p.vweps.end(), [&](uint32_t w) { return same_stem(filenames[w], filenames[s]); });
    if (vwep) p.vwep_skins.push_back(s);
    return vwep;
  });
  return p;
}

std::vector<uint32_t> player_skin_order(std::span<const std::string> skin_filenames,
                                        std::span<const std::string> md2_skin_names, std::string_view folder_name) {
  std::vector<uint32_t> order(skin_filenames.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto first = [&](std::string_view stem) {
    const auto it = std::find_if(order.begin(), order.end(), [&](uint32_t f) {
      return ascii_lower(path_stem(skin_filenames[f])) == ascii_lower(stem);
    });
    if (it == order.end()) return false;
    std::rotate(order.begin(), it, it + 1);
    return true;
  };
  bool named = false;
  for (const std::string& name : md2_skin_names)
    if (!named && !name.empty()) named = first(path_stem(game_path(name)));
  if (!named) first(folder_name);
  return order;
}

std::optional<uint32_t> player_weapon_skin(const PlayerFiles& player, std::span<const std::string> filenames,
                                           std::string_view weapon_filename) {
  for (uint32_t f : player.vwep_skins)
    if (same_stem(filenames[f], weapon_filename)) return f;
  return player.weapon_skin;
}

}  // namespace md2
