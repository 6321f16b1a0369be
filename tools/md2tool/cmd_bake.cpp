// md2tool bake-frames: in-between frames at a chosen rate, as an OBJ sequence, a glTF flipbook
// (morph targets with STEP weights at the output rate) or a new MD2.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "commands.hpp"
#include "io.hpp"
#include "obj_out.hpp"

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

std::string frame_name(const std::string& clip, std::size_t k) {
  char digits[24];
  std::snprintf(digits, sizeof digits, "%03zu", k);
  const std::string d = digits;
  // MD2 frame names hold 16 characters; the stem (the clip name) is what clips regroup by.
  return clip.substr(0, md2::kFrameNameSize - d.size()) + d;
}

int bake_one(const BakeOptions& o, const Input& input, bool batch, double frame_ms, double anim_ms, Context& ctx) {
  const std::string& file = input.name;
  const Loaded l = load_md2(input, o.strict, ctx);
  report_load(ctx, file, l);
  if (!l.ok()) return kExitBadInput;
  const md2::Model& m = *l.result.model;
  const bool from_file = !is_clip_mode(o.clips);
  std::vector<md2::Clip> clips;
  if (!resolve_clips(o.clips, static_cast<float>(1000.0 / anim_ms), m, ctx, clips)) return kExitBadInput;
  if (!o.only.empty()) {
    std::vector<md2::Clip> kept;
    for (const std::string& name : o.only) {
      bool found = false;
      for (const md2::Clip& c : clips)
        if (c.name == name) kept.push_back(c), found = true;
      if (!found) {
        ctx.err << file << ": error[USAGE]: no clip named " << name << " (clips:";
        for (const md2::Clip& c : clips) ctx.err << ' ' << c.name;
        ctx.err << ")\n";
        return kExitUsage;
      }
    }
    clips = std::move(kept);
  }
  std::vector<md2::BakedClip> baked;
  std::size_t total = 0;
  for (const md2::Clip& c : clips) {
    const double clip_anim_ms = from_file ? 1000.0 / c.fps : anim_ms;
    baked.push_back(md2::bake_clip(c, md2::steps_per_interval(clip_anim_ms, frame_ms)));
    total += baked.back().samples.size();
  }
  // Outputs go to --out-dir / the input's mirrored path (or -o).
  const fs::path base = o.output.empty() ? output_base(o.out_dir, input, ctx) : fs::path(o.output);
  if (base.empty()) return kExitCannotWrite;
  const fs::path out_dir = base.has_parent_path() ? base.parent_path() : fs::path(".");
  const std::string stem = input.rel.filename().string();
  std::vector<fs::path> outputs;

  if (o.format == "md2") {
    const uint32_t limit = o.q2pro ? kQ2proMaxFrames : kQuake2MaxFrames;
    if (total > limit) {
      ctx.err << file << ": error[BAKE_TOO_MANY_FRAMES]: " << total << " baked frames are over the "
              << (o.q2pro ? "q2pro limit of 1024" : "original engine's limit of 512 (--q2pro allows 1024)")
              << "; bake fewer clips (--clip) or at a lower rate\n";
      return kExitUsage;
    }
  }
  std::vector<md2::GltfSkin> skins;
  if (o.format != "md2" && !resolve_skins({o.skins, o.game_dir, o.strict}, input, l.result, ctx, skins)) return kExitBadInput;

  if (o.format == "obj") {
    std::vector<std::string> names;
    std::vector<const md2::BakeSample*> samples;
    for (const md2::BakedClip& b : baked)
      for (std::size_t k = 0; k < b.samples.size(); ++k) {
        char n[24];
        std::snprintf(n, sizeof n, "%04zu", k);
        names.push_back(stem + "_" + b.name + "_" + n + ".obj");
        samples.push_back(&b.samples[k]);
      }
    const int s = write_obj_sequence({out_dir, stem, o.scale}, m, skins, names,
                                     [&](std::size_t i) { return md2::bake_frame(m, *samples[i]); }, ctx, &outputs);
    if (s != kExitOk) return s;
  } else {
    std::vector<md2::FloatFrame> frames;
    std::vector<md2::Clip> flip;
    frames.reserve(total);
    for (const md2::BakedClip& b : baked) {
      md2::Clip c;
      c.name = b.name;
      c.first = static_cast<uint32_t>(frames.size());
      for (std::size_t k = 0; k < b.samples.size(); ++k) {
        frames.push_back(md2::bake_frame(m, b.samples[k]));
        frames.back().name = frame_name(b.name, k);
      }
      c.last = static_cast<uint32_t>(frames.size() - 1);
      c.fps = static_cast<float>(1000.0 / frame_ms);
      c.loop = b.loop;
      flip.push_back(c);
    }
    fs::path out = o.output.empty() ? out_dir / (stem + "_baked." + (o.format == "md2" ? "md2" : "glb")) : fs::path(o.output);
    std::error_code ec;
    if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
    OutputSet set(ctx);
    if (o.format == "md2") {
      md2::Model baked_model = m;  // skins, st, triangles and glcmds kept
      baked_model.frames.clear();
      for (const md2::FloatFrame& f : frames) baked_model.frames.push_back(md2::quantize_frame(f.name, f.positions, f.normals));
      if (!set.put(out, md2::encode(baked_model))) return kExitCannotWrite;
    } else {
      md2::GltfOptions go;
      go.scale = o.scale;
      go.interpolation = md2::Interpolation::step;  // a flipbook: every frame is real geometry
      go.name = stem;
      go.generator = std::string("md2tool ") + MD2TOOL_VERSION;
      name_gltf_files(out, skins.size(), go);
      const md2::GltfOutput g = md2::write_gltf_frames(m, frames, flip, skins, go);
      for (const OutFile& f : gltf_files(out, go, g, skins))
        if (!set.put(f.path, f.pieces)) return kExitCannotWrite;
    }
    outputs = set.written();
  }

  if (o.json) {
    nlohmann::ordered_json j;
    j["schema"] = "md2tool.bake/1";
    j["file"] = file;
    j["format"] = o.format;
    j["frame_time_ms"] = frame_ms;
    nlohmann::ordered_json cj = nlohmann::ordered_json::array();
    for (const md2::BakedClip& b : baked)
      cj.push_back({{"name", b.name}, {"keyframes", b.keyframes}, {"steps", b.steps}, {"frames", b.samples.size()},
                    {"loop", b.loop}});
    j["clips"] = cj;
    j["frames"] = total;
    nlohmann::ordered_json outs = nlohmann::ordered_json::array();
    for (const fs::path& p : outputs) outs.push_back(p.string());
    j["outputs"] = outs;
    ctx.out << j.dump(batch ? -1 : 2) << '\n';
  }
  if (ctx.verbosity > 0) {
    for (const md2::BakedClip& b : baked)
      ctx.err << file << ": " << b.name << ": " << b.keyframes << " keyframes -> " << b.samples.size() << " frames ("
              << b.steps << " per interval, " << (b.loop ? "loop" : "once") << ")\n";
    ctx.err << file << ": " << total << " frames, " << outputs.size() << " files written\n";
  }
  return kExitOk;
}

}  // namespace

