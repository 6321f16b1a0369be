// md2tool convert: MD2 -> animated glTF 2.0 (.glb, or .gltf + .bin + PNG skins).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <ostream>
#include <span>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "commands.hpp"
#include "import_in.hpp"
#include "io.hpp"
#include "obj_out.hpp"
#include "parts.hpp"
#include "player.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

int convert_obj(const ConvertOptions& o, const md2::Model& m, uint32_t frame, const std::vector<md2::GltfSkin>& skins,
                const std::string& file, const fs::path& out_path, Context& ctx) {
  // OBJ holds one frame: --frame N, or with --all-frames every keyframe as <stem>_NNNN.obj.
  const fs::path dir = out_path.has_parent_path() ? out_path.parent_path() : fs::path(".");
  const std::string stem = out_path.stem().string();
  std::vector<std::string> names;
  std::vector<uint32_t> frames;
  if (o.all_frames) {
    for (uint32_t f = 0; f < m.frames.size(); ++f) {
      char n[24];
      std::snprintf(n, sizeof n, "_%04u.obj", f);
      names.push_back(stem + n);
      frames.push_back(f);
    }
  } else {
    names.push_back(out_path.filename().string());
    frames.push_back(frame);
  }
  const int s = write_obj_sequence(
      {dir, stem, o.scale}, m, skins, names, [&](std::size_t i) { return md2::decode_frame(m.frames[frames[i]]); },
      ctx);
  if (s == kExitOk && ctx.verbosity > 0)
    ctx.err << file << " -> " << names.size() << " OBJ files in " << dir.string() << '\n';
  return s;
}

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

}  // namespace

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

