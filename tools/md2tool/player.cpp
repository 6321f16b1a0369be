#include "player.hpp"

#include <algorithm>
#include <filesystem>
#include <utility>

namespace md2tool {
namespace fs = std::filesystem;

namespace {

bool is_icon(const std::string& stem) { return lower(stem).ends_with("_i"); }

std::string folder_name(const Input& body) { return fs::path(model_path(body)).parent_path().filename().string(); }

bool in_players(const Input& body) {
  return lower(fs::path(model_path(body)).parent_path().parent_path().filename().string()) == "players";
}

// One image per stem (any letter case), the one the source ports show; the others left out.
void add_image(std::vector<FileRef>& list, std::vector<FileRef>& left_out, const FileRef& f) {
  for (FileRef& have : list)
    if (lower(have.stem()) == lower(f.stem())) {
      if (skin_format_rank(f.filename()) < skin_format_rank(have.filename()))
        left_out.push_back(std::exchange(have, f));
      else
        left_out.push_back(f);
      return;
    }
  list.push_back(f);
}

}  // namespace

std::size_t skin_format_rank(const std::string& filename) {
  const std::string ext = lower(fs::path(filename).extension().string());
  constexpr const char* kPorts[] = {".png", ".jpg", ".jpeg", ".tga", ".pcx"};
  for (std::size_t i = 0; i < std::size(kPorts); ++i)
    if (ext == kPorts[i]) return i;
  return std::size(kPorts) + image_rank(filename);
}

bool is_player_part(const std::string& filename) {
  const std::string n = lower(filename);
  return n == "weapon.md2" || ((n.starts_with("w_") || n.starts_with("a_")) && n.ends_with(".md2"));
}

std::shared_ptr<const PlayerFolder> find_player(const Input& body, const Folder& folder) {
  if (lower(fs::path(model_path(body)).filename().string()) != "tris.md2") return nullptr;
  auto p = std::make_shared<PlayerFolder>();
  p->name = folder_name(body);
  bool icons = false;
  for (const FileRef& f : folder.files) {
    const std::string n = lower(f.filename()), stem = lower(f.stem());
    if (n == "weapon.md2")
      p->weapon = f;
    else if (is_player_part(n))
      p->vweps.push_back(f);
    else if (!is_image_name(n))
      continue;
    else if (is_icon(stem))
      p->icons.push_back(f), icons = true;
    else if (stem == "weapon") {
      if (!p->weapon_skin || image_rank(n) < image_rank(p->weapon_skin->filename())) p->weapon_skin = f;
    } else
      add_image(p->skins, p->left_out, f);
  }
  if (!in_players(body) && !p->weapon && !icons) return nullptr;
  // A VWep model's skin (w_railgun.pcx beside w_railgun.md2) is that weapon's, not the player's.
  std::erase_if(p->skins, [&](const FileRef& s) {
    const bool vwep = std::any_of(p->vweps.begin(), p->vweps.end(),
                                  [&](const FileRef& w) { return lower(w.stem()) == lower(s.stem()); });
    if (vwep) p->vwep_skins.push_back(s);
    return vwep;
  });
  return p;
}

}  // namespace md2tool
