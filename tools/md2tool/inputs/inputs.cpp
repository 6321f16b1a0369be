#include "inputs.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <fstream>
#include <iostream>
#include <optional>
#include <ostream>
#include <system_error>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "base/report.hpp"
#include "batch.hpp"
#include "options/shared.hpp"
#include "player.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

constexpr uint64_t kMaxModel = uint64_t{1} << 30;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && md2::ascii_lower(s.substr(s.size() - suffix.size())) == suffix;
}

// The first four bytes of a file ("" when it cannot be read).
std::string magic(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char b[4] = {};
  if (!in.read(b, 4)) return {};
  return std::string(b, 4);
}

std::string entry_magic(const PakArchive& pak, const md2::PakEntry& e) {
  if (e.length < 4) return {};
  ReadResult r = read_range(pak.path, e.offset, 4);
  return r.error.empty() ? std::string(reinterpret_cast<const char*>(r.bytes.data()), 4) : std::string();
}

// The folder an argument names its inputs below, as typed: "/q2/players/" -> "/q2/", "x.md2" -> "".
// An ARCHIVE:ENTRY argument's folder is its archive's.
std::string argument_folder(std::string arg) {
  while (arg.size() > 1 && arg.back() == '/') arg.pop_back();
  const std::size_t slash = arg.rfind('/');
  return slash == std::string::npos ? std::string() : arg.substr(0, slash + 1);
}

struct Collector {
  const Context& ctx;
  bool strict;
  InputList list;
  fs::path base;  // --relative-to, absolute and normal; empty without it

  void fail(const std::string& arg, int status) {
    list.failed.push_back(arg);
    if (list.status == kExitOk) list.status = status;
  }

  // --relative-to: p's path below the base (lexically: a symbolic link is a name like any
  // other, as for find and -r). Outside it, an error: its outputs would have no place there.
  std::optional<fs::path> below_base(const fs::path& p, const std::string& shown) {
    const fs::path rel = fs::absolute(p).lexically_normal().lexically_relative(base);
    if (!rel.empty() && *rel.begin() != "..") return rel;
    report_code(ctx.err, shown, CliCode::USAGE) << "not below --relative-to " << base.string() << '\n';
    fail(shown, kExitUsage);
    return std::nullopt;
  }
  // Where a named file's outputs go: its stem, or its path below the base.
  std::optional<fs::path> file_rel(const fs::path& p, const std::string& shown) {
    if (base.empty()) return p.stem();
    std::optional<fs::path> rel = below_base(p, shown);
    if (rel) rel->replace_extension();
    return rel;
  }
  // The folder an archive's entry paths go below: none, or the archive's folder below the base.
  std::optional<fs::path> pak_prefix(const fs::path& p, const std::string& shown) {
    if (base.empty()) return fs::path();
    std::optional<fs::path> rel = below_base(p, shown);
    if (rel) *rel = rel->parent_path();
    return rel;
  }

  // Every model in an archive: entries named *.md2 or starting with "IDP2".
  void add_pak(const fs::path& path, const std::string& shown, const fs::path& prefix) {
    std::shared_ptr<PakArchive> pak = open_pak(path, shown, strict, ctx);
    if (!pak) return fail(shown, kExitBadInput);
    list.batch = true;
    for (const md2::PakEntry& e : pak->index.entries) {
      if (!ends_with(e.name, ".md2") && entry_magic(*pak, e) != "IDP2") continue;
      list.inputs.push_back(
          {shown + ":" + e.name, path, pak, &e, prefix / fs::path(e.name).replace_extension(), true, nullptr, {}, {}});
    }
  }

  // ARCHIVE:FOLDER/ (pak:players/male/): every model below that folder of the archive.
  bool add_pak_folder(const std::shared_ptr<PakArchive>& pak, const std::string& shown, std::string folder,
                      const fs::path& prefix) {
    while (!folder.empty() && folder.back() == '/') folder.pop_back();
    if (folder.empty()) return false;
    const std::string below = md2::ascii_lower(folder) + "/";
    const std::size_t before = list.inputs.size();
    for (const md2::PakEntry& e : pak->index.entries)
      if (md2::ascii_lower(e.name).starts_with(below) && (ends_with(e.name, ".md2") || entry_magic(*pak, e) == "IDP2"))
        list.inputs.push_back({shown + ":" + e.name,
                               pak->path,
                               pak,
                               &e,
                               prefix / fs::path(e.name).replace_extension(),
                               true,
                               nullptr,
                               {},
                               {}});
    list.batch = list.batch || list.inputs.size() > before + 1;
    return list.inputs.size() > before;
  }

