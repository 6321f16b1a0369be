// catalog --viewer DIR: the interactive 3D view on each model's page, made of a local copy of
// three.js (the npm package's folder; md2tool ships none of it). Chromium runs no module script
// and no fetch() from a file:// page, so every file goes in as a classic script: three's modules
// as their source text in a global (viewer/<name>.js), the .glb as base64 (m/<id>.glb.js), and
// viewer/viewer.js turns the sources into Blob-URL modules with their imports pointed at each
// other, then plays the clips (AnimationMixer) and switches the KHR_materials_variants skins.
#pragma once

#include <filesystem>
#include <span>
#include <string>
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

}  // namespace md2tool
