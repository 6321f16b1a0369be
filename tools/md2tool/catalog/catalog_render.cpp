#include "catalog_render.hpp"

#include <filesystem>
#include <ostream>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "catalog_html.hpp"
#include "catalog_viewer.hpp"
#include "inputs/inputs.hpp"
#include "options/render.hpp"
#include "outputs/gltf_out.hpp"
#include "preview/render_anim.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

bool all_exist(const CatalogRun& run, const std::vector<std::string>& files) {
  std::error_code ec;
  for (const std::string& f : files)
    if (!fs::is_regular_file(run.site / f, ec)) return false;
  return true;
}

// The clips the animation plays: every clip in turn; all frames as one when none was found.
std::vector<md2::Clip> preview_clips(const Prepared& p) {
  const md2::Model& m = *p.loaded.result.model;
  if (!p.clips.empty()) return p.clips;
  return {md2::Clip{"frames", 0, static_cast<uint32_t>(m.frames.size() - 1), 10.0f, true}};
}

int write_still(CatalogRun& run, md2::Renderer& r, Prepared& p, CatalogEntry& e, Context& job) {
  const md2::RgbaImage* skin = p.scene.skins.empty() ? nullptr : &p.scene.skins[p.pick];
  fit_frames(p.scene, 0, 0);
  const md2::BakeSample pose{0, 0, 0.0f};
  const std::vector<std::byte> png = md2::encode_png(draw(r, p.scene, pose, skin, run.still));
  if (!put_if_changed(run, e.thumb, {reinterpret_cast<const char*>(png.data()), png.size()}, job))
    return kExitCannotWrite;
  if (e.variants.empty()) return kExitOk;
  RenderCmdOptions sheet = run.render;
  sheet.sheet = sheet.variants = true;
  const std::vector<std::byte> cells = md2::encode_png(draw_sheet(r, sheet, p.scene, 0, 0, pose, skin, run.still));
  return put_if_changed(run, e.variants, {reinterpret_cast<const char*>(cells.data()), cells.size()}, job)
             ? kExitOk
             : kExitCannotWrite;
}

int write_gif(CatalogRun& run, md2::Renderer& r, const Input& input, Prepared& p, CatalogEntry& e, Context& job) {
  const std::vector<md2::Clip> clips = preview_clips(p);
  const AnimPlan plan = plan_animation(clips, 0);
  if (!plan.error.empty()) {
    report_code(job.err, input.name, CliCode::ANIMATE_TOO_MANY_FRAMES) << plan.error << '\n';
    e.anim.clear();
    return kExitOk;  // the page goes without it
  }
  uint32_t first = clips.front().first, last = clips.front().last;
  for (const md2::Clip& c : clips) first = std::min(first, c.first), last = std::max(last, c.last);
  fit_frames(p.scene, first, last);
  RenderCmdOptions a = run.render;
  a.output = (run.site / e.anim).string();
  a.animate = true;
  const md2::RgbaImage* skin = p.scene.skins.empty() ? nullptr : &p.scene.skins[p.pick];
  const int s = write_animation(r, a, PreviewFormat{"gif", false}, run.moving, p.scene, skin, plan, input, job);
  if (s == kExitOk) ++run.written;
  return s;
}

// e.files from the outputs it has (catalog_one puts the page in front once it is written).
void list_files(CatalogEntry& e) {
  e.files.clear();
  for (const std::string* f : {&e.thumb, &e.anim, &e.variants, &e.glb, &e.glb_js})
    if (!f->empty()) e.files.push_back(*f);
}

// The files this model's outputs will be: m/<id>.png, .gif, _variants.png, and .glb, or with
// --viewer .glb.js in its place (the 3D view's copy, which the page's download link reads too).
void plan_files(const CatalogRun& run, const Prepared& p, CatalogEntry& e) {
  const std::string base = "m/" + e.id;
  e.thumb = base + ".png";
  if (run.animate && p.loaded.result.model->frames.size() > 1) e.anim = base + ".gif";
  if (p.scene.skins.size() > 1) e.variants = base + "_variants.png";
  if (run.o.viewer.empty())
    e.glb = base + ".glb";
  else
    e.glb_js = base + ".glb.js";
  list_files(e);
}

// The .glb convert wrote at `glb`, as the classic script the 3D view reads (catalog_viewer.hpp);
// the .glb itself goes, so the site holds its bytes once.
bool write_glb_script(CatalogRun& run, const CatalogEntry& e, const fs::path& glb, Context& job) {
  const ReadResult r = read_file(glb);
  std::error_code ec;
  fs::remove(glb, ec);
  if (!r.error.empty()) {
    report_code(job.err, glb.string(), CliCode::IO_READ) << r.error << '\n';
    return false;
  }
  return put_if_changed(run, e.glb_js, glb_script(r.bytes), job);
}

// The model as convert writes it: m/<id>.glb, which with --viewer lasts only until it is copied
// into m/<id>.glb.js (and is not counted as an output of the job).
int write_glb(CatalogRun& run, const Input& input, const Prepared& p, const CatalogEntry& e, Context& job) {
  const fs::path glb = run.site / "m" / (e.id + ".glb");
  Context passing = job;
  if (!e.glb_js.empty()) passing.stats = nullptr;
  const md2::Model& m = *p.loaded.result.model;
  if (const int s = convert_gltf(run.convert, input, m, p.clips, p.skins, p.weapon, glb, passing); s != kExitOk)
    return s;
  if (e.glb_js.empty()) {
    ++run.written;
    return kExitOk;
  }
  return write_glb_script(run, e, glb, job) ? kExitOk : kExitCannotWrite;
}

}  // namespace

std::string outputs_key(const CatalogRun& run, const Input& input, const Prepared& p) {
  Hash64 h;
  h.add(run.options_key);
  h.add(read_input(input, uint64_t{1} << 30).bytes);
  for (const md2::GltfSkin& s : p.skins) h.add(s.name).add(s.png);
  if (p.weapon) {
    h.add("weapon").add(read_input(p.weapon->input, uint64_t{1} << 30).bytes);
    for (const md2::GltfSkin& s : p.weapon->skins) h.add(s.name).add(s.png);
  }
  return h.hex();
}

int make_outputs(CatalogRun& run, const Input& input, Prepared& p, CatalogEntry& e, Context& job) {
  plan_files(run, p, e);
  const std::string key = outputs_key(run, input, p);
  const auto prev = run.previous.find(e.id);
  if (!run.o.force && prev != run.previous.end() && prev->second.key == key && prev->second.files == e.files &&
      all_exist(run, e.files)) {
    e.key = key;
    run.unchanged += e.files.size();
    return kExitOk;
  }
  ++run.rendered;
  if (const int s = write_glb(run, input, p, e, job); s != kExitOk) return s;
  md2::Renderer* r = run.renderer.get(job);
  if (!r) {  // no OpenGL: the pages go without pictures, and the next run tries again
    e.thumb.clear(), e.anim.clear(), e.variants.clear();
    list_files(e);
    run.no_gl = true;
    return kExitOk;  // kExitUnavailable would stop the batch: the other rows are still wanted
  }
  if (const int s = write_still(run, *r, p, e, job); s != kExitOk) return s;
  if (!e.anim.empty())
    if (const int s = write_gif(run, *r, input, p, e, job); s != kExitOk) return s;
  list_files(e);  // write_gif may have dropped the animation
  e.key = key;
  return kExitOk;
}

}  // namespace md2tool
