// Animated GIF (giflib, the only file that uses it): one palette for every frame, from the median
// cut of all their colours, and each pixel's index from a lookup table, so a frame costs a table
// lookup a pixel and giflib's LZW (OpenImageIO's writer quantised each frame on its own, 48 ms
// for 256x256). An opaque animation's frames after the first hold only what changed (a model
// moving on a still background: the background is written once). Each frame has its own delay;
// the NETSCAPE2.0 block makes it loop.
#include <gif_lib.h>

#include <algorithm>
#include <cstring>

#include "md2/image.hpp"
#include "median_cut.hpp"

namespace md2 {

namespace {

int append(GifFileType* gif, const GifByteType* data, int size) {
  auto* out = static_cast<std::vector<std::byte>*>(gif->UserData);
  const auto* p = reinterpret_cast<const std::byte*>(data);
  out->insert(out->end(), p, p + size);
  return size;
}

// The frames' palette as giflib's colour map (256 entries: a GIF's table is a power of two).
// `transparent` is the last used index: for the frames' transparent pixels, or, when every
// pixel is opaque, for the pixels a frame leaves as the one before drew them.
struct GifPalette {
  detail::ColourHistogram::Result cut;
  int transparent = -1;
  bool opaque = true;  // no pixel of any frame is transparent: frames after the first are differences
};

GifPalette frames_palette(std::span<const RgbaImage> frames) {
  detail::ColourHistogram h;
  for (const RgbaImage& f : frames) h.add(f);
  GifPalette p;
  p.opaque = !h.any_transparent();
  p.cut = h.palette(frames.size() > 1 || !p.opaque ? 255 : 256);
  if (frames.size() > 1 || !p.opaque) p.transparent = static_cast<int>(p.cut.colours.size());
  return p;
}

bool put_loop(GifFileType* gif) {
  static const GifByteType kApp[] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
  static const GifByteType kForever[] = {1, 0, 0};
  return EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_OK &&
         EGifPutExtensionBlock(gif, sizeof kApp, kApp) == GIF_OK &&
         EGifPutExtensionBlock(gif, sizeof kForever, kForever) == GIF_OK && EGifPutExtensionTrailer(gif) == GIF_OK;
}

// Each pixel's palette index (the transparent one for a transparent pixel).
void index_frame(const RgbaImage& f, const GifPalette& p, std::vector<GifPixelType>& out) {
  out.resize(std::size_t{f.width} * f.height);
  const uint8_t* px = f.pixels.data();
  for (std::size_t i = 0; i < out.size(); ++i, px += 4)
    out[i] = px[3] < 128 ? static_cast<GifPixelType>(p.transparent) : p.cut.index[detail::ColourHistogram::key(px)];
}

struct Rect {
  int x = 0, y = 0, w = 1, h = 1;
};

// The smallest rectangle holding every pixel where `cur` differs from `prev` (1x1 when none).
Rect changed(const std::vector<GifPixelType>& cur, const std::vector<GifPixelType>& prev, int w, int h) {
  int x0 = w, y0 = h, x1 = -1, y1 = -1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (cur[static_cast<std::size_t>(y * w + x)] != prev[static_cast<std::size_t>(y * w + x)])
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  return x1 < 0 ? Rect{} : Rect{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

// One frame. An opaque animation's frames after the first hold only the rectangle that changed,
// its unchanged pixels transparent over the frame before (kept: DISPOSE_DO_NOT); a transparent
// one's frames are whole, the canvas cleared before each (DISPOSE_BACKGROUND).
bool put_frame(GifFileType* gif, const std::vector<GifPixelType>& cur, const std::vector<GifPixelType>* prev, int w,
               int h, uint16_t delay, const GifPalette& p) {
  GraphicsControlBlock gcb{p.opaque ? DISPOSE_DO_NOT : DISPOSE_BACKGROUND, false, delay,
                           p.opaque && !prev ? NO_TRANSPARENT_COLOR : p.transparent};
  GifByteType ext[4];
  const auto n = static_cast<int>(EGifGCBToExtension(&gcb, ext));
  if (EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, n, ext) != GIF_OK) return false;
  const bool diff = p.opaque && prev;
  const Rect r = diff ? changed(cur, *prev, w, h) : Rect{0, 0, w, h};
  if (EGifPutImageDesc(gif, r.x, r.y, r.w, r.h, false, nullptr) != GIF_OK) return false;
  std::vector<GifPixelType> row(static_cast<std::size_t>(r.w));
  for (int y = r.y; y < r.y + r.h; ++y) {
    for (int x = r.x; x < r.x + r.w; ++x) {
      const auto i = static_cast<std::size_t>(y * w + x);
      row[static_cast<std::size_t>(x - r.x)] =
          diff && cur[i] == (*prev)[i] ? static_cast<GifPixelType>(p.transparent) : cur[i];
    }
    if (EGifPutLine(gif, row.data(), r.w) != GIF_OK) return false;
  }
  return true;
}

std::vector<std::byte> failed(std::string& error, std::string why) {
  error = std::move(why);
  return {};
}

std::string gif_error(int code) {
  const char* s = GifErrorString(code);
  return std::string("GIF: ") + (s ? s : "error " + std::to_string(code));
}

}  // namespace

std::vector<std::byte> encode_gif(std::span<const RgbaImage> frames, std::span<const uint16_t> delays, bool loop,
                                  std::string& error) {
  error.clear();
  if (frames.empty() || frames.size() != delays.size())
    return failed(error, "GIF: a delay for each of one or more frames");
  const uint32_t w = frames[0].width, h = frames[0].height;
  for (const RgbaImage& f : frames)
    if (f.width != w || f.height != h || w == 0 || h == 0 || w > 65535 || h > 65535 ||
        f.pixels.size() != std::size_t{w} * h * 4)
      return failed(error, "GIF: every frame must have the first's size, 1..65535 pixels a side");
  const GifPalette p = frames_palette(frames);
  GifColorType colours[256] = {};
  for (std::size_t i = 0; i < p.cut.colours.size(); ++i)
    colours[i] = {p.cut.colours[i][0], p.cut.colours[i][1], p.cut.colours[i][2]};
  ColorMapObject* map = GifMakeMapObject(256, colours);
  std::vector<std::byte> out;
  int code = 0;
  GifFileType* gif = map ? EGifOpen(&out, append, &code) : nullptr;
  bool ok = gif != nullptr;
  if (ok) {
    EGifSetGifVersion(gif, true);
    ok = EGifPutScreenDesc(gif, static_cast<int>(w), static_cast<int>(h), 8, 0, map) == GIF_OK &&
         (!loop || put_loop(gif));
    std::vector<GifPixelType> cur, prev;
    const int iw = static_cast<int>(w), ih = static_cast<int>(h);
    for (std::size_t k = 0; ok && k < frames.size(); ++k) {
      index_frame(frames[k], p, cur);
      ok = put_frame(gif, cur, k == 0 ? nullptr : &prev, iw, ih, delays[k], p);
      std::swap(cur, prev);
    }
    if (!ok) code = gif->Error;
    if (EGifCloseFile(gif, &code) != GIF_OK) ok = false;
  }
  GifFreeMapObject(map);
  if (!ok) return failed(error, gif_error(code));
  return out;
}

}  // namespace md2