CLI::App* register_bake(CLI::App& app, BakeOptions& o) {
  CLI::App* c = app.add_subcommand("bake-frames", "Bake in-between frames at a chosen rate: OBJ sequence, glTF flipbook or MD2");
  c->add_option("files", o.files, "MD2 files, folders, PAK archives, or ARCHIVE.pak:ENTRY")->required();
  c->add_option("--format", o.format, "obj (one file per frame + .mtl + PNG), gltf (flipbook), md2")
      ->check(CLI::IsMember({"obj", "gltf", "md2"}))
      ->capture_default_str();
  c->add_option("-o,--output", o.output, "Output file for gltf (.glb/.gltf) or md2, one input only");
  c->add_option("--out-dir", o.out_dir, "Output folder (created if missing); folder and PAK inputs keep their structure below it")
      ->capture_default_str();
  auto* rate = c->add_option("--rate", o.rate, "Output frames per second (default 30)")->check(CLI::Range(0.1, 1000.0));
  c->add_option("--frame-time", o.frame_time, "Output frame time, e.g. 33ms or 0.033s")->excludes(rate);
  c->add_option("--anim-time", o.anim_time, "Time between keyframes (a clips file's fps gives each clip's)")->capture_default_str();
  c->add_option("--clips", o.clips, "auto, stem, q2player, none, or a clips file (as for convert)")->capture_default_str();
  c->add_option("--clip", o.only, "Bake only this clip (repeatable)");
  c->add_flag("--q2pro", o.q2pro, "md2: allow q2pro's 1024 frames instead of the original 512");
  c->add_flag("--json", o.json, "Print a JSON report per input (frames per clip, files written); a batch ends with a summary object");
  c->add_flag("--strict", o.strict, "Treat warnings as errors");
  add_batch_flags(c, o.batch, false);
  c->add_option("--scale", o.scale, "Metres per Quake unit for obj/gltf (default 1/32)")->check(CLI::Range(1e-6f, 1e6f));
  c->add_option("--game-dir", o.game_dir, "A baseq2-style folder that skin names are relative to")->check(CLI::ExistingDirectory);
  c->add_option("--skin", o.skins, "Skin image to use instead of the model's (repeatable)")->check(CLI::ExistingFile);
  return c;
}

