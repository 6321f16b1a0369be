#include "load.hpp"

#include <ostream>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "base/report.hpp"
#include "inputs.hpp"
#include "player.hpp"

namespace md2tool {

Loaded load_md2(const Input& input, bool strict, const Context& ctx) {
  Loaded l;
  ReadResult in = read_input(input, uint64_t{1} << 30);
  if (!in.error.empty()) {
    l.read_error = in.error;
    return l;
  }
  if (ctx.stats) ctx.stats->bytes_in += in.bytes.size();
  // A player's body is drawn with a skin of its folder, which the client's info names: judge it
  // as the engines draw it then, not as a model with no skins of its own.
  const bool entity_skin = input.player && !input.player->skins.empty();
  l.result = md2::decode(in.bytes, {.strict = strict, .scene = {.entity_skin = entity_skin}});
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
