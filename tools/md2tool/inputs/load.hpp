// One MD2 input read and decoded, and its problems reported.
#pragma once

#include <string>

#include "base/context.hpp"
#include "inputs.hpp"
#include "md2/md2.hpp"

namespace md2tool {

// Reads and decodes one MD2 file.
struct Loaded {
  md2::DecodeResult result;
  std::string read_error;  // set when the file could not be read
  bool ok() const { return read_error.empty() && result.ok(); }
};
Loaded load_md2(const Input& in, bool strict, const Context& ctx);
// Prints a read error or the decode diagnostics (errors only when quiet).
void report_load(const Context& ctx, const std::string& file, const Loaded& loaded);

}  // namespace md2tool
