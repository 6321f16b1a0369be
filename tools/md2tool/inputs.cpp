#include "inputs.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <ostream>
#include <system_error>

#include "cli.hpp"
#include "commands.hpp"
#include "io.hpp"
#include "player.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

constexpr uint64_t kMaxModel = uint64_t{1} << 30;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && lower(s.substr(s.size() - suffix.size())) == suffix;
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

struct Collector {
  const Context& ctx;
  bool strict;
  InputList list;

  void fail(const std::string& arg, int status) {
    list.failed.push_back(arg);
    if (list.status == kExitOk) list.status = status;
  }

  // Every model in an archive: entries named *.md2 or starting with "IDP2".
  void add_pak(const fs::path& path, const std::string& shown, const fs::path& prefix) {
    std::shared_ptr<PakArchive> pak = open_pak(path, shown, strict, ctx);
    if (!pak) return fail(shown, kExitBadInput);
    list.batch = true;
    for (const md2::PakEntry& e : pak->index.entries) {
      if (!ends_with(e.name, ".md2") && entry_magic(*pak, e) != "IDP2") continue;
      list.inputs.push_back({shown + ":" + e.name, path, pak, &e, prefix / fs::path(e.name).replace_extension(), true, nullptr});
    }
  }

  // ARCHIVE:FOLDER/ (pak:players/male/): every model below that folder of the archive.
  bool add_pak_folder(const std::shared_ptr<PakArchive>& pak, const std::string& shown, std::string folder) {
    while (!folder.empty() && folder.back() == '/') folder.pop_back();
    if (folder.empty()) return false;
    const std::string prefix = lower(folder) + "/";
    const std::size_t before = list.inputs.size();
    for (const md2::PakEntry& e : pak->index.entries)
      if (lower(e.name).starts_with(prefix) && (ends_with(e.name, ".md2") || entry_magic(*pak, e) == "IDP2"))
        list.inputs.push_back({shown + ":" + e.name, pak->path, pak, &e, fs::path(e.name).replace_extension(), true, nullptr});
    list.batch = list.batch || list.inputs.size() > before + 1;
    return list.inputs.size() > before;
  }

  void add_folder(const fs::path& dir, const std::string& shown, bool recursive) {
    list.batch = true;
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
      ctx.err << shown << ": error[IO_READ]: cannot list the folder: " << ec.message() << '\n';
      return fail(shown, kExitBadInput);
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& p : files) {
      const fs::path rel = p.lexically_relative(dir);
      const std::string m = magic(p), name = p.filename().string();
      if (m == "PACK" || (m.empty() && ends_with(name, ".pak"))) {
        add_pak(p, p.string(), rel.parent_path());
      } else if (m == "IDP2" || ends_with(name, ".md2")) {
        list.inputs.push_back({p.string(), p, nullptr, nullptr, fs::path(rel).replace_extension(), true, nullptr});
      }
    }
  }

  void add(const std::string& arg, bool recursive) {
    std::error_code ec;
    if (fs::is_directory(arg, ec)) return add_folder(arg, arg, recursive);
    if (fs::exists(arg, ec)) {
      if (magic(arg) == "PACK") return add_pak(arg, arg, {});
      list.inputs.push_back({arg, arg, nullptr, nullptr, fs::path(arg).stem(), false, nullptr});
      return;
    }
    // ARCHIVE:ENTRY: the longest prefix before a ':' that is an existing file.
    for (std::size_t colon = arg.rfind(':'); colon != std::string::npos && colon > 0; colon = arg.rfind(':', colon - 1)) {
      const std::string archive = arg.substr(0, colon), entry = arg.substr(colon + 1);
      if (!fs::is_regular_file(archive, ec)) continue;
      std::shared_ptr<PakArchive> pak = open_pak(archive, archive, strict, ctx);
      if (!pak) return fail(arg, kExitBadInput);
      const md2::PakEntry* e = pak->index.find(entry);
      if (!e && add_pak_folder(pak, archive, entry)) return;
      if (!e) {
        const md2::Diagnostic d{md2::Code::PAK_ENTRY_NOT_FOUND, md2::Severity::error, 0, {entry}};
        print_diagnostics(ctx.err, archive, {d});
        return fail(arg, kExitBadInput);
      }
      list.inputs.push_back({archive + ":" + e->name, archive, pak, e, fs::path(e->name).replace_extension(), false, nullptr});
      return;
    }
    // Not there at all: kept, so the command reports error[IO_READ] for it in its place.
    list.inputs.push_back({arg, arg, nullptr, nullptr, fs::path(arg).stem(), false, nullptr});
  }
};

}  // namespace

std::shared_ptr<PakArchive> open_pak(const fs::path& path, const std::string& shown, bool strict, const Context& ctx) {
  std::error_code ec;
  const uint64_t size = fs::file_size(path, ec);
  if (ec) {
    ctx.err << shown << ": error[IO_READ]: cannot read size: " << ec.message() << '\n';
    return nullptr;
  }
  ReadResult head = read_range(path, 0, std::min<uint64_t>(size, md2::kPakHeaderSize));
  if (!head.error.empty()) {
    ctx.err << shown << ": error[IO_READ]: " << head.error << '\n';
    return nullptr;
  }
  const md2::PakHeaderResult h = md2::parse_pak_header(head.bytes, size);
  if (!h.directory) {
    print_diagnostics(ctx.err, shown, {*h.error});
    return nullptr;
  }
  ReadResult dir = read_range(path, h.directory->offset, h.directory->length, kMaxModel);
  if (!dir.error.empty()) {
    ctx.err << shown << ": error[IO_READ]: " << dir.error << '\n';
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

// Player bodies get their folder; the listed weapons of those folders are dropped.
static void group_players(std::vector<Input>& inputs) {
  std::vector<std::string> player_dirs;
  const auto dir_of = [](const Input& in) {
    return in.pak ? in.pak->shown + ":" + lower(fs::path(in.entry->name).parent_path().generic_string())
                  : fs::absolute(in.file).parent_path().string();
  };
  for (Input& in : inputs) {
    in.player = find_player(in, model_folder(in));
    if (in.player) player_dirs.push_back(dir_of(in));
  }
  std::erase_if(inputs, [&](const Input& in) {
    const std::string file = in.pak ? fs::path(in.entry->name).filename().string() : in.file.filename().string();
    return in.listed && is_player_part(file) && std::find(player_dirs.begin(), player_dirs.end(), dir_of(in)) != player_dirs.end();
  });
}

InputList collect_inputs(const std::vector<std::string>& args, bool recursive, bool strict, const Context& ctx) {
  Collector c{ctx, strict, {}};
  for (const std::string& a : args) c.add(a, recursive);
  group_players(c.list.inputs);
  c.list.batch = c.list.batch || args.size() > 1;
  return std::move(c.list);
}

ReadResult read_input(const Input& in, uint64_t max_bytes) {
  if (in.pak) return read_range(in.file, in.entry->offset, in.entry->length, max_bytes);
  return read_file(in.file, max_bytes);
}

}  // namespace md2tool
