// libFuzzer target: the image stage (PCX decoder, stb for the rest), PNG encoding, and palette
// files. Each input is decoded without and with a fallback palette, and read as a palette file.
#include <cstddef>
#include <cstdint>

#include "md2/md2.hpp"

namespace {

void check(const md2::ImageResult& r) {
  if (r.image) {
    if (r.image->pixels.size() != static_cast<std::size_t>(r.image->width) * r.image->height * 4) __builtin_trap();
    if (r.image->width * r.image->height <= 256 * 256) (void)md2::encode_png(*r.image);
  } else if (!r.error) {
    __builtin_trap();  // either an image or a coded error
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const std::byte> bytes{reinterpret_cast<const std::byte*>(data), size};
  const md2::ImageResult own = md2::decode_image(bytes);
  check(own);
  if (own.used_fallback_palette) __builtin_trap();  // none was given
  // A fallback only stands in for a missing palette: an image that decoded without one decodes
  // the same with one, and one that needed it says so. (PCX only: stb's formats ignore it, and
  // a second stb decode of a slow PNG would only halve the runs.)
  if (size > 0 && data[0] == 0x0A) {
    const md2::ImageResult fb = md2::decode_image(bytes, &md2::quake2_palette());
    check(fb);
    if (own.image && (!fb.image || *fb.image != *own.image || fb.used_fallback_palette)) __builtin_trap();
    if (!own.image && fb.image && !fb.used_fallback_palette) __builtin_trap();
  }
  const md2::PaletteResult pal = md2::parse_palette(bytes);
  if (pal.palette.has_value() == pal.error.has_value()) __builtin_trap();
  return 0;
}
