// Finding a model's skin images. Skin names come from an untrusted file: a name that is
// absolute, has a '..' component, or resolves (through links) outside the model's folder and
// the game folder is refused and never opened.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "inputs/gamefs.hpp"
#include "inputs/inputs.hpp"
#include "inputs/player.hpp"
#include "md2/md2.hpp"

namespace md2tool {

struct FoundSkin {
  FileRef file;
  std::string name;  // the variant name: the file's stem, unique within the model
  // Set for an image a player folder holds (it may be a screenshot): the MD2's skin size, whose
  // aspect ratio the image must have to be a skin.
  std::optional<std::array<int32_t, 2>> aspect_of;
  // A player skin's other files of its stem (PlayerFolder::left_out): tried when `file` turns out
  // not to have the skin's shape (md2::stem_skin_choice).
  std::vector<FileRef> same_stem;
  // The file `file` replaced for that reason (a picture named like the skin), for the notes.
  std::optional<FileRef> picture;
};

struct SkinLookup {
  std::vector<FoundSkin> skins;
  std::vector<md2::Diagnostic> diagnostics;  // offsets point at the skin names in the MD2
};

// The skins the MD2 names, as the engine would find them: each name ('\' read as '/') in the
// game folder, then relative to the model's folder, then its file name beside the model, then
// its stem with another image extension beside the model. Names that resolve to one file give
// one skin (SKIN_DUPLICATE). When no name resolves: <stem>.* beside the model, else the one
// image beside it whose name starts with the model's stem, else skin.* (SKIN_GUESSED); never
// an unrelated image.
SkinLookup find_skins(const md2::Model& model, const md2::Header& header, const Input& input, const Folder& beside,
                      const GameDir& game);

// A player's skins: every skin image in its folder, the default first: the one the MD2 names
// (by file stem), else the one named like the folder, else the first by name.
SkinLookup player_skins(const md2::Model& model, const PlayerFolder& player);

}  // namespace md2tool
