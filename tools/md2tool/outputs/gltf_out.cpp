#include "gltf_out.hpp"

#include <algorithm>
#include <cstdio>
#include <ostream>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "files.hpp"
#include "inputs/inputs.hpp"
#include "inputs/player.hpp"
#include "options/convert.hpp"
#include "resolve/weapon.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

md2::GltfOptions gltf_options(const ConvertOptions& o, const Input& input) {
  md2::GltfOptions g;
  g.scale = o.scale;
  g.base_frame = o.base_frame;
  g.uv = o.uv == "engine" ? md2::UvMode::engine : md2::UvMode::skin;
  g.interpolation = o.interpolation == "step" ? md2::Interpolation::step : md2::Interpolation::linear;
  g.weights = o.weights == "dense" ? md2::WeightsLayout::dense : md2::WeightsLayout::sparse;
  g.quantize = o.quantize;
  g.target_normals = o.target_normals == "keep";
  g.compression = o.compress == "meshopt" ? md2::GltfCompression::meshopt
                  : o.compress == "draco" ? md2::GltfCompression::draco
                                          : md2::GltfCompression::none;
  g.name = input.player ? input.player->name : input.rel.filename().string();  // players/male: "male"
  g.generator = std::string("md2tool ") + MD2TOOL_VERSION;
  return g;
}

void report_gltf(const ConvertOptions& o, const std::string& file, const fs::path& out_path, const md2::GltfOutput& out,
                 const std::vector<OutFile>& files, const Context& ctx) {
  const md2::GltfStats& s = out.stats;
  uint64_t bytes = 0;
  for (const OutFile& f : files)
    for (const auto& piece : f.pieces) bytes += piece.size();
  ctx.err << file << " -> " << out_path.string() << ": vertices " << s.vertices_in << " in, " << s.vertices_out
          << " out; " << s.triangles << " triangles; " << s.targets << " morph targets";
  if (s.zero_targets_dropped) ctx.err << " (" << s.zero_targets_dropped << " frames equal to the base)";
  ctx.err << "; " << s.clips << " clips; " << s.skins << " skins; weights " << s.weights_bytes << " bytes; " << bytes
          << " bytes written\n";
  if (!o.quantize && o.compress == "none") return;
  char line[256];
  std::snprintf(line, sizeof line,
                "%s: max position error %.4g Quake units (%.1f%% of the MD2's half step, %llu axis values over it)",
                file.c_str(), s.max_error, 100.0 * s.max_error_ratio, static_cast<unsigned long long>(s.over_budget));
  ctx.err << line;
  if (s.normal_components_clamped) ctx.err << "; " << s.normal_components_clamped << " normal-delta components clamped";
  if (s.float_texcoords) ctx.err << "; texcoords kept float (some outside [0, 1])";
  if (s.uncompressed_bytes) ctx.err << "; buffer data " << s.uncompressed_bytes << " bytes before compression";
  ctx.err << '\n';
}

// One frame alone (--frame N): a static mesh, as Draco needs.
md2::Model single_frame(const md2::Model& m, uint32_t frame) {
  md2::Model one = m;
  one.frames = {m.frames[frame]};
  return one;
}

// About the PNG bytes of a model's skins, for the buffer's one reserve: RGBA at the header's
// size, which the palette PNGs of most skins are a fraction of; 8 MiB at most (more is still
// right, one reallocation slower).
std::size_t skin_bytes(const md2::Model& m) {
  const std::size_t w = static_cast<std::size_t>(std::max(m.skinwidth, 1)),
                    h = static_cast<std::size_t>(std::max(m.skinheight, 1));
  return std::min<std::size_t>(std::max<std::size_t>(m.skins.size(), 1) * (4 * w * h + h + 4096), 8u << 20);
}

}  // namespace

int convert_gltf(const ConvertOptions& o, const Input& input, const md2::Model& m, std::vector<md2::Clip> clips,
                 const std::vector<md2::GltfSkin>& skins, const std::optional<Weapon>& weapon, const fs::path& out_path,
                 Context& ctx, SkinsAside* aside) {
  md2::GltfOptions g = gltf_options(o, input);
  g.threads = ctx.threads;
  name_gltf_files(out_path, skins.size() + (weapon ? weapon->skins.size() : 0), g);
  md2::Model body_one, weapon_one;
  const md2::Model* body = &m;
  const md2::Model* arm = weapon ? &weapon->model() : nullptr;
  if (o.frame >= 0) {
    const auto frame = static_cast<uint32_t>(o.frame);
    body_one = single_frame(m, frame);
    body = &body_one;
    if (arm) weapon_one = single_frame(*arm, weapon_frame(*arm, frame)), arm = &weapon_one;
    clips.clear();
    g.base_frame = 0;
  }
  std::vector<md2::GltfMesh> meshes = {{body, {}, skins, g.name, {}, {}}};
  if (arm) meshes.push_back({arm, {}, weapon->skins, "weapon", {}, {}});
  if (aside) meshes[0].skins_later = [aside] { return aside->get(); }, meshes[0].skin_bytes = skin_bytes(m);
  const md2::GltfOutput out = md2::write_gltf_meshes(meshes, clips, g);
  if (aside) {  // the writer has asked for the skins already; a failed one fails the convert
    aside->get();
    if (aside->status != kExitOk) return aside->status;
  }
  if (out.stats.draco_skipped) {
    report_code(ctx.err, input.name, CliCode::GLTF_DRACO_SKIPPED)
        << "KHR_draco_mesh_compression cannot hold morph targets, so the " << out.stats.targets
        << " targets were written without it; use --frame N for a static Draco mesh, or "
        << "--compress meshopt for the animation\n";
    if (ctx.stats) ++ctx.stats->warnings;
  }
  std::vector<md2::GltfSkin> all = aside ? aside->skins : skins;
  if (weapon) all.insert(all.end(), weapon->skins.begin(), weapon->skins.end());
  const std::vector<OutFile> files = gltf_files(out_path, g, out, all);
  OutputSet set(ctx);
  for (const OutFile& f : files)
    if (!set.put(f.path, f.pieces)) return kExitCannotWrite;
  if (ctx.verbosity > 0) report_gltf(o, input.name, out_path, out, files, ctx);
  return kExitOk;
}

}  // namespace md2tool
