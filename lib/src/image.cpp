// Image decode and PNG encode in memory. stb (Debian's libstb) covers the common formats
// without OpenImageIO's start-up cost (261 shared libraries, ~0.45 s a process).
#include <cstring>

#include <stb_image.h>
#include <stb_image_write.h>

#include "md2/md2.hpp"

namespace md2 {

ImageResult decode_image(std::span<const std::byte> bytes) {
  if (!bytes.empty() && bytes[0] == std::byte{0x0A}) return decode_pcx(bytes);
  ImageResult res;
  const auto fail = [&](std::string why) {
    res.error = Diagnostic{Code::IMAGE_UNSUPPORTED, code_info(Code::IMAGE_UNSUPPORTED).severity, 0, {std::move(why)}};
    return res;
  };
  if (bytes.size() > static_cast<std::size_t>(INT32_MAX)) return fail("file too large");
  const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int len = static_cast<int>(bytes.size());
  int w = 0, h = 0, channels = 0;
  // Check the size before decoding so a hostile header cannot make stb allocate gigabytes.
  if (!stbi_info_from_memory(data, len, &w, &h, &channels)) return fail(stbi_failure_reason());
  if (w <= 0 || h <= 0 || static_cast<uint32_t>(w) > kMaxImageSize || static_cast<uint32_t>(h) > kMaxImageSize)
    return fail("size " + std::to_string(w) + "x" + std::to_string(h) + " is outside 1..16384");
  stbi_uc* pixels = stbi_load_from_memory(data, len, &w, &h, &channels, 4);
  if (!pixels) return fail(stbi_failure_reason());
  RgbaImage img;
  img.width = static_cast<uint32_t>(w);
  img.height = static_cast<uint32_t>(h);
  img.pixels.assign(pixels, pixels + static_cast<std::size_t>(w) * h * 4);
  stbi_image_free(pixels);
  res.image = std::move(img);
  return res;
}

std::vector<std::byte> encode_png(const RgbaImage& img) {
  std::vector<std::byte> out;
  const auto sink = [](void* ctx, void* data, int size) {
    auto* o = static_cast<std::vector<std::byte>*>(ctx);
    const auto* p = static_cast<const std::byte*>(data);
    o->insert(o->end(), p, p + size);
  };
  stbi_write_png_to_func(sink, &out, static_cast<int>(img.width), static_cast<int>(img.height), 4, img.pixels.data(),
                         static_cast<int>(img.width * 4));
  return out;
}

}  // namespace md2
