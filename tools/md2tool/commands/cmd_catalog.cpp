// md2tool catalog: a static site of many models (index.html, a page per model with its
// previews, verdicts, diagnostics and readme, and its .glb) that opens from the disk.
#include <filesystem>
#include <ostream>

#include <CLI/CLI.hpp>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "catalog/catalog_assets.hpp"
#include "catalog/catalog_html.hpp"
#include "catalog/catalog_manifest.hpp"
#include "catalog/catalog_model.hpp"
#include "catalog/catalog_page.hpp"
#include "catalog/catalog_viewer.hpp"
#include "commands.hpp"
#include "inputs/batch.hpp"
#include "inputs/inputs.hpp"
#include "options/catalog.hpp"
#include "resolve/clips.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

// What every output depends on besides the model: the flags, and the files they name.
std::string options_key(const CatalogOptions& o) {
  Hash64 h;
  h.add(MD2TOOL_VERSION).add(std::to_string(o.size)).add(std::to_string(o.anim_size));
  h.add(o.no_animation ? "still" : "animated").add(o.compress).add(o.clips).add(o.strict ? "strict" : "");
  h.add(o.game_dir);
  for (const std::string& f : {o.clips, o.palette})
    if (!f.empty() && fs::is_regular_file(f)) h.add(read_file(f, uint64_t{64} << 20).bytes);
  return h.hex();
}

void set_up(const CatalogOptions& o, CatalogRun& run) {
  run.render.clips = o.clips;
  run.render.game_dir = o.game_dir;
  run.render.palette = o.palette;
  run.render.strict = o.strict;
  run.still.width = run.still.height = o.size;
  run.moving.width = run.moving.height = o.anim_size;
  run.convert.clips = o.clips;
  run.convert.game_dir = o.game_dir;
  run.convert.palette = o.palette;
  run.convert.strict = o.strict;
  run.convert.compress = o.compress;
  run.options_key = options_key(o);
  run.previous = read_manifest(run.site / "catalog.json");
}

bool check_flags(const CatalogOptions& o, const Context& ctx) {
  if (!is_clip_mode(o.clips) && !fs::is_regular_file(o.clips)) {
    report_code(ctx.err, "md2tool", CliCode::USAGE)
        << "--clips " << o.clips << ": not a clip mode (auto, stem, q2player, none) nor a file\n";
    return false;
  }
  if (!o.viewer.empty())
    if (const std::string missing = viewer_missing(o.viewer); !missing.empty()) {
      report_code(ctx.err, o.viewer, CliCode::CATALOG_VIEWER_MISSING)
          << "--viewer: no " << missing << " here: give the folder of the three npm package (node_modules/three)\n";
      return false;
    }
  return true;
}

// The files every page shares, the index and the manifest; false after IO_WRITE.
bool write_site(CatalogRun& run, const std::vector<CatalogEntry>& entries, Context& ctx) {
  if (!put_if_changed(run, "catalog.css", catalog_css(), ctx)) return false;
  if (!put_if_changed(run, "catalog.js", catalog_js(), ctx)) return false;
  if (!write_viewer(run, ctx)) return false;
  if (!put_if_changed(run, "index.html", index_page(run, entries), ctx)) return false;
  return put_if_changed(run, "catalog.json", manifest_text(entries), ctx);
}

}  // namespace

CLI::App* register_catalog(CLI::App& app, CatalogOptions& o) {
  CLI::App* c = app.add_subcommand(
      "catalog", "Write a static web site of many models: previews, clips, skins, verdicts, diagnostics, .glb");
  c->add_option("files", o.files, "MD2 files, folders, PAK archives, ARCHIVE.pak:ENTRY or player folders");
  c->add_option("-o,--output", o.output, "The site's folder (created; only files inside it are written)")->required();
  c->add_option("--size", o.size, "Side of the still preview in pixels")
      ->check(CLI::Range(16u, 2048u))
      ->capture_default_str();
  c->add_option("--anim-size", o.anim_size, "Side of the animated preview in pixels")
      ->check(CLI::Range(16u, 1024u))
      ->capture_default_str();
  c->add_flag("--no-animation", o.no_animation, "Stills only: no animated GIF per model");
  c->add_option("--compress", o.compress,
                "The .glb (the download and the 3D view): meshopt (EXT_meshopt_compression), or none (float)")
      ->check(CLI::IsMember({"none", "meshopt"}))
      ->capture_default_str();
  c->add_option("--clips", o.clips, "How frames are grouped into clips (as for convert)")->capture_default_str();
  c->add_option("--game-dir", o.game_dir, "A baseq2-style folder that skin names are relative to")
      ->check(CLI::ExistingDirectory);
  c->add_option("--palette", o.palette, "Palette for PCX skins that carry none (as for convert)")
      ->check(CLI::ExistingFile);
  c->add_option("--viewer", o.viewer,
                "A copy of the three npm package (node_modules/three): each page gets a 3D view of the .glb "
                "playing its clips and switching its skins; the site holds a copy of the files it needs")
      ->type_name("DIR");
  c->add_flag("--force", o.force, "Redraw and reconvert every model, even when its bytes are unchanged");
  c->add_flag("--strict", o.strict, "Treat warnings as errors");
  add_batch_flags(c, o.batch, true);
  return c;
}

int run_catalog(const CatalogOptions& o, Context& ctx) {
  if (!check_flags(o, ctx)) return kExitUsage;
  CatalogRun run(o, fs::path(o.output));
  std::error_code ec;
  fs::create_directories(run.site / "m", ec);
  if (ec) {
    report_code(ctx.err, (run.site / "m").string(), CliCode::IO_WRITE)
        << "cannot create folder: " << ec.message() << '\n';
    return kExitCannotWrite;
  }
  set_up(o, run);
  run.animate = !o.no_animation;  // GIFs are md2::encode_gif's: no OpenImageIO needed
  const InputList inputs = collect_inputs(o.files, o.batch, o.strict, ctx);
  std::vector<CatalogEntry> entries(inputs.inputs.size());
  int status =
      run_batch(inputs, o.batch, {.writes = false, .generic_json = true}, ctx, [&](const Input& in, Context& job) {
        const auto i = static_cast<std::size_t>(&in - inputs.inputs.data());
        return catalog_one(run, in, job, entries[i]);
      });
  if (!write_site(run, entries, ctx)) return kExitCannotWrite;
  const std::size_t removed = remove_stale(run.site, run.previous, entries);
  if (ctx.verbosity >= 0)
    ctx.err << "catalog: " << entries.size() << " models, " << run.rendered << " drawn, " << run.written
            << " files written, " << run.unchanged << " unchanged, " << removed
            << " removed: " << (run.site / "index.html").string() << '\n';
  if (status == kExitOk && run.no_gl) status = kExitUnavailable;
  return status;
}

}  // namespace md2tool
