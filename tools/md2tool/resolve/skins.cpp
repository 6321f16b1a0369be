#include "inputs/inputs.hpp"
#include "skins.hpp"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <system_error>

namespace md2tool {
namespace fs = std::filesystem;

namespace {

// The folder beside the model and its file names (listed once for every rule that reads them).
struct Beside {
  const Folder& folder;
  std::vector<std::string> names = filenames(folder.files);
};

// The name relative to the model's own folder (a PAK entry's folder inside the archive).
std::optional<FileRef> relative_to_model(const Input& in, const std::string& name, bool& refused) {
  GameDir here;
  if (in.pak) {
    const std::string dir = fs::path(md2::game_path(in.entry->name)).parent_path().generic_string();
    if (const md2::PakEntry* e = in.pak->index.find(dir.empty() ? name : dir + "/" + name)) return pak_ref(in.pak, *e);
    return std::nullopt;
  }
  here.dir = in.file.has_parent_path() ? in.file.parent_path() : fs::path(".");
  here.shown = here.dir.string();
  return here.find(name, &refused);
}

// The first of the places md2::skin_candidates names that holds the file.
std::optional<FileRef> resolve_one(const std::string& name, const Input& in, const Beside& beside, const GameDir& game,
                                   bool& refused) {
  for (const md2::SkinCandidate& c : md2::skin_candidates(name)) {
    std::optional<FileRef> f;
    switch (c.place) {
      case md2::SkinPlace::game_folder:
        f = game.find(c.path, &refused);
        break;
      case md2::SkinPlace::model_folder:
        f = relative_to_model(in, c.path, refused);
        break;
      case md2::SkinPlace::beside_filename:
        if (const FileRef* b = beside.folder.find(c.path)) f = *b;
        break;
      case md2::SkinPlace::beside_stem:  // the best image of that stem, in image_rank's order
        if (const auto b = md2::image_by_stem(beside.names, c.path)) f = beside.folder.files[*b];
        break;
    }
    if (f) return f;
  }
  return std::nullopt;
}

// Adds a skin unless the same file is already there; variant names stay unique.
bool add_skin(std::vector<FoundSkin>& skins, const FileRef& f) {
  const std::string id = f.identity();
  for (const FoundSkin& s : skins)
    if (s.file.identity() == id) return false;
  std::vector<std::string> taken;
  for (const FoundSkin& s : skins) taken.push_back(s.name);
  skins.push_back({f, md2::unique_variant_name(f.stem(), taken), {}, {}, {}});
  return true;
}

}  // namespace

SkinLookup find_skins(const md2::Model& m, const md2::Header& h, const Input& in, const Folder& beside,
                      const GameDir& game) {
  SkinLookup out;
  const Beside files{beside};
  for (std::size_t i = 0; i < m.skins.size(); ++i) {
    const std::string& name = m.skins[i];
    if (name.empty()) continue;  // ignored at decode, with its own warning
    const uint64_t at = static_cast<uint64_t>(h.ofs_skins) + md2::kSkinNameSize * i;
    if (!md2::unsafe_path_reason(name).empty()) {
      out.diagnostics.push_back(md2::diagnostic(md2::Code::SKIN_PATH_REFUSED, at, {std::to_string(i), name}));
      continue;
    }
    bool refused = false;
    const std::optional<FileRef> f = resolve_one(name, in, files, game, refused);
    if (!f) {
      out.diagnostics.push_back(md2::diagnostic(refused ? md2::Code::SKIN_PATH_REFUSED : md2::Code::SKIN_NOT_FOUND, at,
                                                {std::to_string(i), name}));
    } else if (!add_skin(out.skins, *f)) {
      out.diagnostics.push_back(md2::diagnostic(md2::Code::SKIN_DUPLICATE, at, {std::to_string(i), name}));
    }
  }
  if (out.skins.empty()) {
    const std::string stem =
        in.pak ? fs::path(md2::game_path(in.entry->name)).stem().string() : in.file.stem().string();
    if (const std::optional<uint32_t> g = md2::guess_skin(files.names, stem)) {
      const FileRef& f = beside.files[*g];
      out.diagnostics.push_back(md2::diagnostic(md2::Code::SKIN_GUESSED, md2::field::num_skins, {f.filename()}));
      add_skin(out.skins, f);
    }
  }
  return out;
}

SkinLookup player_skins(const md2::Model& m, const PlayerFolder& p) {
  SkinLookup out;
  for (const uint32_t i : md2::player_skin_order(filenames(p.skins), m.skins, p.name)) add_skin(out.skins, p.skins[i]);
  for (FoundSkin& s : out.skins) {
    s.aspect_of = std::array<int32_t, 2>{m.skinwidth, m.skinheight};
    for (const FileRef& f : p.left_out)
      if (md2::ascii_lower(f.stem()) == md2::ascii_lower(s.file.stem())) s.same_stem.push_back(f);
  }
  return out;
}

}  // namespace md2tool
