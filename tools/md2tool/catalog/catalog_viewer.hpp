// catalog --viewer DIR: the interactive 3D view on each model's page, made of a local copy of
// three.js (the npm package's folder; md2tool ships none of it). Chromium runs no module script
// and no fetch() from a file:// page, so every file goes in as a classic script: three's modules
// as their source text in a global (viewer/<name>.js), the .glb as base64 (m/<id>.glb.js), and
// viewer/viewer.js turns the sources into Blob-URL modules with their imports pointed at each
// other, decodes EXT_meshopt_compression with three's MeshoptDecoder, frames the bounds of every
// frame as the thumbnails do, then plays the clips (AnimationMixer) and switches the
// KHR_materials_variants skins. m/<id>.glb.js is the site's only copy of the .glb: a file://
// page can read no file's bytes, so the download link is a Blob URL viewer.js makes of them.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/context.hpp"
#include "catalog_model.hpp"

namespace md2tool {

// The first file of three that the view needs and DIR lacks ("" when DIR has them all).
std::string viewer_missing(const std::filesystem::path& dir);

// Writes viewer/ (three's files wrapped, and viewer.js), only what changed; with no --viewer,
// removes the files an earlier run put there. False after IO_WRITE or a file that cannot be read.
bool write_viewer(CatalogRun& run, Context& ctx);

// A module's source as a classic script: md2Sources[key] = "<the source, JSON-escaped>".
std::string wrap_source(const std::string& key, std::string_view source);
// A .glb as a classic script: md2Glb = "<base64>".
std::string glb_script(std::span<const std::byte> glb);

// The model page's 3D view: the canvas, the clip and skin selects, and its scripts.
std::string viewer_section(const CatalogEntry& e);
// The model page's download: a link to m/<id>.glb, or with --viewer the link viewer.js gives
// m/<id>.glb.js's bytes; "" when the model has no .glb.
std::string download_section(const CatalogRun& run, const CatalogEntry& e);

// viewer/viewer.js (catalog_viewer_js.cpp).
std::string_view viewer_script();

}  // namespace md2tool
