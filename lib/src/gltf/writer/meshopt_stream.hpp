// One EXT_meshopt_compression vertex stream encoded a range of vertices at a time, each range
// on any thread, into the bytes meshopt_encodeVertexBuffer writes for the whole stream in one
// call. The codec cuts a stream into blocks (block_vertices) and encodes each block from the
// last vertex before it, where a call starts from its own first vertex; a call writes a header
// byte, the blocks, then a tail that holds the stream's first vertex (the extension's
// bitstream). So a range that starts on a block boundary is encoded with the block before it
// (its lead) and the lead's bytes cut off again: the lead alone encodes to those same bytes,
// which encode() checks. Internal to the glTF part (gltf_targets_chunked.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace md2::gltf {

// The codec's vertices a block for elements of `vertex_size` bytes (the extension's
// maxBlockElements): 256 for every size up to 32 bytes.
std::size_t block_vertices(std::size_t vertex_size);

class ChunkedStream {
 public:
  // `count` vertices of `vertex_size` bytes, in ranges of `range_vertices` (rounded up to whole
  // blocks; the last range may be shorter).
  ChunkedStream(std::size_t count, std::size_t vertex_size, std::size_t range_vertices);

  std::size_t ranges() const { return starts_.size() - 1; }
  std::size_t first(std::size_t r) const { return starts_[r]; }
  std::size_t last(std::size_t r) const { return starts_[r + 1]; }
  // The vertices before first(r) that encode(r) is given too: a block, none for the first range.
  std::size_t lead(std::size_t r) const { return r ? block_ : 0; }
  // Where range r is encoded in the stream's room, and the room's size (the codec's bounds).
  std::size_t room_at(std::size_t r) const { return room_at_[r]; }
  std::size_t room() const { return room_at_.back(); }

  // Range r from `vertices` (its lead's, then its own) into `room` + room_at(r). False when the
  // codec fails, or its lead's bytes are not the lead's own. Distinct ranges may be encoded at
  // once on different threads.
  bool encode(std::size_t r, const std::byte* vertices, std::byte* room);
  // Once every range is encoded: the stream's bytes written at `out` (at or before `room`, so
  // that each range moves down over bytes already moved), their size returned.
  std::size_t assemble(std::byte* out, const std::byte* room) const;

 private:
  std::size_t vertex_size_, block_, tail_;
  std::vector<std::size_t> starts_, room_at_;
  struct Piece {
    std::size_t skip = 0, size = 0;  // the range's blocks: `size` bytes, `skip` into its room
  };
  std::vector<Piece> pieces_;
  std::byte header_{};
  std::vector<std::byte> tail_bytes_;  // the first range's tail: the stream's
};

}  // namespace md2::gltf
