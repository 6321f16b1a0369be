// A bounded little-endian reader over a byte span. Reads go through memcpy, never through a
// cast of file bytes to a struct, and a read past the end fails rather than reading on.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <algorithm>
#include <array>
#include <span>
#include <string_view>
#include <vector>

namespace md2::detail {

static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big);

template <typename T>
T from_le(T v) {
  if constexpr (std::endian::native == std::endian::big && sizeof(T) > 1) {
    auto bytes = std::bit_cast<std::array<std::byte, sizeof(T)>>(v);
    std::reverse(bytes.begin(), bytes.end());
    return std::bit_cast<T>(bytes);
  }
  return v;
}

class Reader {
 public:
  explicit Reader(std::span<const std::byte> bytes) : bytes_(bytes) {}

  std::size_t size() const { return bytes_.size(); }
  std::span<const std::byte> bytes() const { return bytes_; }
  // True when [offset, offset + length) lies in the span; computed without overflow.
  bool has(uint64_t offset, uint64_t length) const {
    return offset <= bytes_.size() && length <= bytes_.size() - offset;
  }

  // Callers check has() first; these are the caller's contract, not the file's.
  template <typename T>
  T at(uint64_t offset) const {
    T v;
    std::memcpy(&v, bytes_.data() + offset, sizeof(T));
    return from_le(v);
  }
  std::span<const std::byte> sub(uint64_t offset, uint64_t length) const { return bytes_.subspan(offset, length); }

 private:
  std::span<const std::byte> bytes_;
};

// Appends little-endian values to a byte vector (the encoder's side of the reader).
class Writer {
 public:
  template <typename T>
  void put(T v) {
    v = from_le(v);  // the same swap either way
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    out_.insert(out_.end(), p, p + sizeof(T));
  }
  void put_bytes(std::span<const std::byte> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  void put_fixed_string(std::string_view s, std::size_t width) {
    for (std::size_t i = 0; i < width; ++i) out_.push_back(i < s.size() ? static_cast<std::byte>(s[i]) : std::byte{0});
  }
  template <typename T>
  void patch(std::size_t offset, T v) {
    v = from_le(v);
    std::memcpy(out_.data() + offset, &v, sizeof(T));
  }
  std::size_t size() const { return out_.size(); }
  std::vector<std::byte> take() { return std::move(out_); }

 private:
  std::vector<std::byte> out_;
};

}  // namespace md2::detail
