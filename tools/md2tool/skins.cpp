#include "skins.hpp"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <system_error>

namespace md2tool {
namespace fs = std::filesystem;

namespace {

// An image beside the model with this stem, in the order of preference of image_rank.
const FileRef* by_stem(const Folder& beside, const std::string& stem) {
  const FileRef* best = nullptr;
  for (const FileRef& f : beside.files)
    if (is_image_name(f.filename()) && lower(f.stem()) == lower(stem) &&
        (!best || image_rank(f.filename()) < image_rank(best->filename())))
      best = &f;
  return best;
}

// The name relative to the model's own folder (a PAK entry's folder inside the archive).
std::optional<FileRef> relative_to_model(const Input& in, const std::string& name, bool& refused) {
  GameDir here;
  if (in.pak) {
    const std::string dir = fs::path(game_path(in.entry->name)).parent_path().generic_string();
    if (const md2::PakEntry* e = in.pak->index.find(dir.empty() ? name : dir + "/" + name)) return pak_ref(in.pak, *e);
    return std::nullopt;
  }
  here.dir = in.file.has_parent_path() ? in.file.parent_path() : fs::path(".");
  here.shown = here.dir.string();
  return here.find(name, &refused);
}

std::optional<FileRef> resolve_one(const std::string& name, const Input& in, const Folder& beside, const GameDir& game,
                                   bool& refused) {
  const std::string p = game_path(name);
  if (auto f = game.find(p, &refused)) return f;
  if (auto f = relative_to_model(in, p, refused)) return f;
  if (const FileRef* f = beside.find(fs::path(p).filename().string())) return *f;
  if (const FileRef* f = by_stem(beside, fs::path(p).stem().string())) return *f;
  return std::nullopt;
}

// Adds a skin unless the same file is already there; variant names stay unique.
bool add_skin(std::vector<FoundSkin>& skins, const FileRef& f) {
  const std::string id = f.identity();
  for (const FoundSkin& s : skins)
    if (s.file.identity() == id) return false;
  std::string name = f.stem();
  for (int n = 2; std::any_of(skins.begin(), skins.end(), [&](const FoundSkin& s) { return s.name == name; }); ++n)
    name = f.stem() + "_" + std::to_string(n);
  skins.push_back({f, name, {}});
  return true;
}

// An image named for the model with something added (faerie2 for faerie). A '_' after the
// stem marks another part (ogros_g_bfg is a weapon's pickup skin, gekk_i an icon), not a skin.
bool stem_prefixed(const std::string& image_stem, const std::string& stem) {
  const std::string s = lower(image_stem), m = lower(stem);
  return s.size() > m.size() && s.starts_with(m) && s[m.size()] != '_';
}

// No named skin resolved: an image named for the model, or the only one starting with its stem,
// or Quake's skin.*.
const FileRef* guess(const Folder& beside, const std::string& stem) {
  if (const FileRef* f = by_stem(beside, stem)) return f;
  const FileRef* only = nullptr;
  int count = 0;
  for (const FileRef& f : beside.files)
    if (is_image_name(f.filename()) && stem_prefixed(f.stem(), stem)) only = &f, ++count;
  if (count == 1) return only;
  return by_stem(beside, "skin");
}

}  // namespace

SkinLookup find_skins(const md2::Model& m, const md2::Header& h, const Input& in, const Folder& beside,
                      const GameDir& game) {
  SkinLookup out;
  for (std::size_t i = 0; i < m.skins.size(); ++i) {
    const std::string& name = m.skins[i];
    if (name.empty()) continue;  // ignored at decode, with its own warning
    const uint64_t at = static_cast<uint64_t>(h.ofs_skins) + md2::kSkinNameSize * i;
    if (!md2::unsafe_path_reason(name).empty()) {
      out.diagnostics.push_back(md2::diagnostic(md2::Code::SKIN_PATH_REFUSED, at, {std::to_string(i), name}));
      continue;
    }
    bool refused = false;
    const std::optional<FileRef> f = resolve_one(name, in, beside, game, refused);
    if (!f) {
      out.diagnostics.push_back(md2::diagnostic(refused ? md2::Code::SKIN_PATH_REFUSED : md2::Code::SKIN_NOT_FOUND, at,
                                                {std::to_string(i), name}));
    } else if (!add_skin(out.skins, *f)) {
      out.diagnostics.push_back(md2::diagnostic(md2::Code::SKIN_DUPLICATE, at, {std::to_string(i), name}));
    }
  }
  if (out.skins.empty()) {
    const std::string stem = in.pak ? fs::path(game_path(in.entry->name)).stem().string() : in.file.stem().string();
    if (const FileRef* g = guess(beside, stem)) {
      out.diagnostics.push_back(md2::diagnostic(md2::Code::SKIN_GUESSED, md2::field::num_skins, {g->filename()}));
      add_skin(out.skins, *g);
    }
  }
  return out;
}

SkinLookup player_skins(const md2::Model& m, const PlayerFolder& p) {
  SkinLookup out;
  std::vector<FileRef> order = p.skins;
  const auto first = [&](const std::string& stem) {
    const auto it =
        std::find_if(order.begin(), order.end(), [&](const FileRef& f) { return lower(f.stem()) == lower(stem); });
    if (it == order.end()) return false;
    std::rotate(order.begin(), it, it + 1);
    return true;
  };
  bool named = false;
  for (const std::string& name : m.skins)
    if (!named && !name.empty()) named = first(fs::path(game_path(name)).stem().string());
  if (!named) first(p.name);
  for (const FileRef& f : order) add_skin(out.skins, f);
  for (FoundSkin& s : out.skins) s.aspect_of = std::array<int32_t, 2>{m.skinwidth, m.skinheight};
  return out;
}

}  // namespace md2tool
