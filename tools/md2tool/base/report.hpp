// Diagnostics as the command line prints them: file:@offset: severity[CODE]: message.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "context.hpp"
#include "md2/core.hpp"

namespace md2tool {

// One line each.
void print_diagnostics(std::ostream& os, const std::string& file, const std::vector<md2::Diagnostic>& diags);
// --strict: warnings become errors.
void promote(std::vector<md2::Diagnostic>& diags, bool strict);
bool has_error(const std::vector<md2::Diagnostic>& diags);
// The same to ctx.err, errors only under -q; a batch job counts the warnings.
void report_diagnostics(const Context& ctx, const std::string& file, const std::vector<md2::Diagnostic>& diags);

}  // namespace md2tool
