// md2tool bake-frames: in-between frames at a chosen rate, as an OBJ sequence, a glTF flipbook
// (morph targets with STEP weights at the output rate), a new MD2 or vertex animation textures
// (the last three in bake_out.cpp).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "commands.hpp"
#include "inputs/batch.hpp"
#include "inputs/gamefs.hpp"
#include "inputs/inputs.hpp"
#include "inputs/load.hpp"
#include "options/bake.hpp"
#include "options/shared.hpp"
#include "outputs/bake_out.hpp"
#include "outputs/files.hpp"
#include "outputs/obj_out.hpp"
#include "resolve/clips.hpp"
#include "resolve/skin_images.hpp"
#include "resolve/weapon.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

// "33ms", "0.5s", "33" (milliseconds) -> milliseconds; < 0 when not a duration.
double parse_ms(const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (...) {
    return -1;
  }
  const std::string unit = text.substr(used);
  if (unit.empty() || unit == "ms") return v;
  if (unit == "s") return v * 1000.0;
  return -1;
}

constexpr uint32_t kQuake2MaxFrames = 512, kQ2proMaxFrames = 1024;

// The format an -o name asks for, by its extension (as convert's -o): empty when it names none.
std::string format_of(const fs::path& output) {
  const std::string ext = output.extension().string();
  if (ext == ".md2") return "md2";
  if (ext == ".glb" || ext == ".gltf") return "gltf";
  if (ext == ".obj") return "obj";
  return {};
}

// --clip NAME...: the clips kept, in the order named; false after a usage error.
bool keep_named_clips(const std::vector<std::string>& only, const std::string& file, std::vector<md2::Clip>& clips,
                      const Context& ctx) {
  if (only.empty()) return true;
  std::vector<md2::Clip> kept;
  for (const std::string& name : only) {
    bool found = false;
    for (const md2::Clip& c : clips)
      if (c.name == name) kept.push_back(c), found = true;
    if (!found) {
      report_code(ctx.err, file, CliCode::USAGE) << "no clip named " << name << " (clips:";
      for (const md2::Clip& c : clips) ctx.err << ' ' << c.name;
      ctx.err << ")\n";
      return false;
    }
  }
  clips = std::move(kept);
  return true;
}

// A clips file gives each clip its own keyframe time; otherwise --anim-time is every clip's.
Baked bake_clips(const std::vector<md2::Clip>& clips, bool from_file, double anim_ms, double frame_ms) {
  Baked b;
  for (const md2::Clip& c : clips) {
    const double clip_anim_ms = from_file ? 1000.0 / c.fps : anim_ms;
    b.clips.push_back(md2::bake_clip(c, md2::steps_per_interval(clip_anim_ms, frame_ms)));
    b.total += b.clips.back().samples.size();
  }
  return b;
}

bool within_frame_limit(const BakeOptions& o, const std::string& file, std::size_t total, const Context& ctx) {
  const uint32_t limit = o.q2pro ? kQ2proMaxFrames : kQuake2MaxFrames;
  if (total <= limit) return true;
  report_code(ctx.err, file, CliCode::BAKE_TOO_MANY_FRAMES)
      << total << " baked frames are over the "
      << (o.q2pro ? "q2pro limit of 1024" : "original engine's limit of 512 (--q2pro allows 1024)")
      << "; bake fewer clips (--clip) or at a lower rate\n";
  return false;
}

// Where one input's files go. --out-dir: the input's mirrored folder, named after the input.
// -o: its folder; an OBJ sequence is named after its stem, as convert --all-frames -o x.obj is.
struct Destination {
  fs::path dir;
  std::string prefix;  // OBJ: <prefix>_<clip>_NNNN.obj, <prefix>.mtl, <prefix>_skin.png
  fs::path file;       // gltf, md2
};

bool destination(const BakeOptions& o, const Input& input, const Context& ctx, Destination& d) {
  const std::string stem = input.rel.filename().string();
  if (o.output.empty()) {
    const fs::path base = output_base(o.out_dir, input, ctx);
    if (base.empty()) return false;
    d.dir = base.has_parent_path() ? base.parent_path() : fs::path(".");
    d.prefix = stem;
    d.file = d.dir / (stem + "_baked." + (o.format == "md2" ? "md2" : "glb"));
    return true;
  }
  const fs::path out(o.output);
  d.dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  d.prefix = o.format == "vat" ? out.filename().string() : out.stem().string();
  d.file = out;
  if (o.format == "vat") return true;  // write_vat_parts makes the folder once all is encoded
  std::error_code ec;
  fs::create_directories(d.dir, ec);
  if (!ec) return true;
  report_code(ctx.err, d.dir.string(), CliCode::IO_WRITE) << "cannot create folder: " << ec.message() << '\n';
  return false;
}

