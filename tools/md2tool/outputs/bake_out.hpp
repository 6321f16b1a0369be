// bake-frames' outputs made of whole baked frames: the glTF or MD2 flipbook and the vertex
// animation textures (vat_out.hpp), for a model and a player's weapon beside it. The OBJ
// sequence is cmd_bake.cpp's.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "base/context.hpp"
#include "md2/md2.hpp"
#include "options/bake.hpp"
#include "resolve/weapon.hpp"

namespace md2tool {

struct Baked {
  std::vector<md2::BakedClip> clips;
  std::size_t total = 0;  // frames over all clips
};

// A player's weapon follows the body's samples with its own frames (holding its last).
Baked follow(const Baked& body, const md2::Model& weapon);

// What one input bakes: the model, and a player's weapon beside it.
struct BakeParts {
  const md2::Model& body;
  const Baked& baked;
  const std::vector<md2::GltfSkin>& skins;
  const std::optional<Weapon>& weapon;
};

// --format gltf or md2: the flipbook at `out` (and the weapon's beside it).
int write_flipbook(const BakeOptions& o, const BakeParts& p, double frame_ms, const std::string& stem,
                   const std::filesystem::path& out, const Context& ctx, std::vector<std::filesystem::path>& outputs);
// --format vat: <prefix>_pos, _nrm, .glb and _vat.json in dir (the weapon's as <prefix>_weapon_*).
int write_vat_parts(const BakeOptions& o, const BakeParts& p, double frame_ms, const std::filesystem::path& dir,
                    const std::string& prefix, const Context& ctx, std::vector<std::filesystem::path>& outputs);

}  // namespace md2tool
