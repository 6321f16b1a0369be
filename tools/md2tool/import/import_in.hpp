// The reverse direction's inputs (glTF or an OBJ sequence -> MD2): the files read, each inside
// the input's folder, and handed to the library's readers.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "base/context.hpp"
#include "md2/md2.hpp"

namespace md2tool {

struct Context;

// A glTF (.glb, .gltf) or OBJ (.obj) input, by its extension or its "glTF" magic.
bool is_import_input(const std::filesystem::path& file);

struct ImportSource {
  md2::ImportResult result;
  std::string read_error;  // the input (or a frame of its sequence) could not be read
  uint64_t bytes_in = 0;
  std::vector<std::filesystem::path> files;  // what was read, for -v
};
// Reads the input: a glTF with the buffers and images its URIs name (refused unless they lie
// inside the input's folder once links are resolved), or an OBJ sequence: x_0000.obj,
// x_0001.obj, ... from the named file on while they exist (a name without _NNNN: that file
// alone), with the first mtllib's map_Kd as the image.
ImportSource read_import(const std::filesystem::path& file, const md2::ImportOptions& options);

}  // namespace md2tool