int write_obj_frames(const BakeOptions& o, const md2::Model& m, const Baked& baked,
                     const std::vector<md2::GltfSkin>& skins, const std::string& prefix, const Destination& d,
                     const Context& ctx, std::vector<fs::path>& outputs) {
  std::vector<std::string> names;
  std::vector<const md2::BakeSample*> samples;
  for (const md2::BakedClip& b : baked.clips)
    for (std::size_t k = 0; k < b.samples.size(); ++k) {
      char n[24];
      std::snprintf(n, sizeof n, "%04zu", k);
      names.push_back(prefix + "_" + b.name + "_" + n + ".obj");
      samples.push_back(&b.samples[k]);
    }
  return write_obj_sequence(
      {d.dir, prefix, o.scale}, m, skins, names, [&](std::size_t i) { return md2::bake_frame(m, *samples[i]); }, ctx,
      &outputs);
}

// Body and weapon as two OBJ sequences, all or nothing: <prefix>_weapon_<clip>_NNNN.obj.
int write_obj_parts(const BakeOptions& o, const BakeParts& p, const Destination& d, const Context& ctx,
                    std::vector<fs::path>& outputs) {
  if (const int s = write_obj_frames(o, p.body, p.baked, p.skins, d.prefix, d, ctx, outputs); s != kExitOk || !p.weapon)
    return s;
  std::vector<fs::path> more;
  const int s = write_obj_frames(o, p.weapon->model(), follow(p.baked, p.weapon->model()), p.weapon->skins,
                                 d.prefix + "_weapon", d, ctx, more);
  if (s != kExitOk) {
    std::error_code ignored;
    for (const fs::path& f : outputs) fs::remove(f, ignored);
    return s;
  }
  outputs.insert(outputs.end(), more.begin(), more.end());
  return kExitOk;
}

void report(const BakeOptions& o, const std::string& file, bool batch, double frame_ms, const Baked& baked,
            const std::vector<fs::path>& outputs, const Context& ctx) {
  if (o.json) {
    nlohmann::ordered_json j;
    j["schema"] = "md2tool.bake/1";
    j["file"] = file;
    j["format"] = o.format;
    j["frame_time_ms"] = frame_ms;
    nlohmann::ordered_json cj = nlohmann::ordered_json::array();
    for (const md2::BakedClip& b : baked.clips)
      cj.push_back({{"name", b.name},
                    {"keyframes", b.keyframes},
                    {"steps", b.steps},
                    {"frames", b.samples.size()},
                    {"loop", b.loop}});
    j["clips"] = cj;
    j["frames"] = baked.total;
    nlohmann::ordered_json outs = nlohmann::ordered_json::array();
    for (const fs::path& p : outputs) outs.push_back(p.string());
    j["outputs"] = outs;
    ctx.out << j.dump(batch ? -1 : 2) << '\n';
  }
  if (ctx.verbosity > 0) {
    for (const md2::BakedClip& b : baked.clips)
      ctx.err << file << ": " << b.name << ": " << b.keyframes << " keyframes -> " << b.samples.size() << " frames ("
              << b.steps << " per interval, " << (b.loop ? "loop" : "once") << ")\n";
    ctx.err << file << ": " << baked.total << " frames, " << outputs.size() << " files written\n";
  }
}

