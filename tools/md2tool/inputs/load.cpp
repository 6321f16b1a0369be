#include "load.hpp"

#include <ostream>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "base/report.hpp"
#include "inputs.hpp"

namespace md2tool {

Loaded load_md2(const Input& input, bool strict, const Context& ctx) {
  Loaded l;
  ReadResult in = read_input(input, uint64_t{1} << 30);
  if (!in.error.empty()) {
    l.read_error = in.error;
    return l;
  }
  if (ctx.stats) ctx.stats->bytes_in += in.bytes.size();
  l.result = md2::decode(in.bytes, {.strict = strict});
  return l;
}

void report_load(const Context& ctx, const std::string& file, const Loaded& l) {
  if (!l.read_error.empty()) {
    report_code(ctx.err, file, CliCode::IO_READ) << l.read_error << '\n';
    return;
  }
  report_diagnostics(ctx, file, l.result.diagnostics);
}

}  // namespace md2tool
