// catalog: one model gathered (decode, clips, skins, verdicts, diagnostics, readme) and its
// page written; the previews and the .glb are catalog_render.cpp's.
#include "catalog_model.hpp"

#include <cstring>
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
#include "outputs/files.hpp"
#include "resolve/skins.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

constexpr uint64_t kMaxReadme = uint64_t{256} << 10;

// The folder a model sits in as the index shows it: the path as given, or archive:folder/.
std::string folder_of(const Input& in) {
  if (in.pak) return in.pak->shown + ":" + fs::path(model_path(in)).parent_path().generic_string();
  return in.file.parent_path().generic_string();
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
  e.readme_name = pick->shown;
  e.readme = r.error.empty() ? md2::readme_text(r.bytes) : "(not shown: " + r.error + ")";
}

void take_decode(const Loaded& l, CatalogEntry& e) {
  const md2::DecodeResult& d = l.result;
  e.decoded = d.ok() && l.read_error.empty();
  e.header_read = d.header_read;
  e.header = d.header;
  e.file_size = d.file_size;
  e.engines = d.engines;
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
    e.skins.push_back({f.name, f.file.shown, how, loaded});
  }
  if (p.weapon)
    for (const md2::GltfSkin& s : p.weapon->skins) e.skins.push_back({s.name, p.weapon->input.name, "weapon", true});
  e.weapon = p.weapon.has_value();
}

}  // namespace

std::string CatalogEntry::severity() const {
  if (!decoded || !error.empty()) return "error";
  std::string worst = "clean";
  for (const md2::Diagnostic& d : diagnostics) {
    if (d.severity == md2::Severity::error) return "error";
    if (d.severity == md2::Severity::warning) worst = "warning";
    if (d.severity == md2::Severity::note && worst == "clean") worst = "note";
  }
  return worst;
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
  e.name = input.name;
  e.folder = folder_of(input);
  e.id = site_name(input.name);
  std::ostringstream log;  // shown on the page, then printed as the other commands print it
  Context sub{log, log, job.verbosity, job.max_output, job.stats, false};
  Prepared p;
  const int prepared = prepare(run.render, run.still, input, sub, p);
  take_decode(p.loaded, e);
  int status = kExitOk;
  if (e.decoded) {
    e.clips = p.clips;
    list_skins(input, p, e);
  }
  if (prepared == kExitOk) status = make_outputs(run, input, p, e, sub);
  if (prepared != kExitOk && e.error.empty()) e.error = "not drawn: see the messages below";
  read_readme(input, e);
  e.messages = log.str();
  job.err << e.messages;
  const std::string page_rel = "m/" + e.id + ".html";
  if (!put_if_changed(run, page_rel, model_page(run, e), job)) return kExitCannotWrite;
  e.files.insert(e.files.begin(), page_rel);
  return status;
}

}  // namespace md2tool
