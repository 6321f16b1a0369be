// Stills in any format OpenImageIO writes, and GIF animations.
#include <cmath>

#include "gif_timing.hpp"
#include "oiio_module.hpp"

namespace md2io {
namespace {

float srgb_to_linear(uint8_t v) {
  const float c = float(v) / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

std::string write_one(const std::string& ext, const OIIO::ImageSpec& spec, OIIO::TypeDesc type, const void* pixels,
                      std::vector<uint8_t>& out) {
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  auto o = OIIO::ImageOutput::create("preview." + ext);
  if (!o) return OIIO::geterror();
  if (!o->set_ioproxy(&proxy)) return "OpenImageIO's " + ext + " writer cannot write to memory";
  if (!o->open("preview." + ext, spec) || !o->write_image(type, pixels) || !o->close()) return o->geterror();
  out.assign(bytes.begin(), bytes.end());
  return {};
}

}  // namespace

std::string encode(const Image& image, const std::string& ext, int quality, std::vector<uint8_t>& out) {
  const int w = static_cast<int>(image.width), h = static_cast<int>(image.height);
  if (ext == "exr") {  // linear half float with alpha, as compositors expect
    OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::HALF);
    spec.attribute("oiio:ColorSpace", "linear");
    std::vector<float> px(image.rgba.size());
    for (std::size_t i = 0; i < px.size(); ++i)
      px[i] = (i % 4 == 3) ? float(image.rgba[i]) / 255.0f : srgb_to_linear(image.rgba[i]);
    return write_one(ext, spec, OIIO::TypeDesc::FLOAT, px.data(), out);
  }
  const bool alpha = ext != "jpg" && ext != "jpeg";
  OIIO::ImageSpec spec(w, h, alpha ? 4 : 3, OIIO::TypeDesc::UINT8);
  spec.attribute("CompressionQuality", quality);
  if (alpha) return write_one(ext, spec, OIIO::TypeDesc::UINT8, image.rgba.data(), out);
  std::vector<uint8_t> rgb(std::size_t(w) * h * 3);
  for (std::size_t i = 0, n = std::size_t(w) * h; i < n; ++i)
    for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = image.rgba[i * 4 + c];
  return write_one(ext, spec, OIIO::TypeDesc::UINT8, rgb.data(), out);
}

std::string encode_data(uint32_t width, uint32_t height, const float* f32, const uint16_t* u16, const std::string& ext,
                        std::vector<uint8_t>& out) {
  const int w = static_cast<int>(width), h = static_cast<int>(height);
  if (ext == "exr" && f32) {
    OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::HALF);
    spec.attribute("compression", "zip");  // lossless: the texels are positions
    return write_one(ext, spec, OIIO::TypeDesc::FLOAT, f32, out);
  }
  if (ext == "png" && u16) {
    OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::UINT16);
    spec.attribute("oiio:UnassociatedAlpha", 1);  // never premultiply data
    return write_one(ext, spec, OIIO::TypeDesc::UINT16, u16, out);
  }
  return "no data writer for " + ext + " with these texels";
}

Animation::Animation(uint32_t width, uint32_t height, bool loop)
    : spec_(static_cast<int>(width), static_cast<int>(height), 4, OIIO::TypeDesc::UINT8), loop_(loop) {
  spec_.attribute("FramesPerSecond", OIIO::TypeRational, std::vector<int>{10, 1}.data());
}

std::string Animation::add(const uint8_t* rgba, uint16_t delay) {
  if (!out_) {
    out_ = OIIO::ImageOutput::create("preview.gif");
    if (!out_) return OIIO::geterror();
    if (!out_->set_ioproxy(&proxy_)) return "OpenImageIO's GIF writer cannot write to memory";
    if (!out_->open("preview.gif", spec_)) return out_->geterror();
  } else if (!out_->open("preview.gif", spec_, OIIO::ImageOutput::AppendSubimage)) {
    return out_->geterror();
  }
  if (!out_->write_image(OIIO::TypeDesc::UINT8, rgba)) return out_->geterror();
  delays_.push_back(delay);
  return {};
}

std::string Animation::finish(std::vector<uint8_t>& out) {
  if (!out_) return "no frames";
  if (!out_->close()) return out_->geterror();
  out.assign(bytes_.begin(), bytes_.end());
  return set_gif_timing(out, delays_, loop_);
}

}  // namespace md2io
