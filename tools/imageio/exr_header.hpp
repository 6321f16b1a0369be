// The OpenEXR header's attribute sizes, checked against the file before OpenEXR sees it: the
// OpenEXR of Debian 12 allocates what an attribute's size field claims before reading it (a
// 158-byte file asking for a 1.4 GB string was fuzz_oiio's second find).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace md2io {

// An empty string when every header (one, or each part's) ends inside the file, every
// attribute's name, type and value fit in what follows it, and the data window is 1..max_side
// a side; else what does not.
std::string check_exr_header(const uint8_t* data, std::size_t size, uint32_t max_side);

}  // namespace md2io
