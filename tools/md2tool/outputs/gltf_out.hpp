// An MD2 (and a player's weapon) with its clips and skins to a .glb or .gltf, as convert writes
// it; the catalog writes its models through it too.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "inputs/inputs.hpp"
#include "md2/md2.hpp"
#include "options/convert.hpp"
#include "resolve/weapon.hpp"

namespace md2tool {

struct Weapon;

// The skins of a .glb convert with threads to spare (a job of a batch with fewer inputs than
// -j threads: Context::threads > 1) and no weapon to load (a player folder may have none),
// resolved by the glTF writer on one of its helper threads while the streams are encoded
// (GltfMesh::skins_later; a tenth to a fifth of a convert is the skins' decode and PNG
// encode). Nothing else prints until the writer has them, so the messages keep their order;
// a skin that fails still fails the convert, before any write.
// Only for quantised animations, whose encoding the writer shares with helpers: float output
// has none, and a thread of the skins' own measured slower than none there (its start, and its
// fresh malloc arena's page faults).
struct SkinsAside {
  std::function<int(std::vector<md2::GltfSkin>&)> resolve;
  std::vector<md2::GltfSkin> skins;
  int status = kExitOk;
  bool resolved = false;
  // The skins, resolved on the first call (none when they failed: the convert returns
  // `status` unwritten).
  std::span<const md2::GltfSkin> get() {
    if (!resolved) status = resolve(skins), resolved = true;
    return status == kExitOk ? std::span<const md2::GltfSkin>(skins) : std::span<const md2::GltfSkin>();
  }
};

// The model at `out_path`; an exit code.
// `aside`: the model's skins still to be resolved, in place of `skins`: the writer resolves them
// on a helper thread beside the encoding, or when it writes the materials.
int convert_gltf(const ConvertOptions& o, const Input& input, const md2::Model& m, std::vector<md2::Clip> clips,
                 const std::vector<md2::GltfSkin>& skins, const std::optional<Weapon>& weapon,
                 const std::filesystem::path& out_path, Context& ctx, SkinsAside* aside = nullptr);

}  // namespace md2tool
