#include "exr_header.hpp"

#include <cstring>

namespace md2io {
namespace {

constexpr std::size_t kMaxAttributes = 4096;

// A NUL-terminated name of 1..max characters at pos; advances past it.
bool read_name(const uint8_t* d, std::size_t size, std::size_t& pos, std::size_t max) {
  const std::size_t start = pos;
  while (pos < size && d[pos] != 0 && pos - start <= max) ++pos;
  if (pos >= size || d[pos] != 0 || pos == start || pos - start > max) return false;
  ++pos;
  return true;
}

// The data window (a box2i: xmin, ymin, xmax, ymax) within 1..max_side a side: OpenEXR sizes
// its tables from it before md2tool sees the image's size.
bool window_fits(const uint8_t* value, uint32_t max_side) {
  int32_t box[4];
  std::memcpy(box, value, 16);
  const int64_t w = int64_t{box[2]} - box[0] + 1, h = int64_t{box[3]} - box[1] + 1;
  return w >= 1 && h >= 1 && w <= max_side && h <= max_side;
}

// One header: attributes up to a NUL byte. Returns false (and sets why) when one does not fit.
bool walk_header(const uint8_t* d, std::size_t size, std::size_t& pos, std::size_t max_name, uint32_t max_side,
                 std::string& why) {
  for (std::size_t n = 0; n < kMaxAttributes; ++n) {
    if (pos >= size) return why = "header truncated at byte " + std::to_string(pos), false;
    if (d[pos] == 0) return ++pos, true;
    const std::size_t at = pos;
    if (!read_name(d, size, pos, max_name) || !read_name(d, size, pos, max_name) || size - pos < 4)
      return why = "attribute at byte " + std::to_string(at) + " has no name, type or size", false;
    int32_t len = 0;
    std::memcpy(&len, d + pos, 4);  // little-endian, as OpenEXR is
    pos += 4;
    if (len < 0 || static_cast<std::size_t>(len) > size - pos)
      return why = "attribute at byte " + std::to_string(at) + " claims " + std::to_string(len) + " bytes, " +
                   std::to_string(size - pos) + " follow",
             false;
    const bool window = std::strcmp(reinterpret_cast<const char*>(d + at), "dataWindow") == 0;
    if (window && (len != 16 || !window_fits(d + pos, max_side)))
      return why = "data window at byte " + std::to_string(at) + " is not 1.." + std::to_string(max_side) + " a side",
             false;
    pos += static_cast<std::size_t>(len);
  }
  why = "more than " + std::to_string(kMaxAttributes) + " attributes";
  return false;
}

}  // namespace

std::string check_exr_header(const uint8_t* d, std::size_t size, uint32_t max_side) {
  if (size < 8) return "shorter than the magic and version";
  const uint32_t flags = d[5] | (d[6] << 8) | (d[7] << 16);
  const std::size_t max_name = (flags & 0x4) ? 255 : 31;  // bit 10 of the version field: long names
  const bool multipart = flags & 0x10;                    // bit 12
  std::size_t pos = 8;
  std::string why;
  do {
    if (multipart && pos < size && d[pos] == 0) return {};  // the empty header that ends the parts
    if (!walk_header(d, size, pos, max_name, max_side, why)) return why;
  } while (multipart);
  return {};
}

}  // namespace md2io
