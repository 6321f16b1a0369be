#include "player.hpp"

#include <filesystem>

namespace md2tool {
namespace fs = std::filesystem;

namespace {

std::string folder_name(const Input& body) { return fs::path(model_path(body)).parent_path().filename().string(); }

bool in_players(const Input& body) {
  return md2::ascii_lower(fs::path(model_path(body)).parent_path().parent_path().filename().string()) == "players";
}

std::vector<FileRef> pick(const std::vector<FileRef>& listing, const std::vector<uint32_t>& picked) {
  std::vector<FileRef> out;
  for (const uint32_t i : picked) out.push_back(listing[i]);
  return out;
}

std::optional<FileRef> pick(const std::vector<FileRef>& listing, const std::optional<uint32_t>& picked) {
  if (!picked) return std::nullopt;
  return listing[*picked];
}

}  // namespace

std::vector<std::string> filenames(const std::vector<FileRef>& files) {
  std::vector<std::string> out;
  out.reserve(files.size());
  for (const FileRef& f : files) out.push_back(f.filename());
  return out;
}

std::shared_ptr<const PlayerFolder> find_player(const Input& body, const Folder& folder) {
  const std::string body_file = fs::path(model_path(body)).filename().string();
  std::optional<md2::PlayerFiles> files = md2::player_files(filenames(folder.files), body_file, in_players(body));
  if (!files) return nullptr;
  auto p = std::make_shared<PlayerFolder>();
  p->name = folder_name(body);
  p->listing = folder.files;
  p->weapon = pick(folder.files, files->weapon);
  p->vweps = pick(folder.files, files->vweps);
  p->skins = pick(folder.files, files->skins);
  p->icons = pick(folder.files, files->icons);
  p->weapon_skin = pick(folder.files, files->weapon_skin);
  p->vwep_skins = pick(folder.files, files->vwep_skins);
  p->left_out = pick(folder.files, files->left_out);
  p->files = std::move(*files);
  return p;
}

std::vector<PartVerdicts> judge_player_parts(const PlayerFolder& p) {
  std::vector<const FileRef*> files;
  if (p.weapon) files.push_back(&*p.weapon);
  for (const FileRef& f : p.vweps) files.push_back(&f);
  std::vector<PartVerdicts> out;
  for (const FileRef* f : files) {
    const ReadResult r = read_ref(*f, uint64_t{1} << 30);
    out.push_back(
        {f->shown, r.error, r.error.empty() ? md2::judge_engines(r.bytes) : std::vector<md2::EngineVerdict>{}});
  }
  return out;
}

std::vector<FileRef> stray_models(const PlayerFolder& p) {
  std::vector<FileRef> out;
  for (const FileRef& f : p.listing) {
    const std::string name = md2::ascii_lower(f.filename());
    if (name.ends_with(".md2") && name != "tris.md2" && !md2::is_player_part(name)) out.push_back(f);
  }
  return out;
}

}  // namespace md2tool
