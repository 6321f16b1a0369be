// libFuzzer target: the image stage (PCX decoder, stb for the rest) and PNG encoding.
#include <cstddef>
#include <cstdint>

#include "md2/md2.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const md2::ImageResult r = md2::decode_image({reinterpret_cast<const std::byte*>(data), size});
  if (r.image) {
    if (r.image->pixels.size() != static_cast<std::size_t>(r.image->width) * r.image->height * 4) __builtin_trap();
    if (r.image->width * r.image->height <= 256 * 256) (void)md2::encode_png(*r.image);
  } else if (!r.error) {
    __builtin_trap();  // either an image or a coded error
  }
  return 0;
}
