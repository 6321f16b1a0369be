// libFuzzer target: the clips-file parser.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "md2/md2.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const uint32_t frames = size > 0 ? data[0] : 0;
  const md2::ClipsFileResult r = md2::parse_clips_file(text, frames);
  for (const md2::Clip& c : r.clips)
    if (c.first > c.last || c.last >= frames || !(c.fps > 0)) __builtin_trap();
  for (const md2::Diagnostic& d : r.diagnostics)
    if (d.offset > size) __builtin_trap();
  return 0;
}
