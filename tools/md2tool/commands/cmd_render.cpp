// md2tool render-thumbnail: offscreen previews (one frame, a moment of a clip, a contact sheet of
// a clip's frames, or an animation) through one GL context for all inputs.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <ostream>

#include <CLI/CLI.hpp>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "commands.hpp"
#include "inputs/batch.hpp"
#include "inputs/inputs.hpp"
#include "options/render.hpp"
#include "outputs/files.hpp"
#include "preview/render_anim.hpp"
#include "preview/render_output.hpp"
#include "preview/render_prepare.hpp"
#include "preview/render_scene.hpp"
#include "resolve/clips.hpp"
#include "resolve/weapon.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

bool parse_size(const std::string& s, uint32_t& w, uint32_t& h) {
  unsigned a = 0, b = 0;
  char x = 0, extra = 0;
  const int n = std::sscanf(s.c_str(), "%u%c%u%c", &a, &x, &b, &extra);
  if (n == 1)
    b = a;
  else if (n != 3 || (x != 'x' && x != 'X'))
    return false;
  if (a < 8 || b < 8 || a > 8192 || b > 8192) return false;
  w = a;
  h = b;
  return true;
}

bool parse_colour(const std::string& s, std::array<float, 4>& c) {
  if (s == "transparent") {
    c = {0, 0, 0, 0};
    return true;
  }
  if (s == "black") {
    c = {0, 0, 0, 1};
    return true;
  }
  if (s == "white") {
    c = {1, 1, 1, 1};
    return true;
  }
  const std::string hex = s.starts_with('#') ? s.substr(1) : s;
  unsigned v = 0;
  char extra = 0;
  if (hex.size() != 6 || std::sscanf(hex.c_str(), "%6x%c", &v, &extra) != 1) return false;
  c = {static_cast<float>((v >> 16) & 255) / 255.0f, static_cast<float>((v >> 8) & 255) / 255.0f,
       static_cast<float>(v & 255) / 255.0f, 1.0f};
  return true;
}

// The animation's clips: --clip, --all-clips, else the first; every frame as one looping clip
// when the grouping found none (--clips q2player on a model with fewer frames).
std::vector<md2::Clip> animated_clips(const RenderCmdOptions& o, const std::vector<md2::Clip>& clips,
                                      const md2::Clip* clip, const md2::Model& m) {
  if (clip) return {*clip};
  if (clips.empty()) return {md2::Clip{"frames", 0, static_cast<uint32_t>(m.frames.size() - 1), 10.0f, true}};
  if (o.all_clips) return clips;
  return {clips.front()};
}

int render_animation(md2::Renderer& r, const RenderCmdOptions& o, const PreviewFormat& f, const md2::RenderOptions& ro,
                     Prepared& p, const md2::RgbaImage* skin, const Input& input, Context& job) {
  const std::vector<md2::Clip> clips = animated_clips(o, p.clips, p.clip, *p.loaded.result.model);
  uint32_t first = clips.front().first, last = clips.front().last;
  for (const md2::Clip& c : clips) first = std::min(first, c.first), last = std::max(last, c.last);
  const AnimPlan plan = plan_animation(clips, o.rate);
  if (!plan.error.empty()) {
    report_code(job.err, input.name, CliCode::ANIMATE_TOO_MANY_FRAMES) << plan.error << '\n';
    return kExitUsage;
  }
  fit_frames(p.scene, first, last);  // one camera for the whole animation
  return write_animation(r, o, f, ro, p.scene, skin, plan, input, job);
}

int render_one(const RenderCmdOptions& o, const PreviewFormat& f, const md2::RenderOptions& ro, const Input& input,
               SharedRenderer& shared, Context& job) {
  Prepared p;
  if (const int s = prepare(o, ro, input, job, p); s != kExitOk) return s;
  md2::Renderer* renderer = shared.get(job);
  if (!renderer) return kExitUnavailable;
  const md2::RgbaImage* skin = p.scene.skins.empty() ? nullptr : &p.scene.skins[p.pick];
  if (o.animate) return render_animation(*renderer, o, f, ro, p, skin, input, job);
  const md2::Model& m = *p.loaded.result.model;
  const bool all = o.sheet && !o.variants;
  const uint32_t first = p.clip ? p.clip->first : all ? 0 : o.frame;
  const uint32_t last = p.clip ? p.clip->last : all ? static_cast<uint32_t>(m.frames.size() - 1) : o.frame;
  fit_frames(p.scene, first, last);
  const md2::BakeSample pose = p.clip ? clip_sample(*p.clip, o.time) : md2::BakeSample{o.frame, o.frame, 0.0f};
  const md2::RgbaImage image = o.sheet ? draw_sheet(*renderer, o, p.scene, first, last, pose, skin, ro)
                                       : draw(*renderer, p.scene, pose, skin, ro);
  return write_preview(o, f, input, image, job);
}

}  // namespace

