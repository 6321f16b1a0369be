// md2tool convert: MD2 -> animated glTF 2.0 (.glb, or .gltf + .bin + PNG skins).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <ostream>
#include <span>

#include <CLI/CLI.hpp>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "commands.hpp"
#include "import/import.hpp"
#include "import/import_in.hpp"
#include "inputs/batch.hpp"
#include "inputs/inputs.hpp"
#include "inputs/load.hpp"
#include "inputs/player.hpp"
#include "options/convert.hpp"
#include "outputs/files.hpp"
#include "outputs/gltf_out.hpp"
#include "outputs/obj_out.hpp"
#include "resolve/clips.hpp"
#include "resolve/skin_images.hpp"
#include "resolve/weapon.hpp"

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

bool skins_aside(const ConvertOptions& o, const Input& input, const md2::Model& m, const fs::path& out_path,
                 const Context& ctx) {
  const bool quantised = o.quantize || o.compress == "meshopt";
  return ctx.threads > 1 && quantised && o.frame < 0 && m.frames.size() > 1 && out_path.extension() == ".glb" &&
         !wants_weapon(input, o.weapon);
}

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
