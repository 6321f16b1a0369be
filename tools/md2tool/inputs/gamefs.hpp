// A model's surroundings as the engine sees them: the files in its folder (on disk or in its
// PAK) and its game folder (the one that plays baseq2), found the way a tool inside the game
// would. Everything read through here stays inside the model's folder or the game folder.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/context.hpp"
#include "base/io.hpp"
#include "inputs.hpp"

namespace md2tool {

struct Context;

// A file next to a model or in its game folder: on disk, or an entry of a PAK archive.
struct FileRef {
  std::string shown;                      // in messages: the path, or archive:entry
  std::filesystem::path path;             // the file on disk (the archive, for an entry)
  std::shared_ptr<const PakArchive> pak;  // set for an entry; keeps it alive
  const md2::PakEntry* entry = nullptr;
  std::string filename() const;  // the last path component
  std::string stem() const;      // filename without its extension
  // The same for two names of one file: the real path on disk, or the archive and entry.
  std::string identity() const;
};
FileRef disk_ref(const std::filesystem::path& p);
// True when `p` is a regular file whose real location (links resolved) is inside `root`.
bool inside(const std::filesystem::path& root, const std::filesystem::path& p);
FileRef pak_ref(const std::shared_ptr<const PakArchive>& pak, const md2::PakEntry& e);
ReadResult read_ref(const FileRef& f, uint64_t max_bytes);
// An Input for a model found as a FileRef (a player's weapon).
Input input_of(const FileRef& f, const std::filesystem::path& rel);

// The regular files directly inside a model's folder, sorted by name. A file on disk is listed
// only when its real location is inside the folder (links out are left out).
struct Folder {
  std::string shown;  // the folder in messages
  std::vector<FileRef> files;
  const FileRef* find(const std::string& filename) const;  // ASCII case-insensitive
};
Folder model_folder(const Input& model);

struct GameDir {
  std::string shown;                                    // "" when none was found
  std::string reason;                                   // why this folder
  std::filesystem::path dir;                            // on disk; empty for an archive
  std::shared_ptr<const PakArchive> pak;                // the model's own archive
  std::vector<std::shared_ptr<const PakArchive>> paks;  // pak*.pak in dir, searched first
  // A game path (models/x/skin.pcx): in the archives (the highest-numbered first, as id's
  // file system searches them), then on disk below dir. `refused` when it exists on disk but
  // leads outside the folder.
  std::optional<FileRef> find(const std::string& game_path, bool* refused = nullptr) const;
  bool empty() const { return shown.empty(); }
};
// --game-dir wins; a model inside a PAK has that PAK; else a skin name whose folders are the
// tail of the model's folder (models/items/ammo/bullets/mgclip/skin.pcx); else the nearest
// folder at or above the model's that holds pics/ or pak*.pak.
GameDir find_game_dir(const Input& model, const md2::Model& m, const std::string& flag, const Context& ctx);

// A model's own path with '/' separators: its entry name inside a PAK ('\\' read as '/'), or
// its absolute path on disk. Every folder question about a model starts from it.
std::string model_path(const Input& model);
// The folder a model sits in, as a key: two models share it when they are in one folder.
std::string folder_key(const Input& model);

}  // namespace md2tool
