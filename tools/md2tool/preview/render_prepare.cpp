#include "render_prepare.hpp"

#include <cmath>
#include <ostream>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "inputs/inputs.hpp"
#include "inputs/load.hpp"
#include "options/render.hpp"
#include "resolve/clips.hpp"
#include "resolve/skin_images.hpp"
#include "resolve/weapon.hpp"

namespace md2tool {

namespace {

uint32_t sheet_columns(uint32_t asked, std::size_t cells) {
  return asked ? asked : static_cast<uint32_t>(std::ceil(std::sqrt(static_cast<double>(cells))));
}

}  // namespace

// A sheet of the frames first..last, or with --variants of every skin at one pose.
md2::RgbaImage draw_sheet(md2::Renderer& r, const RenderCmdOptions& o, const Scene& s, uint32_t first, uint32_t last,
                          const md2::BakeSample& pose, const md2::RgbaImage* skin, const md2::RenderOptions& ro) {
  std::vector<md2::RgbaImage> cells;
  std::vector<std::string> labels;
  if (o.variants) {  // each cell named after its variant (the skin's name, as in the glTF)
    for (std::size_t i = 0; i < s.skins.size(); ++i)
      cells.push_back(draw(r, s, pose, &s.skins[i], ro)), labels.push_back(s.skin_names[i]);
    if (s.skins.empty()) cells.push_back(draw(r, s, pose, nullptr, ro)), labels.push_back("0");
  } else {
    for (uint32_t f = first; f <= last; ++f)
      cells.push_back(draw(r, s, {f, f, 0.0f}, skin, ro)), labels.push_back(std::to_string(f));
  }
  return md2::contact_sheet(cells, sheet_columns(o.columns, cells.size()), labels, background_bytes(ro));
}

namespace {

// The skins as images, in variant order; `pick` is the one drawn (--variant, else the default).
bool decode_skins(const RenderCmdOptions& o, const std::string& file, const std::vector<md2::GltfSkin>& skins,
                  const Context& ctx, std::vector<md2::RgbaImage>& out, std::vector<std::string>& names,
                  std::size_t& pick) {
  pick = 0;
  if (!o.variant.empty()) {
    while (pick < skins.size() && skins[pick].name != o.variant) ++pick;
    if (pick == skins.size()) {
      std::string have;
      for (const md2::GltfSkin& k : skins) have += (have.empty() ? "" : ", ") + k.name;
      report_code(ctx.err, file, CliCode::USAGE)
          << "--variant " << o.variant << ": the skins are " << (have.empty() ? "none" : have) << '\n';
      return false;
    }
  }
  for (const md2::GltfSkin& k : skins)
    if (auto img = md2::decode_image(k.png).image) out.push_back(std::move(*img)), names.push_back(k.name);
  if (pick >= out.size()) pick = 0;
  return true;
}

int check_render_args(const RenderCmdOptions& o, const md2::Model& m, const std::vector<md2::Clip>& clips,
                      const std::string& file, const md2::Clip*& clip, const Context& job) {
  for (const md2::Clip& c : clips)
    if (c.name == o.clip) clip = &c;
  if (!o.clip.empty() && !clip) {
    report_code(job.err, file, CliCode::USAGE) << "no clip named " << o.clip << '\n';
    return kExitUsage;
  }
  if (o.frame >= m.frames.size()) {
    report_code(job.err, file, CliCode::USAGE)
        << "--frame " << o.frame << " is past the last frame (" << m.frames.size() - 1 << ")\n";
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace

int prepare(const RenderCmdOptions& o, const md2::RenderOptions& ro, const Input& input, Context& job, Prepared& p) {
  p.loaded = load_md2(input, o.strict, job);
  report_load(job, input.name, p.loaded);
  if (!p.loaded.ok()) return kExitBadInput;
  const md2::Model& m = *p.loaded.result.model;
  if (!resolve_clips(o.clips, 10.0f, m, job, p.clips)) return kExitBadInput;
  if (const int s = check_render_args(o, m, p.clips, input.name, p.clip, job); s != kExitOk) return s;
  const SkinArgs skin_args{o.skins, o.game_dir, o.strict, &o.palette};
  std::vector<md2::GltfSkin> skins;
  if (ro.textured)
    if (const int s = resolve_skins(skin_args, input, p.loaded.result, job, skins, &p.lookup); s != kExitOk) return s;
  if (const int s = load_weapon(input, m, o.weapon, o.strict, ro.textured ? &skin_args : nullptr, job, p.weapon);
      s != kExitOk)
    return s;
  p.scene = Scene{&m, p.weapon ? &p.weapon->model() : nullptr, {}, {}, {}, {}};
  if (!decode_skins(o, input.name, skins, job, p.scene.skins, p.scene.skin_names, p.pick)) return kExitUsage;
  p.skins = std::move(skins);
  if (p.weapon && !p.weapon->skins.empty()) p.scene.weapon_skin = md2::decode_image(p.weapon->skins[0].png).image;
  return kExitOk;
}

}  // namespace md2tool
