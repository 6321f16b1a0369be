#include "context.hpp"
#include "report.hpp"

#include <ostream>

#include "cli_codes.hpp"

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

namespace {

bool code_char(char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'; }

// The severity and code that start at `at` ("warning[CODE]: "), and where the message starts.
std::optional<std::size_t> severity_code(std::string_view line, std::size_t at, PrintedLine& out) {
  for (const std::string_view sev : {"error", "warning", "note"}) {
    if (line.substr(at, sev.size() + 1) != std::string(sev) + "[") continue;
    const std::size_t open = at + sev.size() + 1, close = line.find("]: ", open);
    if (close == std::string_view::npos || close == open) return std::nullopt;
    for (std::size_t i = open; i < close; ++i)
      if (!code_char(line[i])) return std::nullopt;
    out.severity = sev, out.code = line.substr(open, close - open);
    return close + 3;
  }
  return std::nullopt;
}

// FILE:@OFFSET -> the offset apart; a name that only looks so is kept whole.
void split_offset(PrintedLine& out) {
  const std::size_t at = out.file.rfind(":@");
  if (at == std::string::npos || at + 2 == out.file.size() || out.file.size() - at > 22) return;
  uint64_t v = 0;
  for (std::size_t i = at + 2; i < out.file.size(); ++i) {
    if (out.file[i] < '0' || out.file[i] > '9') return;
    v = v * 10 + static_cast<uint64_t>(out.file[i] - '0');
  }
  out.offset = v;
  out.file.resize(at);
}

}  // namespace

std::optional<PrintedLine> parse_printed_line(std::string_view line) {
  if (!line.empty() && line.back() == '\n') line.remove_suffix(1);
  // The first ": severity[CODE]: " after the file name (a name may hold ": " itself).
  for (std::size_t at = line.find(": "); at != std::string_view::npos; at = line.find(": ", at + 1)) {
    PrintedLine out;
    const std::optional<std::size_t> msg = severity_code(line, at + 2, out);
    if (!msg) continue;
    out.file = line.substr(0, at);
    out.message = line.substr(*msg);
    split_offset(out);
    return out;
  }
  return std::nullopt;
}

std::string_view code_meaning(std::string_view name) {
  for (const md2::CodeInfo& c : md2::diagnostic_table())
    if (c.name == name) return c.repair;
  for (const CliCodeInfo& c : cli_codes())
    if (c.name == name) return c.meaning;
  return {};
}

}  // namespace md2tool
