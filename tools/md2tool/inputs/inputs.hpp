// What a command works on: the arguments expanded into models. An argument is an MD2 file, a
// folder (its files; with -r every subfolder too; models are found by content, "IDP2", or by
// a .md2 name), a Quake 2 PAK archive (every model inside), or ARCHIVE.pak:ENTRY (one model).
// More arguments can come from a list (--files-from), one a line or NUL-separated.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "base/context.hpp"
#include "base/io.hpp"
#include "md2/md2.hpp"
#include "options/shared.hpp"

namespace md2tool {

struct Context;
struct ReadResult;
struct PlayerFolder;
struct BatchOptions;

// An opened PAK: its directory, read and checked once, shared by the models inside.
struct PakArchive {
  std::filesystem::path path;
  std::string shown;  // as messages name it
  uint64_t size = 0;
  md2::PakIndex index;
};

struct Input {
  std::string name;                       // in messages: the path, or archive:entry
  std::filesystem::path file;             // the file on disk (the archive, for an entry)
  std::shared_ptr<const PakArchive> pak;  // null for a plain file
  const md2::PakEntry* entry = nullptr;   // the entry in pak
  // Where its outputs go under --out-dir, without an extension: the file's stem for a file
  // argument, its path below the folder for a folder's, the entry's path for a PAK's
  // (models/monsters/tank/tris).
  std::filesystem::path rel;
  bool listed = false;  // found by listing a folder or an archive (not named as an argument)
  // Set for a player's body (players/NAME/tris.md2): its weapon and skins come with it.
  std::shared_ptr<const PlayerFolder> player;
  // convert -o X.md2 of several glTF/OBJ files: the inputs after this one, whose animations
  // follow its own in one MD2 (md2::merge_imports).
  std::vector<Input> joined;
  // The folder of the argument it came from, as given, with its '/' ("" for an argument in
  // the current folder, or a name that does not start with it): a catalog leaves it off.
  std::string arg_folder;
};

// note[PLAYER_MODEL_SKIPPED] for a model in a player's folder that is not one of its parts.
void report_model_skipped(std::ostream& os, const std::string& name);

// `name` (the input's, or a file beside it) without the argument's folder: players/male/tris.md2
// for an argument /home/q2/players/, male/tris.md2 for /home/q2/players/male.
std::string name_below_argument(const Input& in, std::string_view name);

struct InputList {
  std::vector<Input> inputs;
  std::vector<std::string> failed;  // arguments that could not be expanded (errors printed)
  int status = 0;                   // the first such failure's exit code
  bool batch = false;               // several inputs, or a folder or archive argument
};

// --files-from: the paths a list names. A list is text from find, a shard of one, or a file a
// person wrote; its size and each entry's are bounded so a wrong file (a model, /dev/zero) is
// refused instead of read into memory whole.
constexpr uint64_t kMaxListBytes = uint64_t{64} << 20;
constexpr std::size_t kMaxListEntry = 4096;  // PATH_MAX on Linux
struct PathList {
  std::vector<std::string> paths;
  std::string error;    // why the list was refused (then paths is empty)
  uint64_t offset = 0;  // the byte of the list where it was refused
};
// One path a line (a trailing '\r' dropped: lists written on Windows), or NUL-separated (find
// -print0, names holding newlines); empty entries skipped.
PathList read_path_list(std::istream& in, bool nul_separated);

// Opens an archive: the header and the directory, checked (refused entries are warnings, or
// errors with strict). Null after printing why not.
std::shared_ptr<PakArchive> open_pak(const std::filesystem::path& path, const std::string& shown, bool strict,
                                     const Context& ctx);

// Expands the arguments in order (a folder's files sorted by path). A player folder's body
// brings its weapon and skins; a listed weapon.md2 or w_*.md2 of such a folder is not an
// input of its own. Problems are printed to
// ctx.err: an unreadable argument or a broken archive is a failure; an archive's refused
// entries are warnings (errors with strict), and such an entry is never read.
InputList collect_inputs(const std::vector<std::string>& args, bool recursive, bool strict, const Context& ctx);
// The same with the batch flags: the arguments, then the paths of --files-from's list (standard
// input for "-"), with --relative-to's base for the mirrored output paths. A list that cannot be
// read is fatal (status 2, no inputs): a shard must not quietly convert part of its share. No
// argument and no list is a usage error (status 1, no inputs).
InputList collect_inputs(const std::vector<std::string>& args, const BatchOptions& batch, bool strict,
                         const Context& ctx);

// The input's bytes: the file, or the entry inside its archive.
ReadResult read_input(const Input& in, uint64_t max_bytes);

}  // namespace md2tool