CLI::App* register_render(CLI::App& app, RenderCmdOptions& o) {
  CLI::App* c = app.add_subcommand(
      "render-thumbnail",
      "Render previews offscreen with OpenGL (EGL; llvmpipe without a GPU): stills, sheets, animated GIFs");
  c->add_option("files", o.files, "MD2 files, folders, PAK archives, or ARCHIVE.pak:ENTRY")->required();
  auto* output = c->add_option(
      "-o,--output", o.output,
      "Output for one input; its extension picks the format: .png, .jpg, .webp, .tif, .exr (linear half float), .gif "
      "(default: <stem>.png, <stem>_sheet.png with --sheet, <stem>.gif with --animate)");
  c->add_option("--format", o.format, "Format of the --out-dir outputs: png, jpg, webp, tif, exr, gif")
      ->excludes(output);
  c->add_option("--quality", o.quality, "JPEG and WebP quality")->check(CLI::Range(1, 100))->capture_default_str();
  c->add_option("--out-dir", o.out_dir,
                "Output folder (created if missing); folder and PAK inputs keep their structure below it")
      ->capture_default_str();
  c->add_option("--size", o.size, "Image (or sheet cell) size WxH, or one number for a square")->capture_default_str();
  c->add_option("--background", o.background, "#rrggbb, black, white or transparent (alpha in .png, .webp, .tif, .exr)")
      ->capture_default_str();
  c->add_option("--yaw", o.yaw, "Degrees around the vertical axis; 0 faces the model")
      ->check(CLI::Range(-360.0f, 360.0f))
      ->capture_default_str();
  c->add_option("--pitch", o.pitch, "Degrees above the horizon")
      ->check(CLI::Range(-89.0f, 89.0f))
      ->capture_default_str();
  c->add_flag("--ortho", o.ortho, "Orthographic instead of perspective");
  auto* no_texture = c->add_flag("--no-texture", o.no_texture, "Shaded grey, no skin");
  auto* frame = c->add_option("--frame", o.frame, "Frame to draw")->capture_default_str();
  auto* clip = c->add_option("--clip", o.clip, "Clip to draw from: with --time, or --sheet")->excludes(frame);
  auto* time = c->add_option("--time", o.time, "Seconds into --clip (interpolated like bake-frames)")
                   ->needs(clip)
                   ->check(CLI::Range(0.0, 1e6));
  auto* sheet =
      c->add_flag("--sheet", o.sheet, "A contact sheet of the clip's frames (every frame without --clip), numbered");
  auto* animate =
      c->add_flag("--animate", o.animate,
                  "An animated GIF of --clip (default: the first clip) with in-betweens, looping as the clip does")
          ->excludes(sheet)
          ->excludes(frame)
          ->excludes(time);
  c->add_option("--rate", o.rate, "With --animate: frames a second (default: the clip's own rate)")
      ->needs(animate)
      ->check(CLI::Range(0.1, 50.0));
  c->add_flag("--all-clips", o.all_clips, "With --animate: every clip in turn, the whole looping")
      ->needs(animate)
      ->excludes(clip);
  c->add_option("--columns", o.columns, "Sheet columns (default: about square)")->check(CLI::Range(1, 256));
  c->add_option("--clips", o.clips, "How frames are grouped into clips (as for convert)")->capture_default_str();
  c->add_option("--game-dir", o.game_dir, "A baseq2-style folder that skin names are relative to")
      ->check(CLI::ExistingDirectory);
  c->add_option("--skin", o.skins, "Skin image to use instead of the model's")->check(CLI::ExistingFile);
  c->add_option("--palette", o.palette, "Palette for PCX skins that carry none (as for convert)")
      ->check(CLI::ExistingFile);
  c->add_option("--variant", o.variant, "The skin (variant name, e.g. ctf_r) to draw instead of the default")
      ->excludes(no_texture);
  c->add_flag("--variants", o.variants,
              "With --sheet: one cell per skin, labelled with its name, instead of one per frame")
      ->needs(sheet);
  add_weapon_flags(c, o.weapon);
  c->add_flag("--strict", o.strict, "Treat warnings as errors");
  add_batch_flags(c, o.batch, true);
  return c;
}

int run_render(const RenderCmdOptions& o, Context& ctx) {
  md2::RenderOptions ro;
  if (!parse_size(o.size, ro.width, ro.height)) {
    report_code(ctx.err, "md2tool", CliCode::USAGE)
        << "--size " << o.size << ": expected WxH (8 to 8192), e.g. 256x256\n";
    return kExitUsage;
  }
  if (!parse_colour(o.background, ro.background)) {
    report_code(ctx.err, "md2tool", CliCode::USAGE)
        << "--background " << o.background << ": expected #rrggbb, black, white or transparent\n";
    return kExitUsage;
  }
  PreviewFormat format;
  if (int status = 0; !preview_format(o, ro.background[3] < 1.0f, format, status, ctx)) return status;
  if (!is_clip_mode(o.clips) && !fs::is_regular_file(o.clips)) {
    report_code(ctx.err, "md2tool", CliCode::USAGE)
        << "--clips " << o.clips << ": not a clip mode (auto, stem, q2player, none) nor a file\n";
    return kExitUsage;
  }
  ro.yaw = o.yaw;
  ro.pitch = o.pitch;
  ro.ortho = o.ortho;
  ro.textured = !o.no_texture;

  const InputList inputs = collect_inputs(o.files, o.batch, o.strict, ctx);
  if (!one_output(o.output, inputs.inputs.size(), ctx)) return kExitUsage;
  SharedRenderer shared;
  return run_batch(inputs, o.batch, {.writes = true, .generic_json = true}, ctx,
                   [&](const Input& input, Context& job) { return render_one(o, format, ro, input, shared, job); });
}

}  // namespace md2tool
