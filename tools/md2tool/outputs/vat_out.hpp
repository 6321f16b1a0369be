// bake-frames --format vat: one mesh's vertex animation texture set (docs/vat.md) written all
// or nothing: <prefix>_pos.exr|png, <prefix>_nrm.png, <prefix>.glb, <prefix>_vat.json.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "base/context.hpp"
#include "md2/md2.hpp"

namespace md2tool {

struct VatArgs {
  std::string mode = "absolute";  // absolute, offset
  std::string format = "exr";     // exr, png16, png8
  uint32_t max_width = 8192;
  float scale = 1.0f / 32.0f;
};

// One mesh's baked frames in row order and the clips over them (first..last index frames).
struct VatPart {
  const md2::Model& model;
  std::span<const md2::FloatFrame> frames;
  std::span<const md2::Clip> clips;
  std::span<const md2::GltfSkin> skins;
  std::string name;  // the .glb's mesh name
};

// False after printing error[VAT_TOO_LARGE] for `file`: the layout's texture would be over
// md2::kVatMaxSide rows (checked before anything is baked).
bool vat_fits(const md2::VatLayout& layout, const std::filesystem::path& file, const Context& ctx);

struct VatFile {
  std::filesystem::path path;
  std::vector<std::byte> bytes;
};
// The part's four files, encoded in memory and appended to `out` (nothing is written); an exit
// code: kExitUsage for a texture over md2::kVatMaxSide, kExitUnavailable when EXR or PNG16 need
// the missing OpenImageIO module, kExitCannotWrite when an encoder fails.
int make_vat_files(const VatArgs& args, const VatPart& part, const std::filesystem::path& dir,
                   const std::string& prefix, const Context& ctx, std::vector<VatFile>& out);

}  // namespace md2tool
