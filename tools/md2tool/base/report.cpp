#include "context.hpp"
#include "report.hpp"

#include <ostream>

namespace md2tool {

void print_diagnostics(std::ostream& os, const std::string& file, const std::vector<md2::Diagnostic>& diags) {
  for (const md2::Diagnostic& d : diags)
    os << file << ":@" << d.offset << ": " << md2::to_string(d.severity) << '[' << md2::code_info(d.code).name
       << "]: " << md2::message(d) << '\n';
}

void report_diagnostics(const Context& ctx, const std::string& file, const std::vector<md2::Diagnostic>& diags) {
  std::vector<md2::Diagnostic> shown;
  for (const md2::Diagnostic& d : diags) {
    if (ctx.stats && d.severity == md2::Severity::warning) ++ctx.stats->warnings;
    if (ctx.verbosity >= 0 || d.severity == md2::Severity::error) shown.push_back(d);
  }
  print_diagnostics(ctx.err, file, shown);
}

void promote(std::vector<md2::Diagnostic>& diags, bool strict) {
  if (!strict) return;
  for (md2::Diagnostic& d : diags)
    if (d.severity == md2::Severity::warning) d.severity = md2::Severity::error;
}

bool has_error(const std::vector<md2::Diagnostic>& diags) {
  for (const md2::Diagnostic& d : diags)
    if (d.severity == md2::Severity::error) return true;
  return false;
}

}  // namespace md2tool
