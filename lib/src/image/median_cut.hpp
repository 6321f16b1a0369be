// One palette for many images (an animation's frames), by median cut over their colours.
// Not part of the public API: gif_encode.cpp's.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "md2/core.hpp"

namespace md2::detail {

// The opaque pixels' colours of every image added, 6 bits a channel (a bin of 4x4x4 colours, each
// with its pixels' sums for the exact mean).
class ColourHistogram {
 public:
  ColourHistogram();
  void add(const RgbaImage& image);  // pixels with alpha >= 128
  bool any_transparent() const { return transparent_; }

  static uint32_t key(const uint8_t* rgba) {
    return (uint32_t{rgba[0]} >> 2) << 12 | (uint32_t{rgba[1]} >> 2) << 6 | (uint32_t{rgba[2]} >> 2);
  }

  struct Result {
    std::vector<std::array<uint8_t, 3>> colours;  // at most the number asked for
    std::vector<uint8_t> index;                   // key -> its colour's index (0 for an empty bin)
  };
  // At most `colours` (1..256): the box with the most pixels times its longest side is split at
  // its pixels' median along that side until there are that many or none can be split; each box's colour is the
  // mean of its pixels, and every bin maps to its own box's.
  Result palette(std::size_t colours) const;

 private:
  std::vector<uint32_t> count_;
  std::vector<std::array<uint64_t, 3>> sum_;
  bool transparent_ = false;
};

}  // namespace md2::detail
