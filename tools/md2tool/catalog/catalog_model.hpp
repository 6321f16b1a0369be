// catalog: what the site shows of one model, gathered the way render-thumbnail and convert
// gather it (render_prepare.hpp), and the outputs made from it. Every string here that comes
// from a file is raw: the pages escape it (catalog_html.hpp).
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "base/context.hpp"
#include "base/report.hpp"
#include "inputs/inputs.hpp"
#include "options/catalog.hpp"
#include "options/convert.hpp"
#include "options/render.hpp"
#include "preview/render_prepare.hpp"

namespace md2tool {

struct CatalogSkin {
  std::string name;  // the variant name
  std::string from;  // the file it was read from (archive:entry inside a PAK)
  std::string how;   // "named in the MD2", "guessed from the file names", "player folder", ...
  bool loaded = false;
};

// A model the entry draws: its body, a player's weapon or a VWep, as the engines judge it.
struct CatalogPart {
  std::string name;   // as the site shows it (below the argument)
  std::string role;   // "model", "player body", "weapon" or "vwep"
  std::string error;  // why it could not be read
  std::vector<md2::EngineVerdict> engines;
};

struct CatalogEntry {
  std::string input;   // the input as messages name it (path, archive:entry)
  std::string name;    // as the site shows it: below the argument's folder; a player by its folder
  std::string folder;  // the folder it sits in, for the index
  std::string id;      // site_name(name, input): the stem of its files in site/m/
  bool decoded = false;
  std::string error;  // why it is not drawn: a read error or its first error diagnostic
  bool header_read = false;
  md2::Header header;
  uint64_t file_size = 0;
  std::vector<md2::Clip> clips;
  std::vector<std::string> skin_names, frame_names;  // as the MD2 stores them
  std::vector<CatalogSkin> skins;
  bool weapon = false;
  std::vector<CatalogPart> parts;            // the body first, then a player's weapon and VWeps
  std::vector<md2::Diagnostic> diagnostics;  // the body's, as decoded
  std::string messages;                      // the lines md2tool printed about it (skins, palettes, the weapon)
  std::vector<PrintedLine> notes;            // every diagnostic line of `messages`, of every part, names shown
  std::string readme_name, readme;
  // Site-relative files (m/<id>.png, ...); empty when not made.
  std::string thumb, anim, variants, glb;
  std::string glb_js;              // m/<id>.glb.js: the .glb for the 3D view (--viewer)
  std::string key;                 // hash of what the outputs are made from; empty when nothing was rendered
  std::vector<std::string> files;  // every file of this model in the site, the page first
  std::string severity() const;    // "error", "warning", "note" or "clean": the worst of every part
};

// What a model's previous run left (the manifest, catalog.json).
struct CatalogPrevious {
  std::string key;
  std::vector<std::string> files;
};

// Shared by every job of one run.
struct CatalogRun {
  CatalogRun(const CatalogOptions& options, std::filesystem::path folder) : o(options), site(std::move(folder)) {}
  const CatalogOptions& o;
  std::filesystem::path site;
  RenderCmdOptions render;  // the flags prepare() reads (clips, skins, palette, strict)
  md2::RenderOptions still, moving;
  ConvertOptions convert;
  bool animate = true;  // GIFs can be written (the OpenImageIO module loads)
  std::string options_key;
  std::map<std::string, CatalogPrevious> previous;  // by id
  SharedRenderer renderer;
  std::atomic<uint64_t> written{0}, unchanged{0}, rendered{0};
  std::atomic<bool> no_gl{false};  // no OpenGL: pages without pictures, and the run exits 3
};

// Writes `bytes` at site/rel unless the file already holds exactly them (counted in `run`).
bool put_if_changed(CatalogRun& run, const std::string& rel, std::string_view bytes, Context& job);

// One input: gathered into `e`, its previews, .glb and page written (only what changed).
// An exit code: kExitOk for a model that does not decode (its row shows the error), else
// kExitCannotWrite or kExitUnavailable.
int catalog_one(CatalogRun& run, const Input& input, Context& job, CatalogEntry& e);

}  // namespace md2tool
