// The GLB container's header and chunk headers (glb.hpp).
#include "glb.hpp"

#include "core/common/reader.hpp"

namespace md2::glb {

std::vector<std::byte> head(std::string& json, std::optional<std::size_t> bin_size) {
  while (json.size() % 4) json.push_back(' ');  // the JSON chunk is padded with spaces
  const std::size_t bin_part = bin_size ? kChunkHeaderSize + *bin_size : 0;
  detail::Writer w;
  w.put(kMagic);
  w.put(kVersion);
  w.put(static_cast<uint32_t>(kHeaderSize + kChunkHeaderSize + json.size() + bin_part));
  w.put(static_cast<uint32_t>(json.size()));
  w.put(kChunkJson);
  return w.take();
}

std::vector<std::byte> bin_head(std::size_t bin_size) {
  detail::Writer w;
  w.put(static_cast<uint32_t>(bin_size));
  w.put(kChunkBin);
  return w.take();
}

}  // namespace md2::glb
