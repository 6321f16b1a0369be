// render-thumbnail's files: the format by extension (-o, else --format), PNG through stb (no
// OpenImageIO), every other format through the OpenImageIO module (imageio.hpp).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "base/context.hpp"
#include "inputs/inputs.hpp"
#include "options/render.hpp"

namespace md2tool {

struct PreviewFormat {
  std::string ext;  // "png", "jpg", "webp", "tif", "exr", "gif"
  bool alpha = true;
};

// The preview formats, for --help and the docs.
const std::vector<std::string>& preview_extensions();

// The format -o or --format asks for, checked against the other flags (a transparent background
// needs alpha; --animate needs GIF here). Prints why and returns false when it is refused;
// `status` is then the exit code.
bool preview_format(const RenderCmdOptions& o, bool transparent, PreviewFormat& out, int& status, const Context& ctx);

// Where one input's preview goes: -o, else <out-dir>/<rel><suffix>.<ext>; empty on failure.
std::filesystem::path preview_path(const RenderCmdOptions& o, const Input& input, const PreviewFormat& f,
                                   const std::string& suffix, Context& job);

// Encodes and writes one image; an exit code.
int write_preview(const RenderCmdOptions& o, const PreviewFormat& f, const Input& input, const md2::RgbaImage& image,
                  Context& job);

// Writes bytes already encoded (an animation); an exit code.
int put_preview(const std::filesystem::path& out, const Input& input, const std::vector<std::byte>& bytes,
                const std::string& what, Context& job);

}  // namespace md2tool
