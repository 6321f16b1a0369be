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
#include "parts.hpp"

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

// The pose of a clip at `time` seconds, lerped like the engine; a looping clip wraps around.
md2::BakeSample clip_sample(const md2::Clip& clip, double time) {
  const uint32_t n = clip.last - clip.first + 1;
  const double pos = time * clip.fps;
  const double whole = std::floor(pos);
  float t = static_cast<float>(pos - whole);
  uint32_t k = 0;
  if (clip.loop) k = static_cast<uint32_t>(std::fmod(whole, n));
  else if (whole >= n - 1) k = n - 1, t = 0;
  else k = static_cast<uint32_t>(whole);
  return {clip.first + k, clip.first + (clip.loop ? (k + 1) % n : std::min(k + 1, n - 1)), t};
}

// What one input draws: the body and, for a player, its weapon, with their skins.
struct Scene {
  const md2::Model* body = nullptr;
  const md2::Model* weapon = nullptr;
  std::vector<md2::RgbaImage> skins;  // the body's, the default first
  std::optional<md2::RgbaImage> weapon_skin;
  md2::Bounds fit;  // the frames drawn, body and weapon together
};

// A keyframe exactly as decoded, or an in-between lerped like the engine.
md2::FloatFrame pose_frame(const md2::Model& m, const md2::BakeSample& s) {
  return s.t == 0.0f ? md2::decode_frame(m.frames[s.a]) : md2::bake_frame(m, s);
}

md2::RgbaImage draw(md2::Renderer& r, const Scene& s, const md2::BakeSample& pose, const md2::RgbaImage* skin,
                    const md2::RenderOptions& ro) {
  const md2::FloatFrame body = pose_frame(*s.body, pose);
  std::vector<md2::Renderer::Mesh> meshes = {{s.body, &body, skin}};
  md2::FloatFrame weapon;
  if (s.weapon) {
    weapon = pose_frame(*s.weapon, {weapon_frame(*s.weapon, pose.a), weapon_frame(*s.weapon, pose.b), pose.t});
    meshes.push_back({s.weapon, &weapon, s.weapon_skin ? &*s.weapon_skin : nullptr});
  }
  return r.render(meshes, s.fit, ro);
}

std::array<uint8_t, 4> background_bytes(const md2::RenderOptions& ro) {
  const auto bg = [&](int i) { return static_cast<uint8_t>(std::lround(ro.background[i] * 255.0f)); };
  return {bg(0), bg(1), bg(2), bg(3)};
}

uint32_t sheet_columns(uint32_t asked, std::size_t cells) {
  return asked ? asked : static_cast<uint32_t>(std::ceil(std::sqrt(static_cast<double>(cells))));
}

// A sheet of the frames first..last, or with --variants of every skin at one pose.
md2::RgbaImage draw_sheet(md2::Renderer& r, const RenderCmdOptions& o, const Scene& s, uint32_t first, uint32_t last,
                          const md2::BakeSample& pose, const md2::RgbaImage* skin, const md2::RenderOptions& ro) {
  std::vector<md2::RgbaImage> cells;
  std::vector<uint32_t> labels;
  if (o.variants) {
    for (std::size_t i = 0; i < s.skins.size(); ++i) cells.push_back(draw(r, s, pose, &s.skins[i], ro)), labels.push_back(static_cast<uint32_t>(i));
    if (s.skins.empty()) cells.push_back(draw(r, s, pose, nullptr, ro)), labels.push_back(0);
  } else {
    for (uint32_t f = first; f <= last; ++f) cells.push_back(draw(r, s, {f, f, 0.0f}, skin, ro)), labels.push_back(f);
  }
  return md2::contact_sheet(cells, sheet_columns(o.columns, cells.size()), labels, background_bytes(ro));
}

// The skins as images, in variant order; `pick` is the one drawn (--variant, else the default).
bool decode_skins(const RenderCmdOptions& o, const std::string& file, const std::vector<md2::GltfSkin>& skins,
                  const Context& ctx, std::vector<md2::RgbaImage>& out, std::size_t& pick) {
  pick = 0;
  if (!o.variant.empty()) {
    while (pick < skins.size() && skins[pick].name != o.variant) ++pick;
    if (pick == skins.size()) {
      std::string have;
      for (const md2::GltfSkin& k : skins) have += (have.empty() ? "" : ", ") + k.name;
      ctx.err << file << ": error[USAGE]: --variant " << o.variant << ": the skins are " << (have.empty() ? "none" : have) << '\n';
      return false;
    }
  }
  for (const md2::GltfSkin& k : skins)
    if (auto img = md2::decode_image(k.png).image) out.push_back(std::move(*img));
  if (pick >= out.size()) pick = 0;
  return true;
}

md2::Bounds scene_fit(const Scene& s, uint32_t first, uint32_t last) {
  md2::Bounds b = union_bounds(*s.body, first, last);
  if (!s.weapon) return b;
  const md2::Bounds w = union_bounds(*s.weapon, weapon_frame(*s.weapon, first), weapon_frame(*s.weapon, last));
  return {glm::min(b.min, w.min), glm::max(b.max, w.max)};
}

// One GL context for the batch, made on the first input that gets that far; the worker
// threads share it (md2::Renderer serialises draws).
struct SharedRenderer {
  std::mutex mu;
  std::unique_ptr<md2::Renderer> renderer;
  bool failed = false;  // said once

