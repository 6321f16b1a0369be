// PCX (ZSoft version 5, 8 bits, one plane, RLE, 256-colour palette after a 0x0C byte): the
// format of Quake 2 skins. The palette is found as Quake 2 finds it (see decode_pcx).
#include <algorithm>
#include <cstring>
#include <optional>
#include <string>

#include "core/common/reader.hpp"
#include "md2/core.hpp"

namespace md2 {

std::vector<std::byte> encode_pcx(const IndexedImage& img) {
  detail::Writer w;
  const auto u16 = [&](uint32_t v) { w.put(static_cast<uint16_t>(v)); };
  const uint32_t bytes_per_line = (img.width + 1) & ~1u;  // PCX scanlines have even length
  w.put(uint8_t{0x0A});                                   // manufacturer
  w.put(uint8_t{5});                                      // version 3.0 with palette
  w.put(uint8_t{1});                                      // RLE
  w.put(uint8_t{8});                                      // bits per pixel
  u16(0);
  u16(0);
  u16(img.width - 1);
  u16(img.height - 1);
  u16(72);
  u16(72);
  for (int i = 0; i < 48; ++i) w.put(uint8_t{0});  // 16-colour map, unused
  w.put(uint8_t{0});                               // reserved
  w.put(uint8_t{1});                               // planes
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

namespace {

constexpr std::size_t kHeader = 128, kPalette = 768;

ImageResult failure(Code c, uint64_t at, std::vector<std::string> args) {
  ImageResult res;
  res.error = diagnostic(c, at, std::move(args));
  return res;
}

// The header fields this decoder needs, checked before any pixel is read.
struct PcxHeader {
  uint32_t width = 0, height = 0, bytes_per_line = 0;
};
std::optional<ImageResult> check_header(const detail::Reader& r, PcxHeader& h) {
  if (!r.has(0, kHeader)) return failure(Code::IMAGE_PCX_BAD_HEADER, r.size(), {"shorter than its 128-byte header"});
  if (r.at<uint8_t>(0) != 0x0A || r.at<uint8_t>(2) != 1 || r.at<uint8_t>(3) != 8 || r.at<uint8_t>(65) != 1)
    return failure(Code::IMAGE_PCX_BAD_HEADER, 0, {"manufacturer, encoding, bits or planes"});
  const uint32_t xmin = r.at<uint16_t>(4), ymin = r.at<uint16_t>(6), xmax = r.at<uint16_t>(8),
                 ymax = r.at<uint16_t>(10);
  h.bytes_per_line = r.at<uint16_t>(66);
  if (xmax < xmin || ymax < ymin) return failure(Code::IMAGE_PCX_BAD_HEADER, 4, {"window is reversed"});
  h.width = xmax - xmin + 1;
  h.height = ymax - ymin + 1;
  if (h.width > kMaxImageSize || h.height > kMaxImageSize)
    return failure(Code::IMAGE_PCX_BAD_HEADER, 8, {"larger than 16384 pixels"});
  if (h.bytes_per_line < h.width) return failure(Code::IMAGE_PCX_BAD_HEADER, 66, {"bytes per line below the width"});
  return std::nullopt;
}

// Where the RLE data stopped: `end` is the first byte after the last scanline when every row
// was read; otherwise `row` is the scanline that ran out of data.
struct RleEnd {
  bool complete = false;
  uint64_t end = 0;
  uint32_t row = 0;
};

// One scanline from `at`, reading no byte at or after `limit`: its first `width` pixels into
// `row`, the padding up to bytes_per_line dropped. A run may not cross into the next scanline
// (ZSoft's rule); its extra pixels are dropped too. False when the data runs out first.
bool decode_row(const uint8_t* data, uint64_t limit, const PcxHeader& h, uint64_t& at, uint8_t* row) {
  const uint32_t w = h.width, bpl = h.bytes_per_line;
  uint32_t x = 0;
  while (x < bpl) {
    if (at >= limit) return false;
    uint8_t v = data[at++];
    if ((v & 0xC0) != 0xC0) {  // one pixel: most bytes of a skin's data
      if (x < w) row[x] = v;
      ++x;
      continue;
    }
    const uint32_t run = v & 0x3Fu;
    if (at >= limit) return false;
    v = data[at++];
    const uint32_t n = std::min(run, bpl - x);
    if (x < w) std::memset(row + x, v, std::min(n, w - x));
    x += n;
  }
  return true;
}

// Decodes the scanlines from byte 128, reading no byte at or after `limit`. The pixels grow a
// row at a time (reserved up front only when the data could fill them), so a hostile header
// cannot make a small file allocate the 256 MiB of a 16384 x 16384 image.
RleEnd decode_rle(std::span<const std::byte> bytes, const PcxHeader& h, uint64_t limit, std::vector<uint8_t>& pixels) {
  const uint64_t min_row_bytes = (h.bytes_per_line + 62) / 63;  // one byte yields at most 63 pixels
  if (limit > kHeader && min_row_bytes * h.height <= limit - kHeader)
    pixels.reserve(static_cast<std::size_t>(h.width) * h.height);
  const auto* data = reinterpret_cast<const uint8_t*>(bytes.data());
  uint64_t at = kHeader;
  for (uint32_t y = 0; y < h.height; ++y) {
    pixels.resize(pixels.size() + h.width);
    if (!decode_row(data, limit, h, at, pixels.data() + static_cast<std::size_t>(y) * h.width)) return {false, at, y};
  }
  return {true, at, 0};
}

void read_palette(const detail::Reader& r, uint64_t from, Palette& out) {
  for (std::size_t i = 0; i < 256; ++i)
    for (std::size_t c = 0; c < 3; ++c) out[i][c] = r.at<uint8_t>(from + 3 * i + c);
}

}  // namespace

// Quake 2's LoadPCX (ref_gl/gl_image.c; Yamagi's src/client/refresh/files/pcx.c) copies the
// file's last 768 bytes as the palette and never looks for the 0x0C marker before them; some
// tools write no marker (the netpipe/dirtyquake2 skins end image data, then 768 bytes). So the
// palette is the last 768 bytes whenever that many follow the image data.
std::optional<std::array<uint32_t, 2>> pcx_size(std::span<const std::byte> bytes) {
  PcxHeader h;
  if (check_header(detail::Reader(bytes), h)) return std::nullopt;
  return std::array{h.width, h.height};
}

IndexedResult decode_pcx_indexed(std::span<const std::byte> bytes, const Palette* fallback) {
  const detail::Reader r(bytes);
  PcxHeader h;
  IndexedResult res;
  if (auto bad = check_header(r, h)) {
    res.error = bad->error;
    return res;
  }
  const uint64_t size = r.size();
  // With a marker where a palette's would be, the image data must end before the palette: a
  // file whose pixels run short is truncated, not palette-less, as the decoder always held.
  // The marker byte itself may still be the last pixel (an unmarked file whose last index is
  // 12), so the data may reach it but not the 768 bytes after it.
  const bool marked = size >= kHeader + kPalette + 1 && r.at<uint8_t>(size - kPalette - 1) == 0x0C;
  IndexedImage img;
  img.width = h.width;
  img.height = h.height;
  const RleEnd e = decode_rle(bytes, h, marked ? size - kPalette : size, img.pixels);
  if (!e.complete) {
    res.error = diagnostic(Code::IMAGE_PCX_TRUNCATED, marked ? size - kPalette - 1 : e.end, {std::to_string(e.row)});
    return res;
  }
  if (size - e.end >= kPalette) {
    read_palette(r, size - kPalette, img.palette);
    if (!marked || e.end > size - kPalette - 1)
      res.notes.push_back(diagnostic(Code::IMAGE_PCX_PALETTE_UNMARKED, size - kPalette));
  } else if (fallback) {
    img.palette = *fallback;  // the caller says which palette it was (IMAGE_PCX_FALLBACK_PALETTE)
    res.used_fallback_palette = true;
  } else {
    res.error = diagnostic(Code::IMAGE_PCX_NO_PALETTE, e.end, {});
    return res;
  }
  res.image = std::move(img);
  return res;
}

ImageResult decode_pcx(std::span<const std::byte> bytes, const Palette* fallback) {
  IndexedResult in = decode_pcx_indexed(bytes, fallback);
  ImageResult res;
  res.error = std::move(in.error);
  res.notes = std::move(in.notes);
  res.used_fallback_palette = in.used_fallback_palette;
  if (in.image) res.image = to_rgba(*in.image);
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
