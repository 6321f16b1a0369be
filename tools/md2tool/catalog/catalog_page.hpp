// catalog's pages as HTML text: a model's page (catalog_page.cpp) and the index
// (catalog_index.cpp). Every string from a file goes through html_escape.
#pragma once

#include <string>
#include <vector>

#include "catalog_model.hpp"

namespace md2tool {

// The start and end every page shares; `root` is the way back to the site's top ("" or "../").
std::string page_head(const std::string& title, const std::string& root, const std::string& body_class);
std::string page_tail(const std::string& root);

std::string model_page(const CatalogRun& run, const CatalogEntry& e);

// The engine columns: each engine any part of any entry has a verdict of, in md2::engine_names' order.
std::vector<std::string> engine_columns(const std::vector<CatalogEntry>& entries);
std::string index_page(const CatalogRun& run, const std::vector<CatalogEntry>& entries);

}  // namespace md2tool
