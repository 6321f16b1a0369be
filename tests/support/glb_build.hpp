// glTF files built in a test: a GLB from its JSON and binary chunk, and the chunk's pieces
// appended 4-byte aligned.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "helpers.hpp"

namespace md2test {

inline Bytes glb(const nlohmann::json& j, const std::vector<uint8_t>& bin) {
  std::string text = j.dump();
  while (text.size() % 4) text += ' ';
  std::vector<uint8_t> b = bin;
  while (b.size() % 4) b.push_back(0);
  Bytes out(12 + 8 + text.size() + (b.empty() ? 0 : 8 + b.size()));
  auto put = [&](std::size_t at, uint32_t v) { std::memcpy(out.data() + at, &v, 4); };
  put(0, 0x46546C67u), put(4, 2), put(8, static_cast<uint32_t>(out.size())),
      put(12, static_cast<uint32_t>(text.size())), put(16, 0x4E4F534Au);
  std::memcpy(out.data() + 20, text.data(), text.size());
  if (!b.empty()) {
    put(20 + text.size(), static_cast<uint32_t>(b.size())), put(24 + text.size(), 0x004E4942u);
    std::memcpy(out.data() + 28 + text.size(), b.data(), b.size());
  }
  return out;
}

template <class T>
std::size_t append(std::vector<uint8_t>& bin, const std::vector<T>& v) {
  while (bin.size() % 4) bin.push_back(0);
  const std::size_t at = bin.size();
  bin.resize(at + v.size() * sizeof(T));
  std::memcpy(bin.data() + at, v.data(), v.size() * sizeof(T));
  return at;
}

}  // namespace md2test