  void add_folder(const fs::path& dir, const std::string& shown, bool recursive) {
    list.batch = true;
    fs::path root = dir;  // what the mirrored paths are relative to
    if (!base.empty()) {
      const fs::path abs = fs::absolute(dir).lexically_normal();
      if (abs != base && !below_base(dir, shown)) return;
      root = base;
    }
    std::vector<fs::path> files;
    std::error_code ec;
    const auto opts = fs::directory_options::skip_permission_denied;
    if (recursive) {
      for (auto it = fs::recursive_directory_iterator(dir, opts, ec); !ec && it != fs::recursive_directory_iterator();
           it.increment(ec))
        if (it->is_regular_file(ec)) files.push_back(it->path());
    } else {
      for (auto it = fs::directory_iterator(dir, opts, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
        if (it->is_regular_file(ec)) files.push_back(it->path());
    }
    if (ec) {
      report_code(ctx.err, shown, CliCode::IO_READ) << "cannot list the folder: " << ec.message() << '\n';
      return fail(shown, kExitBadInput);
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& p : files) {
      const fs::path rel =
          base.empty() ? p.lexically_relative(dir) : fs::absolute(p).lexically_normal().lexically_relative(root);
      const std::string m = magic(p), name = p.filename().string();
      if (m == "PACK" || (m.empty() && ends_with(name, ".pak"))) {
        add_pak(p, p.string(), rel.parent_path());
      } else if (m == "IDP2" || ends_with(name, ".md2")) {
        list.inputs.push_back(
            {p.string(), p, nullptr, nullptr, fs::path(rel).replace_extension(), true, nullptr, {}, {}});
      }
    }
  }

  void add(const std::string& arg, bool recursive) {
    const std::size_t before = list.inputs.size();
    add_one(arg, recursive);
    for (std::size_t i = before; i < list.inputs.size(); ++i) {
      Input& in = list.inputs[i];
      // ARCHIVE:ENTRY names its archive, whose folder is the argument's.
      const std::string folder = argument_folder(in.pak && arg.starts_with(in.pak->shown) ? in.pak->shown : arg);
      if (in.name.starts_with(folder)) in.arg_folder = folder;
    }
  }

  void add_one(const std::string& arg, bool recursive) {
    std::error_code ec;
    if (fs::is_directory(arg, ec)) return add_folder(arg, arg, recursive);
    if (fs::exists(arg, ec)) {
      if (magic(arg) == "PACK") {
        if (const std::optional<fs::path> prefix = pak_prefix(arg, arg)) add_pak(arg, arg, *prefix);
        return;
      }
      if (const std::optional<fs::path> rel = file_rel(arg, arg))
        list.inputs.push_back({arg, arg, nullptr, nullptr, *rel, false, nullptr, {}, {}});
      return;
    }
    // ARCHIVE:ENTRY: the longest prefix before a ':' that is an existing file.
    for (std::size_t colon = arg.rfind(':'); colon != std::string::npos && colon > 0;
         colon = arg.rfind(':', colon - 1)) {
      const std::string archive = arg.substr(0, colon), entry = arg.substr(colon + 1);
      if (!fs::is_regular_file(archive, ec)) continue;
      const std::optional<fs::path> prefix = pak_prefix(archive, arg);
      if (!prefix) return;
      std::shared_ptr<PakArchive> pak = open_pak(archive, archive, strict, ctx);
      if (!pak) return fail(arg, kExitBadInput);
      const md2::PakEntry* e = pak->index.find(entry);
      if (!e && add_pak_folder(pak, archive, entry, *prefix)) return;
      if (!e) {
        const md2::Diagnostic d{md2::Code::PAK_ENTRY_NOT_FOUND, md2::Severity::error, 0, {entry}};
        print_diagnostics(ctx.err, archive, {d});
        return fail(arg, kExitBadInput);
      }
      list.inputs.push_back({archive + ":" + e->name,
                             archive,
                             pak,
                             e,
                             *prefix / fs::path(e->name).replace_extension(),
                             false,
                             nullptr,
                             {},
                             {}});
      return;
    }
    // Not there at all: kept, so the command reports error[IO_READ] for it in its place.
    if (const std::optional<fs::path> rel = file_rel(arg, arg))
      list.inputs.push_back({arg, arg, nullptr, nullptr, *rel, false, nullptr, {}, {}});
  }
};

}  // namespace

std::string name_below_argument(const Input& in, std::string_view name) {
  if (!in.arg_folder.empty() && name.starts_with(in.arg_folder) && name.size() > in.arg_folder.size())
    name.remove_prefix(in.arg_folder.size());
  return std::string(name);
}

std::shared_ptr<PakArchive> open_pak(const fs::path& path, const std::string& shown, bool strict, const Context& ctx) {
  std::error_code ec;
  const uint64_t size = fs::file_size(path, ec);
  if (ec) {
    report_code(ctx.err, shown, CliCode::IO_READ) << "cannot read size: " << ec.message() << '\n';
    return nullptr;
  }
  ReadResult head = read_range(path, 0, std::min<uint64_t>(size, md2::kPakHeaderSize));
  if (!head.error.empty()) {
    report_code(ctx.err, shown, CliCode::IO_READ) << head.error << '\n';
    return nullptr;
  }
  const md2::PakHeaderResult h = md2::parse_pak_header(head.bytes, size);
  if (!h.directory) {
    print_diagnostics(ctx.err, shown, {*h.error});
    return nullptr;
  }
  ReadResult dir = read_range(path, h.directory->offset, h.directory->length, kMaxModel);
  if (!dir.error.empty()) {
    report_code(ctx.err, shown, CliCode::IO_READ) << dir.error << '\n';
    return nullptr;
  }
  auto pak = std::make_shared<PakArchive>();
  pak->path = path;
  pak->shown = shown;
  pak->size = size;
  pak->index = md2::parse_pak_directory(dir.bytes, *h.directory, size);
  std::vector<md2::Diagnostic> diags = pak->index.diagnostics;
  if (strict)
    for (md2::Diagnostic& d : diags)
      if (d.severity == md2::Severity::warning) d.severity = md2::Severity::error;
  report_diagnostics(ctx, shown, diags);
  for (const md2::Diagnostic& d : diags)
    if (d.severity == md2::Severity::error) return nullptr;
  return pak;
}

void report_model_skipped(std::ostream& os, const std::string& name) {
  report_code(os, name, CliCode::PLAYER_MODEL_SKIPPED)
      << "not one of the player's models (tris.md2, weapon.md2, w_*.md2, a_*.md2), so not converted with the "
         "folder; name it to convert it\n";
}

// Player bodies get their folder; the other models those folders list are dropped: the
// weapon, VWeps and attachments go with the body, and any other model (a stray copy such as
// "tris (1).md2") is not the player's, so it is noted and converted only when named.
static void group_players(std::vector<Input>& inputs, const Context& ctx) {
  std::vector<std::string> player_dirs;
  const auto file_of = [](const Input& in) { return md2::ascii_lower(fs::path(model_path(in)).filename().string()); };
  for (Input& in : inputs) {
    if (file_of(in) != "tris.md2") continue;  // only a body lists its folder
    in.player = find_player(in, model_folder(in));
    if (in.player) player_dirs.push_back(folder_key(in));
  }
  std::erase_if(inputs, [&](const Input& in) {
    if (!in.listed || in.player ||
        std::find(player_dirs.begin(), player_dirs.end(), folder_key(in)) == player_dirs.end())
      return false;
    if (!md2::is_player_part(file_of(in)) && ctx.verbosity >= 0) report_model_skipped(ctx.err, in.name);
    return true;
  });
}

PathList read_path_list(std::istream& in, bool nul_separated) {
  const char sep = nul_separated ? '\0' : '\n';
  PathList list;
  std::string entry;
  uint64_t total = 0, entry_start = 0;
  const auto refuse = [&](std::string why, uint64_t at) {
    list.paths.clear();
    list.error = std::move(why);
    list.offset = at;
    return list;
  };
  const auto too_long = [&] {
    return refuse("entry " + std::to_string(list.paths.size() + 1) + " is longer than " +
                      std::to_string(kMaxListEntry) + " bytes",
                  entry_start);
  };
  // One entry ends: a CRLF line's '\r' is not part of the path.
  const auto take = [&] {
    if (!nul_separated && !entry.empty() && entry.back() == '\r') entry.pop_back();
    if (entry.size() > kMaxListEntry) return false;
    if (!entry.empty()) list.paths.push_back(std::move(entry));
    entry.clear();
    return true;
  };
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    const auto got = static_cast<std::size_t>(in.gcount());
    const uint64_t base = total;
    total += got;
    if (total > kMaxListBytes)
      return refuse("the list is larger than " + std::to_string(kMaxListBytes >> 20) + " MiB; split it", kMaxListBytes);
    for (std::size_t i = 0; i < got; ++i) {
      if (buf[i] == sep) {
        if (!take()) return too_long();
        entry_start = base + i + 1;
      } else if (buf[i] == '\0') {  // a path cannot hold one; find -print0 wrote this list
        return refuse(
            "entry " + std::to_string(list.paths.size() + 1) + " holds a NUL byte: a NUL-separated list needs -0",
            base + i);
      } else {
        if (entry.size() > kMaxListEntry) return too_long();  // the room for a '\r' is used up
        entry.push_back(buf[i]);
      }
    }
  }
  if (in.bad()) return refuse("cannot read the list", total);
  if (!take()) return too_long();
  return list;
}

