#include "gamefs.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <mutex>
#include <ostream>
#include <sstream>
#include <system_error>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "inputs.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

// The folder above `dir` whose tail is the skin name's folders (md2::skin_name_levels), or ""
// when they do not match.
fs::path tail_match(const fs::path& dir, const std::string& name) {
  const std::vector<std::string> have(dir.begin(), dir.end());
  const std::size_t levels = md2::skin_name_levels(have, name);
  if (levels == 0) return {};
  fs::path up = dir;
  for (std::size_t i = 0; i < levels; ++i) up = up.parent_path();
  return up.empty() ? fs::path(".") : up;
}

// pak*.pak directly in `dir`, in the order id's file system searches them (md2::pak_search_order).
std::vector<fs::path> pak_files(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
    if (md2::is_pak_name(it->path().filename().string()) && it->is_regular_file(ec))
      names.push_back(it->path().filename().string());
  std::vector<fs::path> out;
  for (const uint32_t i : md2::pak_search_order(names)) out.push_back(dir / names[i]);
  return out;
}

bool holds_game_data(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "pics", ec) || !pak_files(dir).empty();
}

// A game folder's archives are opened once per process, whichever model needs them first
// (their refused entries are reported once), and shared by the worker threads.
// The key is each archive's real path, size and time, so a rewritten archive is read again.
std::string paks_key(const std::vector<fs::path>& paks) {
  std::string key;
  for (const fs::path& p : paks) {
    std::error_code ec;
    const fs::path real = fs::weakly_canonical(p, ec);
    if (ec) return {};
    const auto size = fs::file_size(p, ec);
    const auto time = fs::last_write_time(p, ec).time_since_epoch().count();
    if (ec) return {};
    key += real.string() + '|' + std::to_string(size) + '|' + std::to_string(time) + '\n';
  }
  return key;
}

// An archive of the game folder is not what the user asked to convert: one that cannot be
// used is skipped with one warning (the first job that needs it says so), never an error.
std::shared_ptr<PakArchive> open_game_pak(const fs::path& p, const Context& ctx) {
  std::ostringstream why;
  const Context quiet{ctx.out, why, -1, ctx.max_output, nullptr, false};
  std::shared_ptr<PakArchive> pak = open_pak(p, p.string(), false, quiet);
  if (!pak) {
    std::string first = why.str().substr(0, why.str().find('\n'));
    report_code(ctx.err, p.string(), CliCode::GAME_PAK_SKIPPED)
        << "the game folder's archive is not used: " << first << '\n';
    if (ctx.stats) ++ctx.stats->warnings;
  }
  return pak;
}

std::vector<std::shared_ptr<const PakArchive>> game_paks(const fs::path& dir, const Context& ctx) {
  static std::mutex mu;
  static std::map<std::string, std::vector<std::shared_ptr<const PakArchive>>> cache;
  const std::vector<fs::path> files = pak_files(dir);
  if (files.empty()) return {};
  const std::string key = paks_key(files);
  std::lock_guard lock(mu);
  if (const auto it = cache.find(key); !key.empty() && it != cache.end()) return it->second;
  std::vector<std::shared_ptr<const PakArchive>> paks;
  for (const fs::path& p : files)
    if (auto pak = open_game_pak(p, ctx)) paks.push_back(std::move(pak));
  if (!key.empty()) cache[key] = paks;
  return paks;
}

GameDir on_disk(const fs::path& dir, std::string reason, const Context& ctx) {
  GameDir g;
  g.dir = dir;
  g.shown = dir.string();
  g.reason = std::move(reason);
  g.paks = game_paks(dir, ctx);
  return g;
}

}  // namespace

bool inside(const fs::path& root, const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return false;
  const fs::path real_root = fs::weakly_canonical(root, ec);
  if (ec) return false;
  const fs::path real = fs::weakly_canonical(p, ec);
  if (ec) return false;
  const auto [r, q] = std::mismatch(real_root.begin(), real_root.end(), real.begin(), real.end());
  return r == real_root.end();
}

std::string FileRef::identity() const {
  std::error_code ec;
  if (entry) return fs::weakly_canonical(path, ec).string() + ":" + md2::ascii_lower(md2::game_path(entry->name));
  return fs::weakly_canonical(path, ec).string();
}

std::string model_path(const Input& model) {
  if (model.pak) return md2::game_path(model.entry->name);
  std::error_code ec;
  return fs::absolute(model.file, ec).generic_string();
}

std::string folder_key(const Input& model) {
  const std::string dir = fs::path(model_path(model)).parent_path().generic_string();
  return model.pak ? model.pak->shown + ":" + md2::ascii_lower(dir) : dir;
}

