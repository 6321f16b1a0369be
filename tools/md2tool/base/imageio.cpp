#include "imageio.hpp"

#include "formats.hpp"

#include <dlfcn.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <string_view>
#include <utility>

namespace md2tool {
namespace fs = std::filesystem;

namespace {

constexpr const char* kModuleName = "md2tool-oiio.so";

std::vector<fs::path> module_candidates() {
  if (const char* env = std::getenv("MD2TOOL_IMAGEIO"); env && *env) return {env};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path dir = exe.parent_path();
  return {dir / kModuleName, (dir / MD2TOOL_MODULE_REL / kModuleName).lexically_normal()};
}

// dlopen's message for the first candidate that exists, else that none does.
const md2io_api* open_module(std::string& why) {
  const std::vector<fs::path> candidates = module_candidates();
  std::string tried;
  for (const fs::path& p : candidates) {
    tried += (tried.empty() ? "" : ", ") + p.string();
    std::error_code ec;
    if (!fs::exists(p, ec)) continue;
    void* h = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      why = "the OpenImageIO module " + p.string() + " cannot be loaded: " + dlerror();
      return nullptr;
    }
    auto get = reinterpret_cast<md2io_get_api_fn>(dlsym(h, MD2IO_SYMBOL));
    const md2io_api* api = get ? get(MD2IO_ABI) : nullptr;
    if (!api) {
      why = "the OpenImageIO module " + p.string() + " is not of this md2tool (ABI " + std::to_string(MD2IO_ABI) + ")";
      return nullptr;
    }
    return api;
  }
  why = "the OpenImageIO module (" + std::string(kModuleName) + ") is not installed; looked for " +
        (tried.empty() ? "nothing" : tried);
  return nullptr;
}

std::string error_text(const std::array<char, 512>& buf) {
  return buf[0] ? buf.data() : "the OpenImageIO module failed";
}

bool whole(const md2::RgbaImage& img) { return img.pixels.size() == std::size_t(img.width) * img.height * 4; }

md2io_image view(const md2::RgbaImage& img) { return {img.width, img.height, const_cast<uint8_t*>(img.pixels.data())}; }

}  // namespace

const ImageIo* ImageIo::get(std::string& why) {
  static std::once_flag once;
  static const md2io_api* api = nullptr;
  static std::string failure;
  std::call_once(once, [] { api = open_module(failure); });
  static const ImageIo instance(api);
  if (!api) why = failure;
  return api ? &instance : nullptr;
}

std::string ImageIo::library() const { return api_->library(); }

std::string ImageIo::decode(std::span<const std::byte> bytes, md2::RgbaImage& out) const {
  std::array<char, 512> err{};
  md2io_image img{};
  if (!api_->decode(bytes.data(), bytes.size(), md2::kMaxImageSize, &img, err.data(), err.size()))
    return error_text(err);
  out.width = img.width;
  out.height = img.height;
  out.pixels.assign(img.rgba, img.rgba + std::size_t(img.width) * img.height * 4);
  api_->release(img.rgba);
  return {};
}

std::string ImageIo::encode(const md2::RgbaImage& image, const std::string& ext, int quality,
                            std::vector<std::byte>& out) const {
  if (!whole(image)) return "an image whose pixels are not width x height x 4 bytes";
  std::array<char, 512> err{};
  const md2io_image in = view(image);
  md2io_bytes bytes{};
  if (!api_->encode(&in, ext.c_str(), quality, &bytes, err.data(), err.size())) return error_text(err);
  const auto* p = reinterpret_cast<const std::byte*>(bytes.data);
  out.assign(p, p + bytes.size);
  api_->release(bytes.data);
  return {};
}

std::string ImageIo::encode_data(uint32_t width, uint32_t height, std::span<const float> f32,
                                 std::span<const uint16_t> u16, const std::string& ext,
                                 std::vector<std::byte>& out) const {
  const std::size_t n = std::size_t{width} * height * 4;
  if ((!f32.empty() && f32.size() != n) || (!u16.empty() && u16.size() != n) || f32.empty() == u16.empty())
    return "data texels that are not width x height x 4 of one type";
  std::array<char, 512> err{};
  const md2io_data in{width, height, f32.empty() ? nullptr : f32.data(), u16.empty() ? nullptr : u16.data()};
  md2io_bytes bytes{};
  if (!api_->encode_data(&in, ext.c_str(), &bytes, err.data(), err.size())) return error_text(err);
  const auto* p = reinterpret_cast<const std::byte*>(bytes.data);
  out.assign(p, p + bytes.size);
  api_->release(bytes.data);
  return {};
}

bool ImageIo::can_animate(const std::string& ext) const { return api_->can_animate(ext.c_str()) != 0; }

std::unique_ptr<ImageIo::Animation> ImageIo::begin(const std::string& ext, uint32_t width, uint32_t height, bool loop,
                                                   std::string& why) const {
  std::array<char, 512> err{};
  md2io_anim* a = api_->anim_begin(ext.c_str(), width, height, loop ? 1 : 0, err.data(), err.size());
  if (!a) {
    why = error_text(err);
    return nullptr;
  }
  return std::unique_ptr<Animation>(new Animation(api_, a, width, height));
}

ImageIo::Animation::~Animation() {
  if (anim_) api_->anim_end(anim_, nullptr, nullptr, 0);
}

std::string ImageIo::Animation::add(const md2::RgbaImage& frame, uint16_t delay) {
  if (!whole(frame) || frame.width != width_ || frame.height != height_)
    return "a frame of another size than the animation's";
  std::array<char, 512> err{};
  if (!api_->anim_frame(anim_, frame.pixels.data(), delay, err.data(), err.size())) return error_text(err);
  return {};
}

std::string ImageIo::Animation::finish(std::vector<std::byte>& out) {
  std::array<char, 512> err{};
  md2io_bytes bytes{};
  md2io_anim* a = std::exchange(anim_, nullptr);
  if (!api_->anim_end(a, &bytes, err.data(), err.size())) return error_text(err);
  const auto* p = reinterpret_cast<const std::byte*>(bytes.data);
  out.assign(p, p + bytes.size);
  api_->release(bytes.data);
  return {};
}

bool needs_imageio(std::span<const std::byte> bytes) {
  return md2io::reader_for(bytes.data(), bytes.size()) != nullptr;
}

}  // namespace md2tool
