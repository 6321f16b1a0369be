// Where outputs go and how they are written: one output or a folder of them, all-or-nothing sets,
// and the files of a glTF output.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "base/context.hpp"
#include "inputs/inputs.hpp"
#include "md2/md2.hpp"

namespace md2tool {

// -o names one output file: false (and a usage message) when it is given with several inputs.
bool one_output(const std::string& output, std::size_t inputs, const Context& ctx);
// Where an input's outputs go: --out-dir (or ".") / its mirrored path, the folders created;
// "" after printing error[IO_WRITE] when a folder cannot be made.
std::filesystem::path output_base(const std::string& out_dir, const Input& in, const Context& ctx);
// The folders above `file` made; false after printing error[IO_WRITE] when one cannot be.
bool make_parent_folder(const std::filesystem::path& file, const Context& ctx);

// Writes several files all or nothing: each one atomically; when one fails, those already
// written by this set are removed (an OBJ sequence, a .gltf with its .bin and PNGs).
class OutputSet {
 public:
  explicit OutputSet(const Context& ctx) : ctx_(ctx) {}
  // False after printing error[IO_WRITE] and removing what the set wrote.
  bool put(const std::filesystem::path& path, std::span<const std::span<const std::byte>> pieces);
  bool put(const std::filesystem::path& path, std::span<const std::byte> bytes);
  const std::vector<std::filesystem::path>& written() const { return written_; }

 private:
  const Context& ctx_;
  std::vector<std::filesystem::path> written_;
};

// glTF outputs: names the .bin and the PNGs beside a .gltf (nothing for a .glb), and lists the
// files to write, side files first: images that the writer shares are listed once.
void name_gltf_files(const std::filesystem::path& out, std::size_t skins, md2::GltfOptions& g);
struct OutFile {
  std::filesystem::path path;
  std::vector<std::span<const std::byte>> pieces;
};
std::vector<OutFile> gltf_files(const std::filesystem::path& out, const md2::GltfOptions& g,
                                const md2::GltfOutput& written, const std::vector<md2::GltfSkin>& skins);

}  // namespace md2tool
