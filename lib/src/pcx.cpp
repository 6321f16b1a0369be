// PCX (ZSoft version 5, 8 bits, one plane, RLE, 256-colour palette after a 0x0C byte): the
// format of Quake 2 skins.
#include "md2/md2.hpp"
#include "reader.hpp"

namespace md2 {

std::vector<std::byte> encode_pcx(const IndexedImage& img) {
  detail::Writer w;
  const auto u16 = [&](uint32_t v) { w.put(static_cast<uint16_t>(v)); };
  const uint32_t bytes_per_line = (img.width + 1) & ~1u;  // PCX scanlines have even length
  w.put(uint8_t{0x0A});  // manufacturer
  w.put(uint8_t{5});     // version 3.0 with palette
  w.put(uint8_t{1});     // RLE
  w.put(uint8_t{8});     // bits per pixel
  u16(0);
  u16(0);
  u16(img.width - 1);
  u16(img.height - 1);
  u16(72);
  u16(72);
  for (int i = 0; i < 48; ++i) w.put(uint8_t{0});  // 16-colour map, unused
  w.put(uint8_t{0});                                // reserved
  w.put(uint8_t{1});                                // planes
  u16(bytes_per_line);
  u16(1);  // palette info: colour
  u16(0);
  u16(0);
  for (int i = 0; i < 54; ++i) w.put(uint8_t{0});
  for (uint32_t y = 0; y < img.height; ++y) {
    const uint8_t* row = img.pixels.data() + static_cast<std::size_t>(y) * img.width;
    uint32_t x = 0;
    while (x < bytes_per_line) {
      const uint8_t v = x < img.width ? row[x] : 0;
      uint32_t run = 1;
      while (x + run < bytes_per_line && run < 63 && (x + run < img.width ? row[x + run] : 0) == v) ++run;
      if (run > 1 || v >= 0xC0) w.put(static_cast<uint8_t>(0xC0 | run));
      w.put(v);
      x += run;
    }
  }
  w.put(uint8_t{0x0C});
  for (const auto& c : img.palette)
    for (uint8_t v : c) w.put(v);
  return w.take();
}

}  // namespace md2
