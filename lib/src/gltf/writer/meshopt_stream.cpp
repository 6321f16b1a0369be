// A meshopt vertex stream encoded range by range (meshopt_stream.hpp).
#include "meshopt_stream.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <array>
#include <cstring>

namespace md2::gltf {

std::size_t block_vertices(std::size_t vertex_size) {
  return std::min<std::size_t>((8192 / vertex_size) & ~std::size_t{15}, 256);
}

namespace {

std::size_t encode_all(std::byte* out, const std::byte* vertices, std::size_t count, std::size_t vertex_size) {
  return meshopt_encodeVertexBuffer(reinterpret_cast<unsigned char*>(out),
                                    meshopt_encodeVertexBufferBound(count, vertex_size), vertices, count, vertex_size);
}

}  // namespace

ChunkedStream::ChunkedStream(std::size_t count, std::size_t vertex_size, std::size_t range_vertices)
    : vertex_size_(vertex_size), block_(block_vertices(vertex_size)) {
  std::array<std::byte, 1024> empty{};  // no vertices: the header and the tail alone
  tail_ = encode_all(empty.data(), empty.data(), 0, vertex_size) - 1;
  const std::size_t step = std::max<std::size_t>((range_vertices + block_ - 1) / block_, 1) * block_;
  for (std::size_t at = 0; at < count; at += step) starts_.push_back(at);
  starts_.push_back(count);
  if (starts_.size() == 1) starts_.insert(starts_.begin(), 0);  // an empty stream: one empty range
  room_at_.push_back(0);
  for (std::size_t r = 0; r + 1 < starts_.size(); ++r)
    room_at_.push_back(room_at_.back() + meshopt_encodeVertexBufferBound(lead(r) + last(r) - first(r), vertex_size));
  pieces_.resize(ranges());
}

bool ChunkedStream::encode(std::size_t r, const std::byte* vertices, std::byte* room) {
  std::byte* out = room + room_at_[r];
  const std::size_t n = encode_all(out, vertices, lead(r) + last(r) - first(r), vertex_size_);
  if (n < 1 + tail_) return false;
  Piece& p = pieces_[r];
  p.skip = 1;
  if (r == 0) {
    header_ = out[0];
    tail_bytes_.assign(out + n - tail_, out + n);
  } else {  // the lead alone: its blocks' bytes, which the range's follow
    std::vector<std::byte> alone(meshopt_encodeVertexBufferBound(block_, vertex_size_));
    const std::size_t a = encode_all(alone.data(), vertices, block_, vertex_size_);
    if (a < 1 + tail_ || n < a || std::memcmp(alone.data() + 1, out + 1, a - 1 - tail_) != 0) return false;
    p.skip = a - tail_;
  }
  p.size = n - tail_ - p.skip;
  return true;
}

std::size_t ChunkedStream::assemble(std::byte* out, const std::byte* room) const {
  std::size_t at = 0;
  out[at++] = header_;
  for (std::size_t r = 0; r < ranges(); ++r) {
    std::memmove(out + at, room + room_at_[r] + pieces_[r].skip, pieces_[r].size);
    at += pieces_[r].size;
  }
  std::memcpy(out + at, tail_bytes_.data(), tail_bytes_.size());
  return at + tail_bytes_.size();
}

}  // namespace md2::gltf
