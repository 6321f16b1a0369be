// Which images md2tool gives OpenImageIO: those whose first bytes say TIFF, DDS, OpenEXR, WebP,
// PSD or Radiance HDR, each to that one reader (by name, never by trying every reader: some of
// OpenImageIO 2.4's readers, GIF's among them, throw or allocate what a hostile header asks).
// Shared by md2tool (to tell "module missing" from "not an image") and the module.
#pragma once

#include <cstddef>
#include <cstring>
#include <string_view>

namespace md2io {

// OpenImageIO's format name for the bytes, or nullptr when md2tool does not give them to it.
inline const char* reader_for(const void* data, std::size_t size) {
  using namespace std::string_view_literals;
  const auto* b = static_cast<const char*>(data);
  const auto starts = [&](std::string_view magic, std::size_t at = 0) {
    return size >= at + magic.size() && std::memcmp(b + at, magic.data(), magic.size()) == 0;
  };
  if (starts("II*\0"sv) || starts("MM\0*"sv)) return "tiff";
  if (starts("DDS "sv)) return "dds";
  if (starts("\x76\x2f\x31\x01"sv)) return "openexr";
  if (starts("RIFF"sv) && starts("WEBP"sv, 8)) return "webp";
  if (starts("8BPS"sv)) return "psd";
  if (starts("#?RADIANCE"sv) || starts("#?RGBE"sv)) return "hdr";
  return nullptr;
}

}  // namespace md2io
