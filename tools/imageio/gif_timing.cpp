#include "gif_timing.hpp"

#include <cstring>

namespace md2io {
namespace {

struct Walker {
  std::vector<uint8_t>& b;
  std::size_t pos = 0;
  std::string error;

  bool need(std::size_t n) {
    if (b.size() - pos >= n) return true;
    error = "truncated at byte " + std::to_string(pos);
    return false;
  }
  // A colour table of 2^(size+1) entries follows when the flag's top bit is set.
  bool skip_table(uint8_t flags) {
    if (!(flags & 0x80)) return true;
    const std::size_t n = 3u << ((flags & 7) + 1);
    if (!need(n)) return false;
    pos += n;
    return true;
  }
  // Data sub-blocks: a length byte, that many bytes, up to a zero length.
  bool skip_sub_blocks() {
    for (;;) {
      if (!need(1)) return false;
      const uint8_t len = b[pos++];
      if (len == 0) return true;
      if (!need(len)) return false;
      pos += len;
    }
  }
};

bool is_netscape_loop(const std::vector<uint8_t>& b, std::size_t at) {
  return b.size() - at >= 14 && b[at + 2] == 11 && std::memcmp(&b[at + 3], "NETSCAPE2.0", 11) == 0;
}

// Walks the blocks after the header; records each Graphic Control Extension's offset and the
// looping extension's span.
std::string walk(Walker& w, std::vector<std::size_t>& gces, std::size_t& loop_at, std::size_t& loop_end) {
  if (!w.need(13) || std::memcmp(w.b.data(), "GIF8", 4) != 0) return w.error.empty() ? "not a GIF" : w.error;
  w.pos = 13;
  if (!w.skip_table(w.b[10])) return w.error;
  for (;;) {
    if (!w.need(1)) return w.error;
    const std::size_t at = w.pos;
    const uint8_t kind = w.b[w.pos++];
    if (kind == 0x3B) return {};
    if (kind == 0x2C) {  // image descriptor, its local table, the LZW code size, the data
      if (!w.need(9)) return w.error;
      w.pos += 9;
      if (!w.skip_table(w.b[w.pos - 1]) || !w.need(1)) return w.error;
      ++w.pos;
      if (!w.skip_sub_blocks()) return w.error;
    } else if (kind == 0x21) {
      if (!w.need(1)) return w.error;
      const uint8_t label = w.b[w.pos++];
      if (label == 0xF9 && (!w.need(5) || w.b[w.pos] != 4))
        return w.error.empty() ? "bad graphic control block" : w.error;
      if (label == 0xF9) gces.push_back(at);
      const bool looping = label == 0xFF && is_netscape_loop(w.b, at);
      if (!w.skip_sub_blocks()) return w.error;
      if (looping) loop_at = at, loop_end = w.pos;
    } else {
      return "unexpected block " + std::to_string(kind) + " at byte " + std::to_string(at);
    }
  }
}

}  // namespace

std::string set_gif_timing(std::vector<uint8_t>& gif, std::span<const uint16_t> delays, bool loop) {
  Walker w{gif, 0, {}};
  std::vector<std::size_t> gces;
  std::size_t loop_at = 0, loop_end = 0;
  if (std::string e = walk(w, gces, loop_at, loop_end); !e.empty()) return e;
  if (gces.size() != delays.size())
    return std::to_string(gces.size()) + " frame delays for " + std::to_string(delays.size()) + " frames";
  for (std::size_t k = 0; k < gces.size(); ++k) {
    gif[gces[k] + 4] = static_cast<uint8_t>(delays[k] & 0xFF);
    gif[gces[k] + 5] = static_cast<uint8_t>(delays[k] >> 8);
  }
  if (!loop && loop_end > loop_at)
    gif.erase(gif.begin() + static_cast<std::ptrdiff_t>(loop_at), gif.begin() + static_cast<std::ptrdiff_t>(loop_end));
  return {};
}

}  // namespace md2io
