// catalog's stylesheet and script, written into the site beside index.html: plain CSS and a
// little JavaScript (sorting and filtering the index table), nothing fetched from anywhere.
#pragma once

#include <string_view>

namespace md2tool {

std::string_view catalog_css();
std::string_view catalog_js();

}  // namespace md2tool
