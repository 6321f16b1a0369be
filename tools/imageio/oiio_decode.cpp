// Any image OpenImageIO reads, as 8-bit sRGB RGBA with straight alpha.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "exr_header.hpp"
#include "formats.hpp"
#include "oiio_module.hpp"

namespace md2io {
namespace {

constexpr uint64_t kMaxFloatPixels = uint64_t{4096} * 4096;  // float reads: 64 MiB a channel

uint8_t to_srgb8(float linear) {
  const float c = std::clamp(std::isnan(linear) ? 0.0f : linear, 0.0f, 1.0f);
  const float s = c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  return static_cast<uint8_t>(std::lround(s * 255.0f));
}

uint8_t to_unorm8(float v) {
  return static_cast<uint8_t>(std::lround(std::clamp(std::isnan(v) ? 0.0f : v, 0.0f, 1.0f) * 255.0f));
}

// Grey, grey + alpha, RGB or RGBA (more channels: the first four) into RGBA.
void expand(const float* src, int channels, bool linear, uint8_t* dst) {
  const auto colour = [&](float v) { return linear ? to_srgb8(v) : to_unorm8(v); };
  const float alpha = channels == 2 ? src[1] : channels >= 4 ? src[3] : 1.0f;
  const bool grey = channels <= 2;
  dst[0] = colour(src[0]);
  dst[1] = colour(grey ? src[0] : src[1]);
  dst[2] = colour(grey ? src[0] : src[2]);
  dst[3] = to_unorm8(alpha);
}

std::string check_spec(const OIIO::ImageSpec& s, uint32_t max_side) {
  if (s.width < 1 || s.height < 1 || static_cast<uint32_t>(s.width) > max_side ||
      static_cast<uint32_t>(s.height) > max_side)
    return "size " + std::to_string(s.width) + "x" + std::to_string(s.height) + " is outside 1.." +
           std::to_string(max_side);
  if (s.depth > 1) return "a volume image (depth " + std::to_string(s.depth) + ")";
  if (s.deep) return "a deep image";
  if (s.nchannels < 1 || s.nchannels > 64) return std::to_string(s.nchannels) + " channels";
  const bool is_float = s.format.basetype == OIIO::TypeDesc::FLOAT || s.format.basetype == OIIO::TypeDesc::HALF ||
                        s.format.basetype == OIIO::TypeDesc::DOUBLE;
  if (is_float && uint64_t(s.width) * uint64_t(s.height) > kMaxFloatPixels)
    return "a float image over 4096x4096 pixels";
  return {};
}

}  // namespace

namespace {

std::string decode_with(const char* reader, const void* data, std::size_t size, uint32_t max_side, Image& out) {
  // Skins are small: one thread reads them (no pool to start, none left behind).
  [[maybe_unused]] static const bool one_thread = OIIO::attribute("threads", 1);
  OIIO::Filesystem::IOMemReader proxy(const_cast<void*>(data), size);
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // glTF textures keep straight alpha
  void* proxy_ptr = &proxy;                       // the readers of OpenImageIO 2.4 look for it in the config
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy_ptr);
  auto in = OIIO::ImageInput::create(reader, false, &config, &proxy);
  if (!in) return OIIO::geterror();
  if (!in->supports("ioproxy")) return std::string("OpenImageIO's ") + reader + " reader cannot read from memory";
  // Making the reader may have read from the proxy (2.4's DDS check leaves it past the
  // header), so the reader starts from the first byte again.
  proxy.seek(0);
  OIIO::ImageSpec spec;
  if (!in->open(std::string("image.") + reader, spec, config)) return in->geterror();
  if (std::string why = check_spec(spec, max_side); !why.empty()) return why;
  const int nch = std::min(spec.nchannels, 4);
  const bool is_float = spec.format.basetype == OIIO::TypeDesc::FLOAT || spec.format.basetype == OIIO::TypeDesc::HALF ||
                        spec.format.basetype == OIIO::TypeDesc::DOUBLE;
  const bool linear = is_float && !OIIO::Strutil::iequals(spec.get_string_attribute("oiio:ColorSpace"), "sRGB");
  // Whole-number formats are read as 8 bits (OpenImageIO rounds 16-bit values), floats as floats.
  const OIIO::TypeDesc as = is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
  const std::size_t pixels = std::size_t(spec.width) * std::size_t(spec.height);
  std::vector<unsigned char> raw(pixels * nch * as.size());
  if (!in->read_image(0, 0, 0, nch, as, raw.data())) return in->geterror();
  out.width = static_cast<uint32_t>(spec.width);
  out.height = static_cast<uint32_t>(spec.height);
  out.rgba.resize(pixels * 4);
  std::vector<float> px(static_cast<std::size_t>(nch));
  for (std::size_t i = 0; i < pixels; ++i) {
    for (int c = 0; c < nch; ++c)
      px[c] = is_float ? reinterpret_cast<const float*>(raw.data())[i * nch + c] : float(raw[i * nch + c]) / 255.0f;
    expand(px.data(), nch, linear, &out.rgba[i * 4]);
  }
  return {};
}

}  // namespace

// Only the reader the first bytes name (formats.hpp); whatever OpenImageIO throws (a hostile
// header's allocation) is a message too.
std::string decode(const void* data, std::size_t size, uint32_t max_side, Image& out) {
  const char* reader = reader_for(data, size);
  if (!reader) return "not TIFF, DDS, OpenEXR, WebP, PSD or Radiance HDR";
  if (std::strcmp(reader, "openexr") == 0)
    if (std::string why = check_exr_header(static_cast<const uint8_t*>(data), size, max_side); !why.empty()) return why;
  try {
    return decode_with(reader, data, size, max_side, out);
  } catch (const std::exception& e) {
    return std::string("OpenImageIO's ") + reader + " reader failed: " + e.what();
  }
}

}  // namespace md2io