int run_bake(const BakeOptions& o, Context& ctx) {
  if (!o.output.empty() && o.format == "obj") {
    ctx.err << "md2tool: an OBJ sequence is many files: use --out-dir, not -o\n";
    return kExitUsage;
  }
  if (!o.output.empty()) {
    const std::string ext = fs::path(o.output).extension().string();
    const bool ok = o.format == "md2" ? ext == ".md2" : (ext == ".glb" || ext == ".gltf");
    if (!ok) {
      ctx.err << "md2tool: -o " << o.output << ": a " << o.format << " output must end in "
              << (o.format == "md2" ? ".md2" : ".glb or .gltf") << '\n';
      return kExitUsage;
    }
  }
  double frame_ms = 1000.0 / 30.0;
  if (o.rate > 0) frame_ms = 1000.0 / o.rate;
  if (!o.frame_time.empty()) {
    frame_ms = parse_ms(o.frame_time);
    if (!(frame_ms > 0.0) || frame_ms > 60000.0) {
      ctx.err << "md2tool: --frame-time " << o.frame_time << ": expected a duration such as 33ms or 0.033s\n";
      return kExitUsage;
    }
  }
  const double anim_ms = parse_ms(o.anim_time);
  if (!(anim_ms > 0.0) || anim_ms > 60000.0) {
    ctx.err << "md2tool: --anim-time " << o.anim_time << ": expected a duration such as 100ms or 0.5s\n";
    return kExitUsage;
  }
  if (!is_clip_mode(o.clips) && !fs::is_regular_file(o.clips)) {
    ctx.err << "md2tool: --clips " << o.clips << ": not a clip mode (auto, stem, q2player, none) nor a file\n";
    return kExitUsage;
  }
  const InputList inputs = collect_inputs(o.files, o.batch.recursive, o.strict, ctx);
  if (!one_output(o.output, inputs.inputs.size(), ctx)) return kExitUsage;
  BatchOptions b = o.batch;
  b.json = o.json;
  return run_batch(inputs, b, {.writes = true}, ctx,
                   [&](const Input& in, Context& job) { return bake_one(o, in, inputs.batch, frame_ms, anim_ms, job); });
}

}  // namespace md2tool
