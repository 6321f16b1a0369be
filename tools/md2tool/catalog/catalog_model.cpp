// catalog: one model gathered (decode, clips, skins, verdicts, diagnostics, readme) and its
// page written; the previews and the .glb are catalog_render.cpp's.
#include "catalog_model.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <optional>
#include <sstream>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "catalog_html.hpp"
#include "catalog_page.hpp"
#include "catalog_render.hpp"
#include "inputs/gamefs.hpp"
#include "inputs/inputs.hpp"
#include "inputs/load.hpp"
#include "inputs/player.hpp"
#include "outputs/files.hpp"
#include "resolve/skins.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

constexpr uint64_t kMaxReadme = uint64_t{256} << 10;

// The name the site shows: below the argument's folder (players/male/tris.md2 for an argument
// /q2/players/), a player by its folder (players/male).
std::string shown_name(const Input& in) {
  std::string n = name_below_argument(in, in.name);
  if (!in.player) return n;
  const std::size_t slash = n.rfind('/');
  return slash == std::string::npos ? in.player->name : n.substr(0, slash);
}

// The folder a model sits in as the index shows it: its shown name's, archive: for an entry at
// the archive's top, "" beside the argument.
std::string folder_of(const Input& in, const std::string& shown) {
  const std::size_t slash = shown.rfind('/');
  if (slash != std::string::npos && (!in.pak || slash > shown.rfind(':'))) return shown.substr(0, slash);
  if (in.pak) return shown.substr(0, shown.rfind(':') + 1);
  return {};
}

// The readme beside the model (author, licence): <stem>.txt, else the folder's first .txt.
void read_readme(const Input& in, CatalogEntry& e) {
  const Folder folder = model_folder(in);
  const std::string stem = md2::ascii_lower(fs::path(model_path(in)).stem().string());
  const FileRef* pick = nullptr;
  for (const FileRef& f : folder.files) {
    if (!md2::ascii_lower(f.filename()).ends_with(".txt")) continue;
    if (!pick || md2::ascii_lower(f.stem()) == stem) pick = &f;
    if (md2::ascii_lower(f.stem()) == stem) break;
  }
  if (!pick) return;
  ReadResult r = read_ref(*pick, kMaxReadme);
  e.readme_name = name_below_argument(in, pick->shown);
  e.readme = r.error.empty() ? md2::readme_text(r.bytes) : "(not shown: " + r.error + ")";
}

void take_decode(const Loaded& l, const std::string& file, CatalogEntry& e) {
  const md2::DecodeResult& d = l.result;
  e.decoded = d.ok() && l.read_error.empty();
  e.header_read = d.header_read;
  e.header = d.header;
  e.file_size = d.file_size;
  e.parts.push_back({file, "model", l.read_error, d.engines});
  e.diagnostics = d.diagnostics;
  e.error = l.read_error;
  if (d.model) {
    e.skin_names = d.model->skins;
    for (const md2::Frame& f : d.model->frames) e.frame_names.push_back(f.name);
  }
  for (const md2::Diagnostic& g : d.diagnostics)
    if (e.error.empty() && g.severity == md2::Severity::error)
      e.error = std::string(md2::code_info(g.code).name) + ": " + md2::message(g);
}

// The skins as prepare()'s lookup found them, and whether each was read (skins that are not
// images, or pictures of the wrong shape in a player folder, are found but not loaded).
void list_skins(const Input& in, const Prepared& p, CatalogEntry& e) {
  std::string how = in.player ? "player folder" : "named in the MD2";
  if (!in.player)
    for (const md2::Diagnostic& g : p.lookup.diagnostics)
      if (g.code == md2::Code::SKIN_GUESSED) how = "guessed from the file names (SKIN_GUESSED)";
  for (const FoundSkin& f : p.lookup.skins) {
    bool loaded = false;
    for (const md2::GltfSkin& s : p.skins) loaded = loaded || s.name == f.name;
    e.skins.push_back({f.name, name_below_argument(in, f.file.shown), how, loaded});
  }
  if (p.weapon)
    for (const md2::GltfSkin& s : p.weapon->skins)
      e.skins.push_back({s.name, name_below_argument(in, p.weapon->input.name), "weapon", true});
  e.weapon = p.weapon.has_value();
}

