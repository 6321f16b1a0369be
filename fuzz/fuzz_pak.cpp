// libFuzzer target: the PAK header and directory checks. Every usable entry must lie inside
// the file and have a safe name; every lookup by a usable name must find an entry of that
// name; every diagnostic must point inside the file.
#include <cstddef>
#include <cstdint>
#include <strings.h>

#include "md2/md2.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  const md2::PakHeaderResult h = md2::parse_pak_header(bytes, size);
  if (!h.directory) {
    if (!h.error || h.error->offset > size) __builtin_trap();
    return 0;
  }
  if (h.directory->offset + h.directory->length > size) __builtin_trap();
  const md2::PakIndex index =
      md2::parse_pak_directory(bytes.subspan(h.directory->offset, h.directory->length), *h.directory, size);
  for (const md2::PakEntry& e : index.entries) {
    if (e.offset + e.length > size || !md2::unsafe_path_reason(e.name).empty()) __builtin_trap();
    const md2::PakEntry* found = index.find(e.name);
    if (!found || strcasecmp(found->name.c_str(), e.name.c_str()) != 0) __builtin_trap();
    (void)md2::decode(bytes.subspan(e.offset, e.length));  // an entry's bytes are as hostile as the file
  }
  for (const md2::Diagnostic& d : index.diagnostics) {
    if (d.offset >= size) __builtin_trap();
    (void)md2::message(d);
  }
  return 0;
}
