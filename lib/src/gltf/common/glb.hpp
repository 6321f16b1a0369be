// The GLB container (glTF 2.0, 4.4): a 12-byte header ("glTF", version 2, total length), then
// chunks of a length, a type and the data: JSON first, then an optional BIN. One home for the
// numbers, shared by the writers (gltf.cpp, import_gltf.cpp's stand-in) and the reader.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace md2::glb {

inline constexpr uint32_t kMagic = 0x46546C67;  // "glTF"
inline constexpr uint32_t kVersion = 2;
inline constexpr uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
inline constexpr uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
inline constexpr uint32_t kHeaderSize = 12, kChunkHeaderSize = 8;

// The header and the JSON chunk's header, for `json` padded here with spaces to 4 bytes and,
// when there is a BIN chunk of `bin_size` bytes (a multiple of 4), the BIN chunk after it.
std::vector<std::byte> head(std::string& json, std::optional<std::size_t> bin_size);
// The BIN chunk's header: its data follows.
std::vector<std::byte> bin_head(std::size_t bin_size);

}  // namespace md2::glb