// A player's weapon and VWeps beside the body, each judged by its own bytes and skins.
void list_parts(const Input& in, CatalogEntry& e) {
  if (!in.player) return;
  if (!e.parts.empty()) e.parts.front().role = "player body";
  for (const PartVerdicts& v : judge_player_parts(*in.player)) {
    const std::string name = name_below_argument(in, v.file);
    const bool weapon = md2::ascii_lower(std::filesystem::path(name).filename().string()) == "weapon.md2";
    e.parts.push_back({name, weapon ? "weapon" : "vwep", v.error, v.engines});
  }
}

// The log as the page shows it, each line's file named as the site names it, and each line
// that has a code as a note.
void take_log(const Input& in, const std::string& log, CatalogEntry& e) {
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    e.messages += name_below_argument(in, line) + '\n';
    if (std::optional<PrintedLine> l = parse_printed_line(line)) {
      l->file = name_below_argument(in, l->file);
      e.notes.push_back(std::move(*l));
    }
  }
}

// The job's own stream gets the lines as the other commands print them: errors only with -q.
void print_log(const std::string& text, const Context& job) {
  if (job.verbosity >= 0) {
    job.err << text;
    return;
  }
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (is_error_line(line)) job.err << line << '\n';
}

}  // namespace

std::string CatalogEntry::severity() const {
  if (!decoded || !error.empty()) return "error";
  int worst = 3;  // error 0, warning 1, note 2, clean 3
  const auto rank = [](std::string_view s) { return s == "error" ? 0 : s == "warning" ? 1 : s == "note" ? 2 : 3; };
  for (const md2::Diagnostic& d : diagnostics) worst = std::min(worst, rank(md2::to_string(d.severity)));
  for (const PrintedLine& l : notes) worst = std::min(worst, rank(l.severity));
  return std::array<const char*, 4>{"error", "warning", "note", "clean"}[static_cast<std::size_t>(worst)];
}

bool put_if_changed(CatalogRun& run, const std::string& rel, std::string_view bytes, Context& job) {
  const fs::path path = run.site / rel;
  const ReadResult old = read_file(path, bytes.size());
  if (old.error.empty() && old.bytes.size() == bytes.size() &&
      (bytes.empty() || std::memcmp(old.bytes.data(), bytes.data(), bytes.size()) == 0)) {
    ++run.unchanged;
    return true;
  }
  OutputSet set(job);
  if (!set.put(path, std::as_bytes(std::span(bytes.data(), bytes.size())))) return false;
  ++run.written;
  return true;
}

int catalog_one(CatalogRun& run, const Input& input, Context& job, CatalogEntry& e) {
  e.input = input.name;
  e.name = shown_name(input);
  e.folder = folder_of(input, e.name);
  e.id = site_name(e.name, input.name);
  // Every line is wanted for the page, -q or not; job.err gets what its verbosity shows.
  std::ostringstream log;
  Context sub{log, log, std::max(job.verbosity, 0), job.max_output, job.stats, false};
  Prepared p;
  const int prepared = prepare(run.render, run.still, input, sub, p);
  take_decode(p.loaded, name_below_argument(input, input.name), e);
  int status = kExitOk;
  if (e.decoded) {
    e.clips = p.clips;
    list_skins(input, p, e);
  }
  if (prepared == kExitOk) status = make_outputs(run, input, p, e, sub);
  if (prepared != kExitOk && e.error.empty()) e.error = "not drawn: see the messages below";
  if (e.decoded) list_parts(input, e);
  read_readme(input, e);
  take_log(input, log.str(), e);
  print_log(log.str(), job);
  if (input.player) {  // the listing of the folder noted them once already: the page only
    std::ostringstream strays;
    for (const FileRef& f : stray_models(*input.player)) report_model_skipped(strays, f.shown);
    take_log(input, strays.str(), e);
  }
  const std::string page_rel = "m/" + e.id + ".html";
  if (!put_if_changed(run, page_rel, model_page(run, e), job)) return kExitCannotWrite;
  e.files.insert(e.files.begin(), page_rel);
  return status;
}

}  // namespace md2tool
