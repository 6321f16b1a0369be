// The OpenImageIO module (md2tool-oiio.so), opened with dlopen the first time something needs
// it: a skin stb cannot read (TIFF, DDS, PSD, WebP, EXR, HDR...), a preview that is not PNG, an
// animation. Nothing else loads it, so `info` and PNG work start as fast as before.
// Where it is: $MD2TOOL_IMAGEIO (a path), else beside the md2tool binary (the build tree), else
// <libdir>/md2tool/ relative to the binary (installed).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "md2/md2.hpp"
#include "md2_imageio.h"

namespace md2tool {

class ImageIo {
 public:
  // The module, loaded once per process; nullptr with `why` saying what is missing.
  static const ImageIo* get(std::string& why);

  std::string library() const;  // e.g. "OpenImageIO 2.4.7"
  // Each returns an empty string, or what went wrong.
  std::string decode(std::span<const std::byte> bytes, md2::RgbaImage& out) const;  // needs_imageio's formats
  std::string encode(const md2::RgbaImage& image, const std::string& ext, int quality,
                     std::vector<std::byte>& out) const;
  bool can_animate(const std::string& ext) const;
  // A data texture (RGBA texels as they are): float as "exr" (half), 16-bit as "png".
  std::string encode_data(uint32_t width, uint32_t height, std::span<const float> f32, std::span<const uint16_t> u16,
                          const std::string& ext, std::vector<std::byte>& out) const;

  // An animation encoded frame by frame (frames must all have the size given to begin).
  class Animation {
   public:
    ~Animation();
    std::string add(const md2::RgbaImage& frame, uint16_t delay_centiseconds);
    std::string finish(std::vector<std::byte>& out);

   private:
    friend class ImageIo;
    Animation(const md2io_api* api, md2io_anim* anim, uint32_t width, uint32_t height)
        : api_(api), anim_(anim), width_(width), height_(height) {}
    const md2io_api* api_;
    md2io_anim* anim_;
    uint32_t width_, height_;
  };
  std::unique_ptr<Animation> begin(const std::string& ext, uint32_t width, uint32_t height, bool loop,
                                   std::string& why) const;

 private:
  explicit ImageIo(const md2io_api* api) : api_(api) {}
  const md2io_api* api_;
};

// Whether the bytes are of a format md2tool gives OpenImageIO (TIFF, DDS, EXR, WebP, PSD, HDR:
// formats.hpp): only those go to the module, and a missing module is then reported as missing
// rather than as an unreadable image.
bool needs_imageio(std::span<const std::byte> bytes);

}  // namespace md2tool
