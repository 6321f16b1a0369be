// File access for the command line: whole-file reads and all-or-nothing writes.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "md2/core.hpp"  // md2::Bytes

namespace md2tool {

struct ReadResult {
  md2::Bytes bytes;   // grown unwritten: read straight into
  std::string error;  // empty on success
};
// Reads a whole regular file, refusing anything over max_bytes.
ReadResult read_file(const std::filesystem::path& path, uint64_t max_bytes = uint64_t{1} << 30);
// Reads `length` bytes at `offset` (a PAK entry), refusing a length over max_bytes.
ReadResult read_range(const std::filesystem::path& path, uint64_t offset, uint64_t length,
                      uint64_t max_bytes = uint64_t{1} << 30);
// Faults in the whole pages of [p, p + n) with one call (Linux; elsewhere nothing): for a buffer
// about to be filled, instead of a fault a page as it is.
void prefault_pages(void* p, std::size_t n);

// Writes to a temporary name in the destination folder, then renames it into place: a failure
// leaves no partial file, and an existing file is replaced only whole. Returns an error message
// or an empty string.
// Installs SIGINT/SIGTERM handlers that remove the temporary file being written (if any)
// before the process dies, so Ctrl-C leaves no half-written file. main() calls it once.
void install_interrupt_cleanup();

// A file larger than max_bytes is refused before anything is written (--max-output).
inline constexpr uint64_t kDefaultMaxOutput = uint64_t{1} << 30;
std::string write_file_atomic(const std::filesystem::path& path, std::span<const std::byte> bytes,
                              uint64_t max_bytes = kDefaultMaxOutput);
// The same for a file made of several pieces, written one after another.
std::string write_file_atomic(const std::filesystem::path& path, std::span<const std::span<const std::byte>> pieces,
                              uint64_t max_bytes = kDefaultMaxOutput);

}  // namespace md2tool
