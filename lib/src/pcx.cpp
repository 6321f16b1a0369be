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

ImageResult decode_pcx(std::span<const std::byte> bytes) {
  const detail::Reader r(bytes);
  const auto fail = [](Code c, uint64_t at, std::vector<std::string> args) {
    ImageResult res;
    res.error = Diagnostic{c, code_info(c).severity, at, std::move(args)};
    return res;
  };
  constexpr std::size_t kHeader = 128, kPalette = 769;
  if (!r.has(0, kHeader)) return fail(Code::IMAGE_PCX_BAD_HEADER, r.size(), {"shorter than its 128-byte header"});
  if (r.at<uint8_t>(0) != 0x0A || r.at<uint8_t>(2) != 1 || r.at<uint8_t>(3) != 8 || r.at<uint8_t>(65) != 1)
    return fail(Code::IMAGE_PCX_BAD_HEADER, 0, {"manufacturer, encoding, bits or planes"});
  const uint32_t xmin = r.at<uint16_t>(4), ymin = r.at<uint16_t>(6), xmax = r.at<uint16_t>(8), ymax = r.at<uint16_t>(10);
  const uint32_t bytes_per_line = r.at<uint16_t>(66);
  if (xmax < xmin || ymax < ymin) return fail(Code::IMAGE_PCX_BAD_HEADER, 4, {"window is reversed"});
  const uint32_t w = xmax - xmin + 1, h = ymax - ymin + 1;
  if (w > kMaxImageSize || h > kMaxImageSize) return fail(Code::IMAGE_PCX_BAD_HEADER, 8, {"larger than 16384 pixels"});
  if (bytes_per_line < w) return fail(Code::IMAGE_PCX_BAD_HEADER, 66, {"bytes per line below the width"});
  if (r.size() < kHeader + kPalette || r.at<uint8_t>(r.size() - kPalette) != 0x0C)
    return fail(Code::IMAGE_PCX_NO_PALETTE, r.size() >= kPalette ? r.size() - kPalette : 0, {});

  IndexedImage img;
  img.width = w;
  img.height = h;
  img.pixels.resize(static_cast<std::size_t>(w) * h);
  const uint64_t data_end = r.size() - kPalette;
  uint64_t at = kHeader;
  for (uint32_t y = 0; y < h; ++y) {
    uint32_t x = 0;
    while (x < bytes_per_line) {
      if (at >= data_end) return fail(Code::IMAGE_PCX_TRUNCATED, at, {std::to_string(y)});
      uint8_t v = r.at<uint8_t>(at++);
      uint32_t run = 1;
      if ((v & 0xC0) == 0xC0) {
        run = v & 0x3Fu;
        if (at >= data_end) return fail(Code::IMAGE_PCX_TRUNCATED, at, {std::to_string(y)});
        v = r.at<uint8_t>(at++);
      }
      // A run may not cross into the next scanline (ZSoft's rule); extra bytes are dropped.
      for (uint32_t k = 0; k < run && x < bytes_per_line; ++k, ++x)
        if (x < w) img.pixels[static_cast<std::size_t>(y) * w + x] = v;
    }
  }
  for (std::size_t i = 0; i < 256; ++i)
    for (std::size_t c = 0; c < 3; ++c) img.palette[i][c] = r.at<uint8_t>(data_end + 1 + 3 * i + c);
  ImageResult res;
  res.image = to_rgba(img);
  return res;
}

RgbaImage to_rgba(const IndexedImage& img) {
  RgbaImage out;
  out.width = img.width;
  out.height = img.height;
  out.pixels.resize(img.pixels.size() * 4);
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    const auto& c = img.palette[img.pixels[i]];
    out.pixels[4 * i] = c[0];
    out.pixels[4 * i + 1] = c[1];
    out.pixels[4 * i + 2] = c[2];
    out.pixels[4 * i + 3] = 255;  // skins are opaque; index 255 is not transparent on models
  }
  return out;
}

}  // namespace md2