namespace {

bool skins_aside(const ConvertOptions& o, const Input& input, const md2::Model& m, const fs::path& out_path,
                 const Context& ctx) {
  const bool quantised = o.quantize || o.compress == "meshopt";
  return ctx.threads > 1 && quantised && o.frame < 0 && m.frames.size() > 1 && out_path.extension() == ".glb" &&
         !wants_weapon(input, o.weapon);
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

namespace {

bool check_frames(const ConvertOptions& o, const md2::Model& m, const std::string& file, const Context& ctx) {
  if (o.base_frame >= m.frames.size()) {
    report_code(ctx.err, file, CliCode::USAGE)
        << "--base-frame " << o.base_frame << " is past the last frame (" << m.frames.size() - 1 << ")\n";
    return false;
  }
  if (o.frame >= 0 && static_cast<uint64_t>(o.frame) >= m.frames.size()) {
    report_code(ctx.err, file, CliCode::USAGE)
        << "--frame " << o.frame << " is past the last frame (" << m.frames.size() - 1 << ")\n";
    return false;
  }
  return true;
}

// Converts one input (a model, or a player's body with its weapon); returns its exit status.
int convert_one(const ConvertOptions& o, const Input& input, const fs::path& out_path, Context& ctx) {
  const Loaded l = load_md2(input, o.strict, ctx);
  report_load(ctx, input.name, l);
  if (!l.ok()) return kExitBadInput;
  const md2::Model& m = *l.result.model;
  if (!check_frames(o, m, input.name, ctx)) return kExitUsage;
  std::vector<md2::Clip> clips;
  if (!resolve_clips(o.clips, o.fps, m, ctx, clips)) return kExitBadInput;
  const SkinArgs skin_args{o.skins, o.game_dir, o.strict, &o.palette};
  if (skins_aside(o, input, m, out_path, ctx)) {
    SkinsAside aside;
    aside.resolve = [&](std::vector<md2::GltfSkin>& out) {
      return resolve_skins(skin_args, input, l.result, ctx, out);
    };
    return convert_gltf(o, input, m, std::move(clips), {}, std::nullopt, out_path, ctx, &aside);
  }
  std::vector<md2::GltfSkin> skins;
  if (const int s = resolve_skins(skin_args, input, l.result, ctx, skins); s != kExitOk) return s;
  if (out_path.extension() == ".obj")
    return convert_obj(o, m, o.frame < 0 ? 0 : static_cast<uint32_t>(o.frame), skins, input.name, out_path, ctx);
  std::optional<Weapon> weapon;
  if (const int s = load_weapon(input, m, o.weapon, o.strict, &skin_args, ctx, weapon); s != kExitOk) return s;
  return convert_gltf(o, input, m, std::move(clips), skins, weapon, out_path, ctx);
}

void add_reverse_flags(CLI::App* c, ConvertOptions& o) {
  c->add_option("--sample", o.sample, "glTF input: sample each animation at --fps, or at its own keyframe times (keys)")
      ->check(CLI::IsMember({"fps", "keys"}))
      ->capture_default_str();
  c->add_option("--mesh", o.mesh,
                "glTF input: only the meshes (or nodes) of this name; default: every mesh of the scene");
  c->add_flag("--merge-animations{stem}", o.merge_animations,
              "glTF input: play animations that share a name stem (Armature|walk, Face|walk; walk, walk.001) as one "
              "clip; =all: every animation as one clip")
      ->check(CLI::IsMember({"none", "stem", "all"}));
  c->add_option("--skin-format", o.skin_format,
                "MD2 output: the skin file, pcx (in the palette; default) or png/tga (for source ports that load them)")
      ->check(CLI::IsMember({"pcx", "png", "tga"}));
  c->add_option("--skin-size", o.skin_size, "MD2 output: resample the skin to WxH (default: the texture's size)");
  c->add_option("--skin-path", o.skin_path,
                "MD2 output: the skin name stored in the MD2 (default: the output's path from its models/ or players/ "
                "folder, <stem>.pcx); the file is written beside the .md2");
  c->add_flag("--dither", o.dither, "MD2 output: Floyd-Steinberg dithering into the palette (PCX skins)");
  c->add_flag("--no-fit", o.no_fit,
              "MD2 output: refuse what the engines cannot load instead of fitting the skin and mesh to them");
  c->add_option("--engines", o.engines, "MD2 output: the engines to fit to and judge by (default: all three)")
      ->delimiter(',')
      ->check(CLI::IsMember({"quake2", "yamagi", "q2pro"}));
  c->add_option("--max-triangles", o.max_triangles, "MD2 output: simplify to at most N triangles")
      ->check(CLI::Range(1u, 1u << 20));
  c->add_option("--max-vertices", o.max_vertices, "MD2 output: simplify to at most N vertices")
      ->check(CLI::Range(3u, 1u << 20));
}

// How the glTF's streams are encoded: the weights' layout, quantisation, compression, normals.
void add_encoding_flags(CLI::App* c, ConvertOptions& o) {
  c->add_option("--weights", o.weights, "Animation weights layout: sparse (small) or dense")
      ->check(CLI::IsMember({"sparse", "dense"}))
      ->capture_default_str();
  c->add_flag(
      "--quantize", o.quantize,
      "KHR_mesh_quantization: int16 positions and deltas, int8 normals, uint16 texcoords (about half the size)");
  c->add_option(
       "--compress", o.compress,
       "meshopt: EXT_meshopt_compression on quantised data (implies --quantize; smallest animated output); "
       "draco: KHR_draco_mesh_compression of a static mesh (glTF only; not applied when morph targets are present)")
      ->check(CLI::IsMember({"none", "meshopt", "draco"}))
      ->capture_default_str();
  c->add_option("--target-normals", o.target_normals,
                "keep: each frame's normals animate too; drop: morph targets hold positions only, lit with the base "
                "frame's normals (about 40% smaller with meshopt)")
      ->check(CLI::IsMember({"keep", "drop"}))
      ->capture_default_str();
}

// An input that goes the reverse way: its output is an .md2.
bool reverse(const Input& in) { return !in.pak && is_import_input(in.file); }

// -o X.md2 of several glTF/OBJ inputs: one MD2, the first input with the others joined to it.
void join_inputs(InputList& list) {
  if (list.inputs.size() < 2) return;
  Input first = std::move(list.inputs.front());
  first.joined.assign(std::make_move_iterator(list.inputs.begin() + 1), std::make_move_iterator(list.inputs.end()));
  list.inputs.assign(1, std::move(first));
}

}  // namespace

CLI::App* register_convert(CLI::App& app, ConvertOptions& o) {
  CLI::App* c = app.add_subcommand("convert",
                                   "Convert MD2 files to animated glTF 2.0 (morph targets, one animation per clip, PNG "
                                   "skins), or glTF/OBJ back to MD2");
  c->add_option("files", o.files,
                "MD2 files, folders, PAK archives, or ARCHIVE.pak:ENTRY; .glb/.gltf/.obj files convert to MD2")
      ->required();
  c->add_option("-o,--output", o.output,
                "Output file for one input: .glb, .gltf or .obj; .md2 for a glTF/OBJ input (default: <stem>.glb, or "
                "<stem>.md2, here)");
  c->add_option("--out-dir", o.out_dir,
                "Output folder (created if missing); folder and PAK inputs keep their structure below it");
  c->add_option("--format", o.format, "Container when no -o names one")
      ->check(CLI::IsMember({"glb", "gltf", "obj"}))
      ->capture_default_str();
  c->add_option("--clips", o.clips,
                "auto (q2player for 198 frames, else stem), stem, q2player, none, or a clips file of "
                "`name first last [fps] [loop|once]` lines")
      ->capture_default_str();
  c->add_option("--fps", o.fps, "Keyframe rate of the clips (Quake 2 plays 10)")
      ->check(CLI::Range(0.1f, 1000.0f))
      ->capture_default_str();
  c->add_option("--interpolation", o.interpolation, "Weights sampler: linear (the engine's lerp) or step")
      ->check(CLI::IsMember({"linear", "step"}))
      ->capture_default_str();
  c->add_option("--base-frame", o.base_frame, "Frame used as the base mesh")->capture_default_str();
  c->add_option("--uv", o.uv, "Texture coordinates: skin (st / size) or engine ((st + 0.5) / size)")
      ->check(CLI::IsMember({"skin", "engine"}))
      ->capture_default_str();
  c->add_option("--scale", o.scale, "Metres per Quake unit (default 1/32: a 56-unit player is 1.75 m)")
      ->check(CLI::Range(1e-6f, 1e6f));
  c->add_option("--game-dir", o.game_dir, "A baseq2-style folder that skin names are relative to")
      ->check(CLI::ExistingDirectory);
  c->add_option("--skin", o.skins, "Skin image to use instead of the model's (repeatable; the first is the default)")
      ->check(CLI::ExistingFile);
  c->add_option("--palette", o.palette,
                "Palette for PCX skins that carry none: a colormap.pcx or 768 raw bytes (.pal, .lmp); default: the "
                "game folder's pics/colormap.pcx, else the built-in Quake 2 palette")
      ->check(CLI::ExistingFile);
  add_weapon_flags(c, o.weapon);
  add_encoding_flags(c, o);
  c->add_flag("--strict", o.strict, "Treat warnings as errors");
  c->add_option("--frame", o.frame, "One frame only: OBJ's frame (default 0); for glTF a static mesh without animation")
      ->check(CLI::Range(int64_t{0}, int64_t{UINT32_MAX}));
  c->add_flag("--all-frames", o.all_frames, "OBJ: write every keyframe as <stem>_NNNN.obj (unbaked; see bake-frames)");
  add_reverse_flags(c, o);
  add_batch_flags(c, o.batch, true);
  return c;
}

int run_convert(const ConvertOptions& o, Context& ctx) {
  if (!o.output.empty() && !o.out_dir.empty()) {
    report_code(ctx.err, "md2tool", CliCode::USAGE) << "-o and --out-dir cannot be used together\n";
    return kExitUsage;
  }
  if (!o.output.empty()) {
    const std::string ext = fs::path(o.output).extension().string();
    if (ext != ".glb" && ext != ".gltf" && ext != ".obj" && ext != ".md2") {
      report_code(ctx.err, "md2tool", CliCode::USAGE)
          << "-o " << o.output << ": the output must end in .glb, .gltf, .obj or .md2\n";
      return kExitUsage;
    }
  }
  if (!is_clip_mode(o.clips) && !fs::is_regular_file(o.clips)) {
    report_code(ctx.err, "md2tool", CliCode::USAGE) << "--clips " << o.clips << ": not a clip mode ("
                                                    << "auto, stem, q2player, none) nor a file\n";
    return kExitUsage;
  }
  if (!valid_skin_size(o.skin_size)) {
    report_code(ctx.err, "md2tool", CliCode::USAGE)
        << "--skin-size " << o.skin_size << ": expected WxH, each 1.." << md2::kMaxImageSize << '\n';
    return kExitUsage;
  }
  const std::string skin_file = fs::path(o.skin_path).filename().string();
  if (!o.skin_path.empty() &&
      (!md2::unsafe_path_reason(o.skin_path).empty() || skin_file.empty() || skin_file == "." || skin_file == "..")) {
    report_code(ctx.err, "md2tool", CliCode::USAGE)
        << "--skin-path " << o.skin_path << ": not a relative file name below the game folder\n";
    return kExitUsage;
  }
  InputList inputs = collect_inputs(o.files, o.batch, o.strict, ctx);
  const bool to_md2 = fs::path(o.output).extension() == ".md2";
  for (const Input& in : inputs.inputs)
    if (!o.output.empty() && reverse(in) != to_md2) {
      report_code(ctx.err, "md2tool", CliCode::USAGE)
          << "-o " << o.output << ": " << in.name
          << (to_md2 ? " is not a glTF or OBJ file (an .md2 output needs one)\n"
                     : " is a glTF or OBJ input: its output is an .md2\n");
      return kExitUsage;
    }
  if (to_md2) join_inputs(inputs);
  if (!one_output(o.output, inputs.inputs.size(), ctx)) return kExitUsage;
  if (!o.skin_path.empty() && inputs.inputs.size() > 1) {
    report_code(ctx.err, "md2tool", CliCode::USAGE) << "--skin-path names one skin file: it takes one input\n";
    return kExitUsage;
  }
  return run_batch(inputs, o.batch, {.writes = true, .generic_json = true}, ctx, [&](const Input& in, Context& job) {
    if (!o.output.empty())
      return reverse(in) ? convert_to_md2(o, in, o.output, job) : convert_one(o, in, o.output, job);
    const fs::path base = output_base(o.out_dir, in, job);
    if (base.empty()) return static_cast<int>(kExitCannotWrite);
    if (reverse(in)) return convert_to_md2(o, in, fs::path(base) += ".md2", job);
    return convert_one(o, in, fs::path(base) += "." + o.format, job);
  });
}

}  // namespace md2tool