std::string FileRef::filename() const {
  return fs::path(entry ? md2::game_path(entry->name) : path.string()).filename().string();
}
std::string FileRef::stem() const { return fs::path(filename()).stem().string(); }

ReadResult read_ref(const FileRef& f, uint64_t max_bytes) {
  if (f.entry) return read_range(f.path, f.entry->offset, f.entry->length, max_bytes);
  return read_file(f.path, max_bytes);
}

Input input_of(const FileRef& f, const fs::path& rel) {
  return {f.shown, f.path, f.pak, f.entry, rel, false, nullptr, {}, {}};
}

FileRef disk_ref(const fs::path& p) { return {p.string(), p, nullptr, nullptr}; }
FileRef pak_ref(const std::shared_ptr<const PakArchive>& pak, const md2::PakEntry& e) {
  return {pak->shown + ":" + e.name, pak->path, pak, &e};
}

const FileRef* Folder::find(const std::string& filename) const {
  const std::string want = md2::ascii_lower(filename);
  for (const FileRef& f : files)
    if (md2::ascii_lower(f.filename()) == want) return &f;
  return nullptr;
}

Folder model_folder(const Input& model) {
  Folder out;
  if (model.pak) {
    const std::string dir = md2::ascii_lower(fs::path(model_path(model)).parent_path().generic_string());
    out.shown = model.pak->shown + ":" + dir;
    for (const md2::PakEntry& e : model.pak->index.entries)
      if (md2::ascii_lower(fs::path(md2::game_path(e.name)).parent_path().generic_string()) == dir)
        out.files.push_back(pak_ref(model.pak, e));
  } else {
    const fs::path dir = model.file.has_parent_path() ? model.file.parent_path() : fs::path(".");
    out.shown = dir.string();
    std::error_code ec;
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
      if (inside(dir, it->path())) out.files.push_back(disk_ref(it->path()));
  }
  std::sort(out.files.begin(), out.files.end(),
            [](const FileRef& a, const FileRef& b) { return a.filename() < b.filename(); });
  return out;
}

std::optional<FileRef> GameDir::find(const std::string& name, bool* refused) const {
  const std::string p = md2::game_path(name);
  if (!md2::unsafe_path_reason(p).empty()) return std::nullopt;
  // The model's own archive alone, else the game folder's archives (in search order), then disk.
  std::vector<const md2::PakIndex*> indexes;
  const std::vector<std::shared_ptr<const PakArchive>> own = {pak};
  const auto& archives = pak ? own : paks;
  for (const auto& a : archives) indexes.push_back(&a->index);
  if (const auto hit = md2::find_in_paks(indexes, p))
    return pak_ref(archives[hit->archive], archives[hit->archive]->index.entries[hit->entry]);
  if (pak || dir.empty()) return std::nullopt;
  const fs::path candidate = dir / p;
  std::error_code ec;
  if (!fs::is_regular_file(candidate, ec)) return std::nullopt;
  if (inside(dir, candidate)) return disk_ref(candidate);
  if (refused) *refused = true;
  return std::nullopt;
}

// A skin name points at the game folder only when the folder it names holds game data too: a
// hostile name must not make an arbitrary ancestor (the home folder, '/') a root to read from.
fs::path named_game_dir(const fs::path& dir, const md2::Model& m) {
  for (const std::string& name : m.skins) {
    if (!md2::unsafe_path_reason(md2::game_path(name)).empty()) continue;
    if (const fs::path up = tail_match(dir, name); !up.empty() && holds_game_data(up)) return up;
  }
  return {};
}

GameDir find_game_dir(const Input& model, const md2::Model& m, const std::string& flag, const Context& ctx) {
  if (!flag.empty()) return on_disk(flag, "--game-dir", ctx);
  if (model.pak) {
    GameDir g;
    g.pak = model.pak;
    g.shown = model.pak->shown;
    g.reason = "the model's archive";
    return g;
  }
  std::error_code ec;
  const fs::path dir = fs::absolute(model.file, ec).parent_path();
  if (const fs::path up = named_game_dir(dir, m); !up.empty())
    return on_disk(up, "skin names match the model's path, and it holds pics/ or pak*.pak", ctx);
  // A game folder is a few levels up at most (baseq2/models/monsters/tank/tris.md2 is four).
  fs::path up = dir;
  for (int level = 0; level < md2::kGameFolderSearchLevels && !up.empty(); ++level, up = up.parent_path()) {
    if (holds_game_data(up)) return on_disk(up, "holds pics/ or pak*.pak", ctx);
    if (up == up.parent_path()) break;
  }
  return {};
}

}  // namespace md2tool
