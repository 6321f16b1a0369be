// catalog.json in the site: for each model its id, name, the hash its outputs were made from
// and its files, so a re-run redraws only what changed and removes what is gone. The file is
// the site's own, but it is read as untrusted: a file it names is removed only when the name
// is one catalog itself makes (m/ and site_name's characters).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "catalog_model.hpp"

namespace md2tool {

// The models of the previous run by id; empty when there is none or it cannot be read.
std::map<std::string, CatalogPrevious> read_manifest(const std::filesystem::path& file);
std::string manifest_text(const std::vector<CatalogEntry>& entries);
// True for a path catalog writes for a model: m/ then [A-Za-z0-9._-], not starting with '.'.
bool model_file_name(const std::string& rel);
// Removes the files of previous models that this run did not make; returns how many.
std::size_t remove_stale(const std::filesystem::path& site, const std::map<std::string, CatalogPrevious>& previous,
                         const std::vector<CatalogEntry>& entries);

}  // namespace md2tool
