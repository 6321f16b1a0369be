// md2tool-oiio.so: the C table md2tool finds with dlsym (md2_imageio.h) over oiio_decode.cpp and
// oiio_encode.cpp. Errors become messages in the caller's buffer; nothing throws across.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include <OpenImageIO/imageio.h>

#include "md2_imageio.h"
#include "oiio_module.hpp"

struct md2io_anim {
  md2io::Animation anim;
  md2io_anim(uint32_t w, uint32_t h, bool loop) : anim(w, h, loop) {}
};

namespace {

int fail(const std::string& why, char* err, size_t errlen) {
  if (err && errlen) std::snprintf(err, errlen, "%s", why.empty() ? "unknown error" : why.c_str());
  return 0;
}

template <class F>
int guarded(char* err, size_t errlen, F&& f) {
  try {
    const std::string why = f();
    return why.empty() ? 1 : fail(why, err, errlen);
  } catch (const std::exception& e) {
    return fail(e.what(), err, errlen);
  } catch (...) {
    return fail("unknown exception", err, errlen);
  }
}

uint8_t* copy_out(const std::vector<uint8_t>& v) {
  auto* p = static_cast<uint8_t*>(std::malloc(v.empty() ? 1 : v.size()));
  if (!p) throw std::bad_alloc();
  if (!v.empty()) std::memcpy(p, v.data(), v.size());
  return p;
}

const char* library() {
  static const std::string v = "OpenImageIO " + std::string(OIIO_VERSION_STRING);
  return v.c_str();
}

int decode(const void* data, size_t size, uint32_t max_side, md2io_image* out, char* err, size_t errlen) {
  return guarded(err, errlen, [&]() -> std::string {
    md2io::Image img;
    if (std::string why = md2io::decode(data, size, max_side, img); !why.empty()) return why;
    *out = {img.width, img.height, copy_out(img.rgba)};
    return {};
  });
}

int encode(const md2io_image* image, const char* ext, int quality, md2io_bytes* out, char* err, size_t errlen) {
  return guarded(err, errlen, [&]() -> std::string {
    md2io::Image img{image->width, image->height, {}};
    img.rgba.assign(image->rgba, image->rgba + std::size_t(image->width) * image->height * 4);
    std::vector<uint8_t> bytes;
    if (std::string why = md2io::encode(img, ext, quality, bytes); !why.empty()) return why;
    *out = {copy_out(bytes), bytes.size()};
    return {};
  });
}

// OpenImageIO 2.4 writes animations as GIF only (its WebP writer has no subimages).
int can_animate(const char* ext) { return ext && std::strcmp(ext, "gif") == 0; }

md2io_anim* anim_begin(const char* ext, uint32_t w, uint32_t h, int loop, char* err, size_t errlen) {
  if (!can_animate(ext)) return fail(std::string("no animated ") + (ext ? ext : "?") + " writer", err, errlen), nullptr;
  try {
    return new md2io_anim(w, h, loop != 0);
  } catch (const std::exception& e) {
    return fail(e.what(), err, errlen), nullptr;
  } catch (...) {
    return fail("unknown exception", err, errlen), nullptr;
  }
}

int anim_frame(md2io_anim* a, const uint8_t* rgba, uint32_t delay, char* err, size_t errlen) {
  return guarded(err, errlen, [&] { return a->anim.add(rgba, static_cast<uint16_t>(delay > 65535 ? 65535 : delay)); });
}

int anim_end(md2io_anim* a, md2io_bytes* out, char* err, size_t errlen) {
  const int ok = guarded(err, errlen, [&]() -> std::string {
    std::vector<uint8_t> bytes;
    if (std::string why = a->anim.finish(bytes); !why.empty()) return why;
    if (out) *out = {copy_out(bytes), bytes.size()};
    return {};
  });
  delete a;
  return ok;
}

void release(void* p) { std::free(p); }

int encode_data(const md2io_data* d, const char* ext, md2io_bytes* out, char* err, size_t errlen) {
  return guarded(err, errlen, [&]() -> std::string {
    std::vector<uint8_t> bytes;
    if (std::string why = md2io::encode_data(d->width, d->height, d->f32, d->u16, ext ? ext : "", bytes); !why.empty())
      return why;
    *out = {copy_out(bytes), bytes.size()};
    return {};
  });
}

constexpr md2io_api kApi = {MD2IO_ABI,  library,    decode,   encode,  can_animate,
                            anim_begin, anim_frame, anim_end, release, encode_data};

}  // namespace

extern "C" __attribute__((visibility("default"))) const md2io_api* md2io_get_api(uint32_t abi) {
  return abi == MD2IO_ABI ? &kApi : nullptr;
}
