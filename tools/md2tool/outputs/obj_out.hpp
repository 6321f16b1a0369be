// Writing OBJ sequences (convert -o x.obj, bake-frames --format obj): one .obj per frame, one
// .mtl, the first skin as PNG. Frames are made and written one at a time.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "base/context.hpp"

namespace md2tool {

struct ObjSequence {
  std::filesystem::path dir;
  std::string stem;  // <stem>.mtl, <stem>_skin.png
  float scale = 1.0f / 32.0f;
};

// names[i] is the file name of frame i; make(i) builds it. Returns an exit code; on failure
// removes what it wrote.
int write_obj_sequence(const ObjSequence& seq, const md2::Model& m, const std::vector<md2::GltfSkin>& skins,
                       const std::vector<std::string>& names, const std::function<md2::FloatFrame(std::size_t)>& make,
                       const Context& ctx, std::vector<std::filesystem::path>* written_out = nullptr);

}  // namespace md2tool