  md2::Renderer* get(const Context& job) {
    std::lock_guard lock(mu);
    if (failed) return nullptr;
    if (!renderer) {
      std::string why;
      renderer = md2::Renderer::create(why);
      if (!renderer) {
        failed = true;
        job.err << "md2tool: error[GL_UNAVAILABLE]: cannot render: " << why << '\n';
        return nullptr;  // nothing was written, and no later input can be
      }
      if (job.verbosity > 0) job.err << "md2tool: rendering with " << renderer->description() << '\n';
    }
    return renderer.get();
  }
};

int check_render_args(const RenderCmdOptions& o, const md2::Model& m, const std::vector<md2::Clip>& clips,
                      const std::string& file, const md2::Clip*& clip, const Context& job) {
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
  return kExitOk;
}

int write_image(const RenderCmdOptions& o, const Input& input, const md2::RgbaImage& image, Context& job) {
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
  if (job.verbosity > 0) job.err << input.name << " -> " << out.string() << " (" << image.width << "x" << image.height << ")\n";
  return kExitOk;
}

int render_one(const RenderCmdOptions& o, const md2::RenderOptions& ro, const Input& input, SharedRenderer& shared,
               Context& job) {
  const std::string& file = input.name;
  const Loaded l = load_md2(input, o.strict, job);
  report_load(job, file, l);
  if (!l.ok()) return kExitBadInput;
  const md2::Model& m = *l.result.model;
  std::vector<md2::Clip> clips;
  if (!resolve_clips(o.clips, 10.0f, m, job, clips)) return kExitBadInput;
  const md2::Clip* clip = nullptr;
  if (const int s = check_render_args(o, m, clips, file, clip, job); s != kExitOk) return s;
  const SkinArgs skin_args{o.skins, o.game_dir, o.strict, &o.palette};
  std::vector<md2::GltfSkin> skins;
  if (ro.textured && !resolve_skins(skin_args, input, l.result, job, skins)) return kExitBadInput;
  std::optional<Weapon> weapon;
  if (const int s = load_weapon(input, m, o.weapon, o.strict, ro.textured ? &skin_args : nullptr, job, weapon); s != kExitOk) return s;
  Scene scene{&m, weapon ? &weapon->model() : nullptr, {}, {}, {}};
  std::size_t pick = 0;
  if (!decode_skins(o, file, skins, job, scene.skins, pick)) return kExitUsage;
  if (weapon && !weapon->skins.empty()) scene.weapon_skin = md2::decode_image(weapon->skins[0].png).image;
  md2::Renderer* renderer = shared.get(job);
  if (!renderer) return kExitUnavailable;

  const uint32_t first = clip ? clip->first : (o.sheet && !o.variants ? 0 : o.frame);
  const uint32_t last = clip ? clip->last : (o.sheet && !o.variants ? static_cast<uint32_t>(m.frames.size() - 1) : o.frame);
  scene.fit = scene_fit(scene, first, last);
  const md2::BakeSample pose = clip ? clip_sample(*clip, o.time) : md2::BakeSample{o.frame, o.frame, 0.0f};
  const md2::RgbaImage* skin = scene.skins.empty() ? nullptr : &scene.skins[pick];
  const md2::RgbaImage image = o.sheet ? draw_sheet(*renderer, o, scene, first, last, pose, skin, ro)
                                       : draw(*renderer, scene, pose, skin, ro);
  return write_image(o, input, image, job);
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
  auto* no_texture = c->add_flag("--no-texture", o.no_texture, "Shaded grey, no skin");
  auto* frame = c->add_option("--frame", o.frame, "Frame to draw")->capture_default_str();
  auto* clip = c->add_option("--clip", o.clip, "Clip to draw from: with --time, or --sheet")->excludes(frame);
  c->add_option("--time", o.time, "Seconds into --clip (interpolated like bake-frames)")->needs(clip)->check(CLI::Range(0.0, 1e6));
  auto* sheet = c->add_flag("--sheet", o.sheet, "A contact sheet of the clip's frames (every frame without --clip), numbered");
  c->add_option("--columns", o.columns, "Sheet columns (default: about square)")->check(CLI::Range(1, 256));
  c->add_option("--clips", o.clips, "How frames are grouped into clips (as for convert)")->capture_default_str();
  c->add_option("--game-dir", o.game_dir, "A baseq2-style folder that skin names are relative to")->check(CLI::ExistingDirectory);
  c->add_option("--skin", o.skins, "Skin image to use instead of the model's")->check(CLI::ExistingFile);
  c->add_option("--palette", o.palette, "Palette for PCX skins that carry none (as for convert)")->check(CLI::ExistingFile);
  c->add_option("--variant", o.variant, "The skin (variant name, e.g. ctf_r) to draw instead of the default")
      ->excludes(no_texture);
  c->add_flag("--variants", o.variants, "With --sheet: one cell per skin instead of one per frame")->needs(sheet);
  add_weapon_flags(c, o.weapon);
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

  const InputList inputs = collect_inputs(o.files, o.batch, o.strict, ctx);
  if (!one_output(o.output, inputs.inputs.size(), ctx)) return kExitUsage;
  SharedRenderer shared;
  return run_batch(inputs, o.batch, {.writes = true, .generic_json = true}, ctx,
                   [&](const Input& input, Context& job) { return render_one(o, ro, input, shared, job); });
}

}  // namespace md2tool
