/* The ABI between md2tool and its OpenImageIO module (md2tool-oiio.so), which md2tool opens with
 * dlopen on first need so that OpenImageIO's start-up (~0.45 s, 260 shared objects) stays off
 * every path that PCX, PNG, TGA, JPEG and BMP skins and PNG previews take. Plain C so that the
 * module and the tool agree on nothing but this table. Everything works in memory: the module
 * reads no file and writes none (md2tool owns files). */
#ifndef MD2_IMAGEIO_H
#define MD2_IMAGEIO_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MD2IO_ABI 2
#define MD2IO_SYMBOL "md2io_get_api"

typedef struct {
  uint32_t width, height;
  uint8_t* rgba; /* width * height * 4 bytes, straight alpha, sRGB; owned by the module */
} md2io_image;

typedef struct {
  uint8_t* data; /* owned by the module: release with md2io_api.release */
  size_t size;
} md2io_bytes;

/* Data, not colour (a vertex animation texture): RGBA texels written as they are, with no
 * colour-space conversion. Exactly one of f32 (for "exr": written as half float) and u16 (for
 * "png": written as 16-bit) is set. */
typedef struct {
  uint32_t width, height;
  const float* f32;    /* width * height * 4, or NULL */
  const uint16_t* u16; /* width * height * 4, or NULL */
} md2io_data;

typedef struct md2io_anim md2io_anim;

/* Every call returns 1 on success; on failure 0 with a message in err (NUL-terminated). */
typedef struct {
  uint32_t abi;                 /* MD2IO_ABI */
  const char* (*library)(void); /* e.g. "OpenImageIO 2.4.7" */
  /* TIFF, DDS, OpenEXR, WebP, PSD or Radiance HDR (the first bytes pick the one reader tried:
   * formats.hpp), converted to 8-bit sRGB RGBA: 16-bit rounded, float and half taken as linear
   * and encoded to sRGB. Images wider or taller than max_side are refused before their pixels
   * are read. */
  int (*decode)(const void* data, size_t size, uint32_t max_side, md2io_image* out, char* err, size_t errlen);
  /* One still as the format of ext ("jpg", "webp", "tif", "exr"...); quality 1..100 for the
   * lossy ones. exr is linear half float with alpha. */
  int (*encode)(const md2io_image* image, const char* ext, int quality, md2io_bytes* out, char* err, size_t errlen);
  /* 1 when ext can hold an animation here. */
  int (*can_animate)(const char* ext);
  /* An animation, frame by frame; loop: 1 plays forever, 0 once. */
  md2io_anim* (*anim_begin)(const char* ext, uint32_t width, uint32_t height, int loop, char* err, size_t errlen);
  int (*anim_frame)(md2io_anim* anim, const uint8_t* rgba, uint32_t delay_centiseconds, char* err, size_t errlen);
  /* Finishes (and frees) the animation; out gets the file's bytes. With out NULL it is discarded. */
  int (*anim_end)(md2io_anim* anim, md2io_bytes* out, char* err, size_t errlen);
  void (*release)(void* data); /* md2io_image.rgba and md2io_bytes.data */
  /* ABI 2: a data texture as "exr" (RGBA half, no compression loss beyond half's precision:
   * ZIP) or "png" (RGBA 16-bit). */
  int (*encode_data)(const md2io_data* data, const char* ext, md2io_bytes* out, char* err, size_t errlen);
} md2io_api;

typedef const md2io_api* (*md2io_get_api_fn)(uint32_t abi);

#ifdef __cplusplus
}
#endif

#endif
