// The glTF writer's rounding to quantised integers: std::lround's results, clamped, inline and
// without lround's libm call (a fifth of a meshopt convert's instructions went to it).
// tests/gltf/test_gltf.cpp holds them to lround over halves, edges and NaN.
#pragma once

#include <cstdint>

namespace md2::gltf {

// std::lround of a value within (-2^52, 2^52): truncate, then step away from zero when the
// exact remainder is at least a half, as lround rounds halves.
// Without branches: which way a value rounds is a coin toss the branch predictor loses half
// the time (a third of the targets' deltas went to it).
inline long round_half_away(double v) {
  const long r = static_cast<long>(v);
  const double rest = v - static_cast<double>(r);
  return r + static_cast<long>(rest >= 0.5) - static_cast<long>(rest <= -0.5);
}
// v rounded to the nearest integer (halves away from zero) and clamped to +-32767; NaN gives
// -32767, as lround's LONG_MIN did.
inline int16_t to_i16(double v) {
  if (!(v > -32767.5)) return -32767;
  if (v >= 32767.5) return 32767;
  return static_cast<int16_t>(round_half_away(v));
}
// The same to +-127, counting in `clamped` the values that did not fit (NaN among them).
inline int8_t to_i8(double v, uint64_t* clamped = nullptr) {
  if (!(v > -127.5) || v >= 127.5) {
    if (clamped) ++*clamped;
    return v >= 127.5 ? 127 : -127;
  }
  return static_cast<int8_t>(round_half_away(v));
}

}  // namespace md2::gltf
