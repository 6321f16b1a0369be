// Finding a model's skin images on disk. Skin names come from an untrusted file: a name that
// is absolute, has a '..' component, or resolves (through links) outside the allowed roots is
// refused and never opened.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "md2/md2.hpp"

namespace md2tool {

struct SkinSearch {
  std::filesystem::path model_path;
  std::filesystem::path game_dir;  // empty: none
};

struct FoundSkin {
  std::filesystem::path path;  // the image file to read (the archive, for an entry)
  std::string name;            // the variant name
  const md2::PakEntry* entry = nullptr;  // set when the image is an entry of a PAK
};

struct SkinLookup {
  std::vector<FoundSkin> skins;
  std::vector<md2::Diagnostic> diagnostics;  // offsets point at the skin names in the MD2
};

// Tries each name relative to --game-dir and to the model's folder, then the same base name
// with another extension (pcx, png, tga, jpg, jpeg, bmp; any letter case) beside the model;
// when no name resolves, <model stem>.* or skin.* beside the model (a note says so).
SkinLookup find_skins(const md2::Model& model, const md2::Header& header, const SkinSearch& search);

// The same lookup inside a PAK for the model at `model_entry`: each name as a path in the
// archive, then beside the model, then its stem with another image extension beside the
// model; then <model stem>.* or skin.* beside the model. Unsafe names are refused.
SkinLookup find_skins_in_pak(const md2::Model& model, const md2::Header& header, const md2::PakIndex& pak,
                             const std::string& model_entry, const std::filesystem::path& archive);

}  // namespace md2tool