int bake_one(const BakeOptions& o, const Input& input, bool batch, double frame_ms, double anim_ms, Context& ctx) {
  const std::string& file = input.name;
  const Loaded l = load_md2(input, o.strict, ctx);
  report_load(ctx, file, l);
  if (!l.ok()) return kExitBadInput;
  const md2::Model& m = *l.result.model;
  std::vector<md2::Clip> clips;
  if (!resolve_clips(o.clips, static_cast<float>(1000.0 / anim_ms), m, ctx, clips)) return kExitBadInput;
  if (!keep_named_clips(o.only, file, clips, ctx)) return kExitUsage;
  const Baked baked = bake_clips(clips, !is_clip_mode(o.clips), anim_ms, frame_ms);
  if (o.format == "md2" && !within_frame_limit(o, file, baked.total, ctx)) return kExitUsage;
  const SkinArgs skin_args{o.skins, o.game_dir, o.strict, &o.palette};
  std::vector<md2::GltfSkin> skins;
  if (o.format != "md2")
    if (const int s = resolve_skins(skin_args, input, l.result, ctx, skins); s != kExitOk) return s;
  std::optional<Weapon> weapon;
  if (const int s = load_weapon(input, m, o.weapon, o.strict, o.format != "md2" ? &skin_args : nullptr, ctx, weapon);
      s != kExitOk)
    return s;
  Destination d;
  if (!destination(o, input, ctx, d)) return kExitCannotWrite;
  std::vector<fs::path> outputs;
  const BakeParts parts{m, baked, skins, weapon};
  const int s = o.format == "obj" ? write_obj_parts(o, parts, d, ctx, outputs)
                : o.format == "vat"
                    ? write_vat_parts(o, parts, frame_ms, d.dir, d.prefix, ctx, outputs)
                    : write_flipbook(o, parts, frame_ms, input.rel.filename().string(), d.file, ctx, outputs);
  if (s != kExitOk) return s;
  report(o, file, batch, frame_ms, baked, outputs, ctx);
  return kExitOk;
}

// --format vat's -o is a prefix: it must name files (not a folder), and not end like one of them.
bool vat_prefix_ok(const std::string& output, const Context& ctx) {
  const fs::path out(output);
  const std::string name = out.filename().string(), ext = out.extension().string();
  if (name.empty() || name == "." || name == ".." || ext == ".exr" || ext == ".png" || ext == ".json") {
    report_code(ctx.err, "md2tool", CliCode::USAGE)
        << "-o " << output << ": with --format vat, -o is a prefix such as out/model (for out/model_pos.exr, "
        << "out/model_nrm.png, out/model.glb, out/model_vat.json), not a folder nor one of those files\n";
    return false;
  }
  return true;
}

// -o names its format by its extension; --format may say the same, never something else.
bool check_output(const BakeOptions& o, const Context& ctx) {
  if (o.output.empty()) return true;
  const std::string implied = format_of(o.output);
  if (o.format == "vat" && implied.empty()) return vat_prefix_ok(o.output, ctx);  // out/model -> out/model_pos.exr, ...
  if (implied.empty()) {
    report_code(ctx.err, "md2tool", CliCode::USAGE)
        << "-o " << o.output
        << ": the output must end in .md2, .glb, .gltf or .obj (an OBJ sequence), or be a prefix with --format vat\n";
    return false;
  }
  if (implied == o.format) return true;
  report_code(ctx.err, "md2tool", CliCode::USAGE)
      << "--format " << o.format << " conflicts with -o " << o.output << ": its extension means --format " << implied
      << "; drop --format or change the extension\n";
  return false;
}

}  // namespace

