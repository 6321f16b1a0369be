// md2tool render-thumbnail: offscreen previews (one frame, a moment of a clip, or a contact
// sheet of a clip's frames) through one GL context for all inputs.
#include <cmath>
#include <optional>

#include <glm/common.hpp>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "commands.hpp"
#include "io.hpp"

#include <mutex>

namespace md2tool {
namespace fs = std::filesystem;

namespace {

bool parse_size(const std::string& s, uint32_t& w, uint32_t& h) {
  unsigned a = 0, b = 0;
  char x = 0, extra = 0;
  const int n = std::sscanf(s.c_str(), "%u%c%u%c", &a, &x, &b, &extra);
  if (n == 1) b = a;
  else if (n != 3 || (x != 'x' && x != 'X')) return false;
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

md2::Bounds union_bounds(const md2::Model& m, uint32_t first, uint32_t last) {
  md2::Bounds b = md2::frame_bounds(m.frames[first]);
  for (uint32_t f = first + 1; f <= last; ++f) {
    const md2::Bounds fb = md2::frame_bounds(m.frames[f]);
    b.min = glm::min(b.min, fb.min);
    b.max = glm::max(b.max, fb.max);
  }
  return b;
}

}  // namespace

CLI::App* register_render(CLI::App& app, RenderCmdOptions& o) {
  CLI::App* c = app.add_subcommand("render-thumbnail", "Render PNG previews offscreen with OpenGL (EGL; llvmpipe without a GPU)");
  c->add_option("files", o.files, "MD2 files, folders, PAK archives, or ARCHIVE.pak:ENTRY")->required();
  c->add_option("-o,--output", o.output, "Output PNG for one input (default: <stem>.png, <stem>_sheet.png with --sheet)");
  c->add_option("--out-dir", o.out_dir, "Output folder (created if missing); folder and PAK inputs keep their structure below it")
      ->capture_default_str();
  c->add_option("--size", o.size, "Image (or sheet cell) size WxH, or one number for a square")->capture_default_str();
  c->add_option("--background", o.background, "#rrggbb, black, white or transparent (PNG alpha)")->capture_default_str();
  c->add_option("--yaw", o.yaw, "Degrees around the vertical axis; 0 faces the model")->check(CLI::Range(-360.0f, 360.0f))->capture_default_str();
  c->add_option("--pitch", o.pitch, "Degrees above the horizon")->check(CLI::Range(-89.0f, 89.0f))->capture_default_str();
  c->add_flag("--ortho", o.ortho, "Orthographic instead of perspective");
  c->add_flag("--no-texture", o.no_texture, "Shaded grey, no skin");
  auto* frame = c->add_option("--frame", o.frame, "Frame to draw")->capture_default_str();
  auto* clip = c->add_option("--clip", o.clip, "Clip to draw from: with --time, or --sheet")->excludes(frame);
  c->add_option("--time", o.time, "Seconds into --clip (interpolated like bake-frames)")->needs(clip)->check(CLI::Range(0.0, 1e6));
  c->add_flag("--sheet", o.sheet, "A contact sheet of the clip's frames (every frame without --clip), numbered");
  c->add_option("--columns", o.columns, "Sheet columns (default: about square)")->check(CLI::Range(1, 256));
  c->add_option("--clips", o.clips, "How frames are grouped into clips (as for convert)")->capture_default_str();
  c->add_option("--game-dir", o.game_dir, "A baseq2-style folder that skin names are relative to")->check(CLI::ExistingDirectory);
  c->add_option("--skin", o.skins, "Skin image to use instead of the model's")->check(CLI::ExistingFile);
  c->add_flag("--strict", o.strict, "Treat warnings as errors");
  add_batch_flags(c, o.batch, true);
  return c;
}

int run_render(const RenderCmdOptions& o, Context& ctx) {
  md2::RenderOptions ro;
  if (!parse_size(o.size, ro.width, ro.height)) {
    ctx.err << "md2tool: --size " << o.size << ": expected WxH (8 to 8192), e.g. 256x256\n";
    return kExitUsage;
  }
  if (!parse_colour(o.background, ro.background)) {
    ctx.err << "md2tool: --background " << o.background << ": expected #rrggbb, black, white or transparent\n";
    return kExitUsage;
  }
  if (!o.output.empty() && fs::path(o.output).extension() != ".png") {
    ctx.err << "md2tool: -o " << o.output << ": the output must end in .png\n";
    return kExitUsage;
  }
  if (!is_clip_mode(o.clips) && !fs::is_regular_file(o.clips)) {
    ctx.err << "md2tool: --clips " << o.clips << ": not a clip mode (auto, stem, q2player, none) nor a file\n";
    return kExitUsage;
  }
  ro.yaw = o.yaw;
  ro.pitch = o.pitch;
  ro.ortho = o.ortho;
  ro.textured = !o.no_texture;

  const InputList inputs = collect_inputs(o.files, o.batch.recursive, o.strict, ctx);
  if (!one_output(o.output, inputs.inputs.size(), ctx)) return kExitUsage;
  // One GL context for the batch, made on the first input that gets that far; the worker
  // threads share it (md2::Renderer serialises draws).
  std::mutex create_mu;
  std::unique_ptr<md2::Renderer> shared;
  bool gl_failed = false;  // said once
  return run_batch(inputs, o.batch, {.writes = true, .generic_json = true}, ctx, [&](const Input& input, Context& job) {
    const std::string& file = input.name;
    const Loaded l = load_md2(input, o.strict, job);
    report_load(job, file, l);
    if (!l.ok()) {
      return kExitBadInput;
    }
    const md2::Model& m = *l.result.model;
    std::vector<md2::Clip> clips;
    if (!resolve_clips(o.clips, 10.0f, m, job, clips)) {
      return kExitBadInput;
    }
    const md2::Clip* clip = nullptr;
    for (const md2::Clip& c : clips)
      if (c.name == o.clip) clip = &c;
    if (!o.clip.empty() && !clip) {
      job.err << file << ": error[USAGE]: no clip named " << o.clip << '\n';
      return kExitUsage;
    }
    if (o.frame >= m.frames.size()) {
      job.err << file << ": error[USAGE]: --frame " << o.frame << " is past the last frame (" << m.frames.size() - 1 << ")\n";
      return kExitUsage;
    }
    std::vector<md2::GltfSkin> skins;
    if (ro.textured && !resolve_skins({o.skins, o.game_dir, o.strict}, input, l.result, job, skins)) {
      return kExitBadInput;
    }
    std::optional<md2::RgbaImage> skin;
    if (!skins.empty()) skin = md2::decode_image(skins[0].png).image;

    md2::Renderer* renderer = nullptr;
    {
      std::lock_guard lock(create_mu);
      std::unique_ptr<md2::Renderer>& mine = shared;
      if (gl_failed) return kExitUnavailable;
      if (!mine) {
        std::string why;
        mine = md2::Renderer::create(why);
        if (!mine) {
          gl_failed = true;
          job.err << "md2tool: error[GL_UNAVAILABLE]: cannot render: " << why << '\n';
          return kExitUnavailable;  // nothing was written, and no later input can be
        }
        if (job.verbosity > 0) job.err << "md2tool: rendering with " << mine->description() << '\n';
      }
      renderer = mine.get();
    }

    md2::RgbaImage image;
    const uint32_t first = clip ? clip->first : (o.sheet ? 0 : o.frame);
    const uint32_t last = clip ? clip->last : (o.sheet ? static_cast<uint32_t>(m.frames.size() - 1) : o.frame);
    const md2::Bounds fit = union_bounds(m, first, last);
    if (o.sheet) {
      std::vector<md2::RgbaImage> cells;
      std::vector<uint32_t> labels;
      for (uint32_t f = first; f <= last; ++f) {
        cells.push_back(renderer->render(m, md2::decode_frame(m.frames[f]), fit, skin ? &*skin : nullptr, ro));
        labels.push_back(f);
      }
      const auto n = static_cast<uint32_t>(cells.size());
      const uint32_t cols = o.columns ? o.columns : static_cast<uint32_t>(std::ceil(std::sqrt(static_cast<double>(n))));
      const auto bg = [&](int i) { return static_cast<uint8_t>(std::lround(ro.background[i] * 255.0f)); };
      image = md2::contact_sheet(cells, cols, labels, {bg(0), bg(1), bg(2), bg(3)});
    } else {
      md2::FloatFrame frame = md2::decode_frame(m.frames[o.frame]);
      if (clip) {
        // The clip's frame at --time, lerped like the engine; a looping clip wraps around.
        const uint32_t n = clip->last - clip->first + 1;
        const double pos = o.time * clip->fps;
        double whole = std::floor(pos);
        float t = static_cast<float>(pos - whole);
        uint32_t k = 0;
        if (clip->loop) k = static_cast<uint32_t>(std::fmod(whole, n));
        else if (whole >= n - 1) k = n - 1, t = 0;
        else k = static_cast<uint32_t>(whole);
        const uint32_t a = clip->first + k, b = clip->first + (clip->loop ? (k + 1) % n : std::min(k + 1, n - 1));
        frame = md2::bake_frame(m, {a, b, t});
      }
      image = renderer->render(m, frame, fit, skin ? &*skin : nullptr, ro);
    }
    fs::path out = o.output;
    if (out.empty()) {
      const fs::path base = output_base(o.out_dir, input, job);
      if (base.empty()) return kExitCannotWrite;
      out = fs::path(base) += o.sheet ? "_sheet.png" : ".png";
    }
    std::error_code ec;
    if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
    OutputSet set(job);
    if (!set.put(out, md2::encode_png(image))) return kExitCannotWrite;
    if (job.verbosity > 0) job.err << file << " -> " << out.string() << " (" << image.width << "x" << image.height << ")\n";
    return kExitOk;
  });
}

}  // namespace md2tool
