// Diagnostics as the command line prints them: file:@offset: severity[CODE]: message.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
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

// A printed line read back: a catalog page shows every line of every part as a table.
struct PrintedLine {
  std::string file;
  std::optional<uint64_t> offset;
  std::string severity, code, message;
};
// Nothing for a line of another shape (a summary, a continuation).
std::optional<PrintedLine> parse_printed_line(std::string_view line);
// What md2tool does about a code, by its name: the library's repair, or the command line's
// meaning; "" for a name it does not know.
std::string_view code_meaning(std::string_view name);

}  // namespace md2tool
