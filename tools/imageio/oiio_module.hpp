// Inside the OpenImageIO module: the only code of md2tool that includes OpenImageIO.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

namespace md2io {

struct Image {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgba;  // straight alpha, sRGB
};

// Each returns an empty string on success, else what went wrong.
// Bytes that formats.hpp's reader_for names, with that reader only.
std::string decode(const void* data, std::size_t size, uint32_t max_side, Image& out);
std::string encode(const Image& image, const std::string& ext, int quality, std::vector<uint8_t>& out);
// Data texels as they are: float as half in "exr", uint16 in "png".
std::string encode_data(uint32_t width, uint32_t height, const float* f32, const uint16_t* u16, const std::string& ext,
                        std::vector<uint8_t>& out);

// A GIF encoded by OpenImageIO frame by frame as the frames come (so encoding runs beside the
// rendering of the next one), its timing set when it ends.
class Animation {
 public:
  Animation(uint32_t width, uint32_t height, bool loop);
  Animation(const Animation&) = delete;  // the proxy writes into bytes_
  Animation& operator=(const Animation&) = delete;
  std::string add(const uint8_t* rgba, uint16_t delay);
  std::string finish(std::vector<uint8_t>& out);

 private:
  OIIO::ImageSpec spec_;
  bool loop_;
  std::vector<unsigned char> bytes_;
  OIIO::Filesystem::IOVecOutput proxy_{bytes_};
  std::unique_ptr<OIIO::ImageOutput> out_;
  std::vector<uint16_t> delays_;
};

}  // namespace md2io
