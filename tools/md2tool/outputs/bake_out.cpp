// The flipbook (glTF morph targets at the output rate, or a baked MD2) and the VAT sets of
// bake-frames: every baked frame in clip order, named <clip>NNN.
#include "bake_out.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "files.hpp"
#include "inputs/gamefs.hpp"
#include "options/bake.hpp"
#include "resolve/weapon.hpp"
#include "vat_out.hpp"

namespace md2tool {
namespace fs = std::filesystem;

Baked follow(const Baked& body, const md2::Model& weapon) {
  Baked w = body;
  for (md2::BakedClip& c : w.clips)
    for (md2::BakeSample& s : c.samples) s = {weapon_frame(weapon, s.a), weapon_frame(weapon, s.b), s.t};
  return w;
}

namespace {

std::string frame_name(const std::string& clip, std::size_t k) {
  char digits[24];
  std::snprintf(digits, sizeof digits, "%03zu", k);
  const std::string d = digits;
  // MD2 frame names hold 16 characters; the stem (the clip name) is what clips regroup by.
  return clip.substr(0, md2::kFrameNameSize - d.size()) + d;
}

// Every baked frame in clip order, named <clip>NNN, and the clips over them at the output rate.
std::vector<md2::FloatFrame> flipbook(const md2::Model& m, const Baked& baked, double frame_ms,
                                      std::vector<md2::Clip>& flip) {
  std::vector<md2::FloatFrame> frames;
  frames.reserve(baked.total);
  for (const md2::BakedClip& b : baked.clips) {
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
  return frames;
}

md2::Model baked_md2(const md2::Model& m, const std::vector<md2::FloatFrame>& frames) {
  md2::Model out = m;  // skins, st, triangles and glcmds kept
  out.frames.clear();
  for (const md2::FloatFrame& f : frames) out.frames.push_back(md2::quantize_frame(f.name, f.positions, f.normals));
  return out;
}

// The weapon's baked MD2 beside the body's: weapon_baked.md2 (w_railgun_baked.md2 for a VWep),
// or <body>_weapon.md2 when -o already took that name.
fs::path weapon_md2_path(const fs::path& body, const Weapon& w) {
  const fs::path dir = body.has_parent_path() ? body.parent_path() : fs::path(".");
  const fs::path named = dir / (fs::path(model_path(w.input)).stem().string() + "_baked.md2");
  return named.filename() == body.filename() ? dir / (body.stem().string() + "_weapon.md2") : named;
}

}  // namespace

int write_flipbook(const BakeOptions& o, const BakeParts& p, double frame_ms, const std::string& stem,
                   const fs::path& out, const Context& ctx, std::vector<fs::path>& outputs) {
  std::vector<md2::Clip> flip, unused;
  const std::vector<md2::FloatFrame> frames = flipbook(p.body, p.baked, frame_ms, flip);
  std::vector<md2::FloatFrame> weapon_frames;
  if (p.weapon) weapon_frames = flipbook(p.weapon->model(), follow(p.baked, p.weapon->model()), frame_ms, unused);
  OutputSet set(ctx);
  if (o.format == "md2") {
    if (!set.put(out, md2::encode(baked_md2(p.body, frames)))) return kExitCannotWrite;
    if (p.weapon && !set.put(weapon_md2_path(out, *p.weapon), md2::encode(baked_md2(p.weapon->model(), weapon_frames))))
      return kExitCannotWrite;
  } else {
    md2::GltfOptions go;
    go.scale = o.scale;
    go.interpolation = md2::Interpolation::step;  // a flipbook: every frame is real geometry
    go.name = stem;
    go.generator = std::string("md2tool ") + MD2TOOL_VERSION;
    std::vector<md2::GltfMesh> meshes = {{&p.body, frames, p.skins, stem, {}, {}}};
    std::vector<md2::GltfSkin> all = p.skins;
    if (p.weapon) {
      meshes.push_back({&p.weapon->model(), weapon_frames, p.weapon->skins, "weapon", {}, {}});
      all.insert(all.end(), p.weapon->skins.begin(), p.weapon->skins.end());
    }
    name_gltf_files(out, all.size(), go);
    const md2::GltfOutput g = md2::write_gltf_meshes(meshes, flip, go);
    for (const OutFile& f : gltf_files(out, go, g, all))
      if (!set.put(f.path, f.pieces)) return kExitCannotWrite;
  }
  outputs = set.written();
  return kExitOk;
}

int write_vat_parts(const BakeOptions& o, const BakeParts& p, double frame_ms, const fs::path& dir,
                    const std::string& prefix, const Context& ctx, std::vector<fs::path>& outputs) {
  const VatArgs args{o.vat_mode, o.vat_format, o.vat_max_width, o.scale};
  const auto total = static_cast<uint32_t>(std::min<std::size_t>(p.baked.total, UINT32_MAX));
  for (const md2::Model* m : {&p.body, p.weapon ? &p.weapon->model() : nullptr})  // before baking: it can be huge
    if (m && !vat_fits(md2::vat_layout(m->num_xyz, total, o.vat_max_width), dir / (prefix + "_pos"), ctx))
      return kExitUsage;
  std::vector<VatFile> files;
  std::vector<md2::Clip> flip, weapon_flip;
  const std::vector<md2::FloatFrame> frames = flipbook(p.body, p.baked, frame_ms, flip);
  if (const int s = make_vat_files(args, {p.body, frames, flip, p.skins, prefix}, dir, prefix, ctx, files);
      s != kExitOk)
    return s;
  if (p.weapon) {
    const md2::Model& w = p.weapon->model();
    const std::vector<md2::FloatFrame> wf = flipbook(w, follow(p.baked, w), frame_ms, weapon_flip);
    if (const int s =
            make_vat_files(args, {w, wf, weapon_flip, p.weapon->skins, "weapon"}, dir, prefix + "_weapon", ctx, files);
        s != kExitOk)
      return s;
  }
  std::error_code ec;
  fs::create_directories(dir, ec);  // only now: a refused bake leaves no folder behind
  OutputSet set(ctx);
  for (const VatFile& f : files)
    if (!set.put(f.path, f.bytes)) return kExitCannotWrite;
  outputs = set.written();
  return kExitOk;
}

}  // namespace md2tool
