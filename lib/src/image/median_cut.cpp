#include "median_cut.hpp"

#include <algorithm>

namespace md2::detail {

namespace {

constexpr uint32_t kBins = 1u << 18;

uint32_t channel(uint32_t key, int c) { return (key >> (12 - 6 * c)) & 63; }

struct Box {
  uint32_t begin = 0, end = 0;  // into the bins' keys
  uint64_t pixels = 0;
  int axis = 0;         // the longest side
  uint32_t extent = 0;  // its length, in bins
};

Box measure(const std::vector<uint32_t>& keys, const std::vector<uint32_t>& count, uint32_t begin, uint32_t end) {
  Box b{begin, end, 0, 0, 0};
  std::array<uint32_t, 3> lo = {63, 63, 63}, hi = {0, 0, 0};
  for (uint32_t i = begin; i < end; ++i) {
    b.pixels += count[keys[i]];
    for (int c = 0; c < 3; ++c)
      lo[c] = std::min(lo[c], channel(keys[i], c)), hi[c] = std::max(hi[c], channel(keys[i], c));
  }
  for (int c = 0; c < 3; ++c)
    if (hi[c] - lo[c] > b.extent) b.extent = hi[c] - lo[c], b.axis = c;
  return b;
}

// Splits `b` at the median pixel along its longest side; false when it is a single bin.
bool split(std::vector<uint32_t>& keys, const std::vector<uint32_t>& count, const Box& b, Box& lo, Box& hi) {
  if (b.end - b.begin < 2 || b.extent == 0) return false;
  const auto first = keys.begin() + b.begin, last = keys.begin() + b.end;
  std::sort(first, last, [&](uint32_t x, uint32_t y) { return channel(x, b.axis) < channel(y, b.axis); });
  uint64_t seen = 0;
  uint32_t at = b.begin;
  while (at + 1 < b.end && (seen += count[keys[at]]) * 2 < b.pixels) ++at;
  // Never split inside one value of the axis: the two boxes must not share a bin's colour.
  while (at + 1 < b.end && channel(keys[at + 1], b.axis) == channel(keys[at], b.axis)) ++at;
  if (at + 1 >= b.end) {
    at = b.begin;
    while (channel(keys[at + 1], b.axis) == channel(keys[b.begin], b.axis)) ++at;
  }
  lo = measure(keys, count, b.begin, at + 1);
  hi = measure(keys, count, at + 1, b.end);
  return true;
}

// Which box to split next: the one whose pixels are furthest from one colour, about its pixels
// times its longest side (the most pixels alone would keep splitting a large flat background).
uint64_t weight(const Box& b) { return b.pixels * b.extent; }

}  // namespace

ColourHistogram::ColourHistogram() : count_(kBins, 0), sum_(kBins, {0, 0, 0}) {}

void ColourHistogram::add(const RgbaImage& image) {
  const uint8_t* p = image.pixels.data();
  for (std::size_t i = 0; i + 3 < image.pixels.size(); i += 4) {
    if (p[i + 3] < 128) {
      transparent_ = true;
      continue;
    }
    const uint32_t k = key(p + i);
    ++count_[k];
    for (int c = 0; c < 3; ++c) sum_[k][c] += p[i + c];
  }
}

ColourHistogram::Result ColourHistogram::palette(std::size_t colours) const {
  std::vector<uint32_t> keys;
  for (uint32_t k = 0; k < kBins; ++k)
    if (count_[k]) keys.push_back(k);
  Result out;
  out.index.assign(kBins, 0);
  if (keys.empty()) return out;
  std::vector<Box> boxes = {measure(keys, count_, 0, static_cast<uint32_t>(keys.size()))};
  std::vector<bool> done(1, false);
  while (boxes.size() < std::clamp<std::size_t>(colours, 1, 256)) {
    std::size_t pick = boxes.size();
    for (std::size_t i = 0; i < boxes.size(); ++i)
      if (!done[i] && (pick == boxes.size() || weight(boxes[i]) > weight(boxes[pick]))) pick = i;
    if (pick == boxes.size()) break;
    Box lo, hi;
    if (!split(keys, count_, boxes[pick], lo, hi)) {
      done[pick] = true;
      continue;
    }
    boxes[pick] = lo, done[pick] = false;
    boxes.push_back(hi), done.push_back(false);
  }
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    std::array<uint64_t, 3> sum = {0, 0, 0};
    for (uint32_t j = boxes[i].begin; j < boxes[i].end; ++j) {
      for (int c = 0; c < 3; ++c) sum[c] += sum_[keys[j]][c];
      out.index[keys[j]] = static_cast<uint8_t>(i);
    }
    std::array<uint8_t, 3> colour{};
    for (int c = 0; c < 3; ++c) colour[c] = static_cast<uint8_t>((sum[c] + boxes[i].pixels / 2) / boxes[i].pixels);
    out.colours.push_back(colour);
  }
  return out;
}

}  // namespace md2::detail