InputList collect_inputs(const std::vector<std::string>& args, bool recursive, bool strict, const Context& ctx) {
  BatchOptions b;
  b.recursive = recursive;
  return collect_inputs(args, b, strict, ctx);
}

// --files-from's paths: "-" is standard input (the only place the tool reads it).
static bool read_files_from(const BatchOptions& b, std::vector<std::string>& paths, const Context& ctx) {
  const std::string& shown = b.files_from;
  PathList list;
  if (shown == "-") {
    list = read_path_list(std::cin, b.null_separated);
  } else {
    std::error_code ec;
    if (fs::is_directory(shown, ec)) {
      report_code(ctx.err, shown, CliCode::IO_READ)
          << "--files-from needs a list file, not a folder (give the folder as an argument)\n";
      return false;
    }
    std::ifstream in(shown, std::ios::binary);
    if (!in) {
      report_code(ctx.err, shown, CliCode::IO_READ)
          << "cannot open the list: " << std::error_code(errno, std::generic_category()).message() << '\n';
      return false;
    }
    list = read_path_list(in, b.null_separated);
  }
  if (!list.error.empty()) {
    report_code(ctx.err, (shown == "-" ? std::string("<stdin>") : shown), CliCode::INPUT_LIST, list.offset)
        << list.error << '\n';
    return false;
  }
  paths.insert(paths.end(), std::make_move_iterator(list.paths.begin()), std::make_move_iterator(list.paths.end()));
  return true;
}

