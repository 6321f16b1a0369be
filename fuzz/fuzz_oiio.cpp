// libFuzzer target: the OpenImageIO module's side of hostile images. The first byte says whether
// a GIF keeps looping; the rest is the file, given to the one reader its first bytes name
// (formats.hpp). md2tool's checks (size before pixels, channel counts, float bounds, the RGBA
// conversion, exceptions) run over whatever OpenImageIO makes of it, and the GIF block walker
// over the same bytes.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gif_timing.hpp"
#include "oiio_module.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  md2io::Image img;
  const std::string why = md2io::decode(data + 1, size - 1, 512, img);
  if (why.empty() && img.rgba.size() != std::size_t(img.width) * img.height * 4) __builtin_trap();
  if (why.empty() && (img.width == 0 || img.width > 512 || img.height == 0 || img.height > 512)) __builtin_trap();
  std::vector<uint8_t> gif(data + 1, data + size);
  const std::vector<uint16_t> delays = {3, 3, 4};
  (void)md2io::set_gif_timing(gif, delays, data[0] & 1);
  return 0;
}