CLI::App* register_bake(CLI::App& app, BakeOptions& o) {
  CLI::App* c = app.add_subcommand(
      "bake-frames",
      "Bake in-between frames at a chosen rate: OBJ sequence, glTF flipbook, MD2 or vertex animation textures");
  c->add_option("files", o.files, "MD2 files, folders, PAK archives, or ARCHIVE.pak:ENTRY")->required();
  CLI::Option* format =
      c->add_option("--format", o.format,
                    "obj (one file per frame + .mtl + PNG), gltf (flipbook), md2, vat (vertex animation "
                    "textures + static .glb + JSON); default: -o's extension, else obj")
          ->check(CLI::IsMember({"obj", "gltf", "md2", "vat"}))
          ->capture_default_str();
  CLI::Option* output =
      c->add_option("-o,--output", o.output,
                    "One input's output; its extension picks the format: .md2, .glb/.gltf (flipbook), "
                    ".obj (the sequence as NAME_<clip>_NNNN.obj + NAME.mtl beside it); with --format vat "
                    "a prefix: NAME_pos.exr, NAME_nrm.png, NAME.glb, NAME_vat.json");
  c->add_option("--out-dir", o.out_dir,
                "Output folder (created if missing); folder and PAK inputs keep their structure below it")
      ->capture_default_str()
      ->excludes(output);
  // Runs once parsing is done: only then is it known whether --format was given at all.
  c->callback([&o, format, c] {
    const std::string implied = format_of(o.output);
    if (format->count() == 0 && !implied.empty()) o.format = implied;
    o.vat_flags_given = c->count("--vat-mode") + c->count("--vat-format") + c->count("--vat-max-width") > 0;
  });
  auto* rate = c->add_option("--rate", o.rate, "Output frames per second (default 30)")->check(CLI::Range(0.1, 1000.0));
  c->add_option("--frame-time", o.frame_time, "Output frame time, e.g. 33ms or 0.033s")->excludes(rate);
  c->add_option("--anim-time", o.anim_time, "Time between keyframes (a clips file's fps gives each clip's)")
      ->capture_default_str();
  c->add_option("--clips", o.clips, "auto, stem, q2player, none, or a clips file (as for convert)")
      ->capture_default_str();
  c->add_option("--clip", o.only, "Bake only this clip (repeatable)");
  c->add_flag("--q2pro", o.q2pro, "md2: allow q2pro's 1024 frames instead of the original 512");
  c->add_flag("--json", o.json,
              "Print a JSON report per input (frames per clip, files written); a batch ends with a summary object");
  c->add_flag("--strict", o.strict, "Treat warnings as errors");
  add_batch_flags(c, o.batch, false);
  c->add_option("--scale", o.scale, "Metres per Quake unit for obj, gltf and vat (default 1/32)")
      ->check(CLI::Range(1e-6f, 1e6f));
  c->add_option("--game-dir", o.game_dir, "A baseq2-style folder that skin names are relative to")
      ->check(CLI::ExistingDirectory);
  c->add_option("--skin", o.skins, "Skin image to use instead of the model's (repeatable)")->check(CLI::ExistingFile);
  c->add_option("--palette", o.palette, "Palette for PCX skins that carry none (as for convert)")
      ->check(CLI::ExistingFile);
  add_weapon_flags(c, o.weapon);
  c->add_option("--vat-mode", o.vat_mode, "vat: absolute positions, or offset from the base mesh (the first frame)")
      ->check(CLI::IsMember({"absolute", "offset"}))
      ->capture_default_str();
  c->add_option("--vat-format", o.vat_format,
                "vat: the positions as exr (RGBA half), png16 or png8 (remapped into the JSON's bounds); normals are "
                "always 8-bit PNG")
      ->check(CLI::IsMember({"exr", "png16", "png8"}))
      ->capture_default_str();
  c->add_option("--vat-max-width", o.vat_max_width,
                "vat: most texels a row; a frame of more vertices wraps onto several rows")
      ->check(CLI::Range(1u, 16384u))
      ->capture_default_str();
  return c;
}

int run_bake(const BakeOptions& o, Context& ctx) {
  if (!check_output(o, ctx)) return kExitUsage;
  if (o.vat_flags_given && o.format != "vat") {
    report_code(ctx.err, "md2tool", CliCode::USAGE)
        << "--vat-mode, --vat-format and --vat-max-width are for --format vat (the format here is " << o.format
        << ")\n";
    return kExitUsage;
  }
  double frame_ms = 1000.0 / 30.0;
  if (o.rate > 0) frame_ms = 1000.0 / o.rate;
  if (!o.frame_time.empty()) {
    frame_ms = parse_ms(o.frame_time);
    if (!(frame_ms > 0.0) || frame_ms > 60000.0) {
      report_code(ctx.err, "md2tool", CliCode::USAGE)
          << "--frame-time " << o.frame_time << ": expected a duration such as 33ms or 0.033s\n";
      return kExitUsage;
    }
  }
  const double anim_ms = parse_ms(o.anim_time);
  if (!(anim_ms > 0.0) || anim_ms > 60000.0) {
    report_code(ctx.err, "md2tool", CliCode::USAGE)
        << "--anim-time " << o.anim_time << ": expected a duration such as 100ms or 0.5s\n";
    return kExitUsage;
  }
  if (!is_clip_mode(o.clips) && !fs::is_regular_file(o.clips)) {
    report_code(ctx.err, "md2tool", CliCode::USAGE)
        << "--clips " << o.clips << ": not a clip mode (auto, stem, q2player, none) nor a file\n";
    return kExitUsage;
  }
  const InputList inputs = collect_inputs(o.files, o.batch, o.strict, ctx);
  if (!one_output(o.output, inputs.inputs.size(), ctx)) return kExitUsage;
  BatchOptions b = o.batch;
  b.json = o.json;
  return run_batch(inputs, b, {.writes = true}, ctx, [&](const Input& in, Context& job) {
    return bake_one(o, in, inputs.batch, frame_ms, anim_ms, job);
  });
}

}  // namespace md2tool