InputList collect_inputs(const std::vector<std::string>& args, const BatchOptions& b, bool strict, const Context& ctx) {
  std::vector<std::string> all = args;
  if (!b.files_from.empty() && !read_files_from(b, all, ctx)) return {{}, {}, kExitBadInput, true};
  if (args.empty() && b.files_from.empty()) {
    report_code(ctx.err, "md2tool", CliCode::USAGE)
        << "no inputs: name MD2 files, folders or archives, or a list of them with --files-from LIST\n"
           "Run 'md2tool COMMAND --help' for usage.\n";
    return {{}, {}, kExitUsage, false};
  }
  Collector c{ctx, strict, {}, {}};
  if (!b.relative_to.empty()) c.base = fs::absolute(b.relative_to).lexically_normal();
  // lexically_normal keeps a trailing separator ("dir/"), which lexically_relative then sees
  // as an empty last component.
  if (!c.base.empty() && !c.base.has_filename()) c.base = c.base.parent_path();
  for (const std::string& a : all) c.add(a, b.recursive);
  group_players(c.list.inputs, ctx);
  // A list is a batch even of one: a shard always ends with its summary, whatever its size.
  c.list.batch = c.list.batch || all.size() > 1 || !b.files_from.empty();
  return std::move(c.list);
}

ReadResult read_input(const Input& in, uint64_t max_bytes) {
  if (in.pak) return read_range(in.file, in.entry->offset, in.entry->length, max_bytes);
  return read_file(in.file, max_bytes);
}

}  // namespace md2tool
