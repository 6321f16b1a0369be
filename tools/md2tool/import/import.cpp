// convert's reverse direction: a glTF or an OBJ sequence -> MD2, with its skin (PCX in the
// palette, or PNG/TGA for the source ports that load them) written beside it. The engines'
// limits are judged on the finished file before anything is written: what no engine loads is
// refused, what only some load is a warning naming the others (an error with --strict).
#include <cstdio>
#include <ostream>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "base/report.hpp"
#include "base/verdicts.hpp"
#include "import_fit.hpp"
#include "import_in.hpp"
#include "inputs/gamefs.hpp"
#include "inputs/inputs.hpp"
#include "options/convert.hpp"
#include "outputs/files.hpp"
#include "resolve/skin_images.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

struct Skin {
  std::string name;  // as the MD2 stores it
  fs::path file;     // written beside the .md2
  std::vector<std::byte> bytes;
  int32_t width = 256, height = 256;
};

std::string skin_format(const ConvertOptions& o) {
  if (!o.skin_format.empty()) return o.skin_format;
  const std::string ext = fs::path(o.skin_path).extension().string();
  return ext == ".png" ? "png" : ext == ".tga" ? "tga" : "pcx";
}

// --skin-path, else the output's path from its models/ or players/ folder on (as the engine
// names files from the game folder), with the output's stem and the format's extension.
std::string skin_name(const ConvertOptions& o, const fs::path& out) {
  if (!o.skin_path.empty()) return o.skin_path;
  const std::string file = out.stem().string() + "." + skin_format(o);
  const fs::path abs = fs::absolute(out).lexically_normal().parent_path();
  fs::path from;
  bool found = false;
  for (const fs::path& part : abs) {
    if (part == "models" || part == "players") found = true, from.clear();
    if (found) from /= part;
  }
  return found ? (from / file).generic_string() : file;
}

std::vector<std::byte> encode_skin(const ConvertOptions& o, const md2::RgbaImage& image, const md2::Palette& palette) {
  const std::string f = skin_format(o);
  if (f == "png") return md2::encode_png(image);
  if (f == "tga") return md2::encode_tga(image);
  return md2::encode_pcx(md2::quantize_to_palette(image, palette, o.dither));
}

bool parse_size(const std::string& s, int32_t& w, int32_t& h) {
  unsigned a = 0, b = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%u%c%u%c", &a, &x, &b, &extra) != 3 || (x != 'x' && x != 'X')) return false;
  if (a < 1 || b < 1 || a > md2::kMaxImageSize || b > md2::kMaxImageSize) return false;
  w = static_cast<int32_t>(a), h = static_cast<int32_t>(b);
  return true;
}

// A flat grey skin for a source without a texture: the software renderers (id's ref_soft,
// Yamagi's soft) draw nothing for a model with no skin (R_AliasSetupSkin: NULL skin found).
md2::RgbaImage plain_skin(const Skin& skin) {
  md2::RgbaImage img{static_cast<uint32_t>(skin.width), static_cast<uint32_t>(skin.height), {}};
  img.pixels.assign(std::size_t{img.width} * img.height * 4, 160);
  for (std::size_t i = 3; i < img.pixels.size(); i += 4) img.pixels[i] = 255;
  return img;
}

// The skin from the source's base colour texture, or a plain one (a warning) when it has none
// or it cannot be decoded. Returns the diagnostics to report.
std::vector<md2::Diagnostic> make_skin(const ConvertOptions& o, const md2::ImportedMesh& m, const fs::path& out,
                                       const md2::Palette& palette, const FitPlan& plan, JobStats* stats, Skin& skin) {
  if (!o.skin_size.empty()) parse_size(o.skin_size, skin.width, skin.height);
  std::vector<md2::Diagnostic> diags;
  const md2::ImageResult img =
      m.image.empty() ? md2::ImageResult{} : md2::decode_image(m.image, &md2::quake2_palette());
  if (!m.image.empty() && !img.image) {
    md2::Diagnostic d = *img.error;
    d.severity = md2::Severity::warning;
    diags.push_back(d);
  }
  md2::RgbaImage rgba;
  if (img.image) {
    rgba = *img.image;
    if (o.skin_size.empty()) {  // the texture's size, fitted to the engines (--skin-size wins)
      skin.width = static_cast<int32_t>(rgba.width), skin.height = static_cast<int32_t>(rgba.height);
      if (auto d = fit_skin_size(skin.width, skin.height, plan, stats)) diags.push_back(*d);
    }
    if (rgba.width != static_cast<uint32_t>(skin.width) || rgba.height != static_cast<uint32_t>(skin.height))
      rgba = md2::resize_image(rgba, static_cast<uint32_t>(skin.width), static_cast<uint32_t>(skin.height));
  } else {
    if (o.skin_size.empty()) skin.width = skin.height = 64;
    rgba = plain_skin(skin);
    diags.push_back({md2::Code::IMPORT_SKIN_PLAIN,
                     md2::Severity::warning,
                     0,
                     {std::to_string(skin.width), std::to_string(skin.height)}});
  }
  skin.name = skin_name(o, out);
  skin.file = out.parent_path() / fs::path(skin.name).filename();
  skin.bytes = encode_skin(o, rgba, palette);
  return diags;
}

// The atlas at about the size the skin will have: the largest power of two within the engines'
// skin limits (512 for 640x480), so its gutters and swatches survive the fitting's resampling.
md2::AtlasOptions atlas_options(const FitPlan& plan) {
  md2::AtlasOptions a;
  const int32_t side = plan.on ? std::max(plan.limits.max_skin_width, plan.limits.max_skin_height) : 2048;
  while (a.max_side > 64 && static_cast<int64_t>(a.max_side) > side) a.max_side /= 2;
  return a;
}

// The import fitted to the engines (frames checked, mesh simplified, skin sized) and laid out
// as an MD2; nullopt with the reason in `diags`.
std::optional<md2::Model> fitted_model(const ConvertOptions& o, ImportSource& src, const fs::path& out,
                                       const md2::Palette& palette, const FitPlan& plan, Context& ctx, Skin& skin,
                                       std::vector<md2::Diagnostic>& diags) {
  if (!src.result.mesh) return std::nullopt;
  md2::ImportedMesh& mesh = *src.result.mesh;
  const std::vector<md2::Diagnostic> atlas = md2::atlas_materials(mesh, atlas_options(plan));  // one skin
  diags.insert(diags.end(), mesh.notes.begin(), mesh.notes.end());
  diags.insert(diags.end(), atlas.begin(), atlas.end());
  if (auto d = check_frames(mesh, plan)) {
    diags.push_back(*d);
    return std::nullopt;
  }
  const std::vector<md2::Diagnostic> f = fit_mesh(mesh, plan, ctx.stats);
  diags.insert(diags.end(), f.begin(), f.end());
  if (has_error(f)) return std::nullopt;
  const std::vector<md2::Diagnostic> s = make_skin(o, mesh, out, palette, plan, ctx.stats, skin);
  diags.insert(diags.end(), s.begin(), s.end());
  md2::BuildResult b = md2::build_model(mesh, {skin.width, skin.height, skin.bytes.empty() ? "" : skin.name});
  diags.insert(diags.end(), b.diagnostics.begin(), b.diagnostics.end());
  if (b.model && skin.name.size() >= md2::kSkinNameSize) {
    diags.push_back(md2::diagnostic(md2::Code::IMPORT_OVER_LIMIT, 0,
                                    {"the skin name's length", std::to_string(skin.name.size()), "63"}));
    return std::nullopt;
  }
  return std::move(b.model);
}

md2::ImportOptions import_options(const ConvertOptions& o) {
  md2::ImportOptions io;
  io.scale = o.scale;
  io.fps = o.fps;
  io.sample = o.sample == "keys" ? md2::SampleMode::keys : md2::SampleMode::fps;
  io.mesh = o.mesh;
  io.merge_animations = o.merge_animations == "all"    ? md2::AnimationMerge::all
                        : o.merge_animations == "stem" ? md2::AnimationMerge::stem
                                                       : md2::AnimationMerge::none;
  return io;
}

void report(const std::string& name, const fs::path& out, const md2::Model& m, const Skin& skin,
            const ImportSource& src, const Context& ctx) {
  ctx.err << name << " -> " << out.string() << ": " << src.files.size() << " files read; " << m.num_xyz << " vertices, "
          << m.st.size() << " st, " << m.tris.size() << " triangles, " << m.frames.size() << " frames, "
          << md2::make_clips(m, md2::ClipMode::automatic).size() << " clips, " << m.glcmds.size() << " glcmds; skin "
          << (skin.bytes.empty()
                  ? std::string("none")
                  : skin.name + " (" + std::to_string(skin.width) + "x" + std::to_string(skin.height) + ")")
          << '\n';
}

// A part's clip name when it has one clip: a glTF file's stem (idle.glb -> idle); an OBJ
// sequence's own name (its files' stem less _NNNN) already is.
std::string part_stem(const Input& in) { return in.file.extension() == ".obj" ? "" : in.file.stem().string(); }

// -o X.md2 of several inputs: the files joined to the first read one by one, each one's
// diagnostics reported under its own name, then merged (one mesh, their clips in order). False
// when a part could not be read or imported, or the parts are not one mesh.
bool join_parts(const ConvertOptions& o, const Input& input, const md2::ImportOptions& io, ImportSource& src,
                Context& ctx) {
  if (input.joined.empty() || !src.result.mesh) return true;
  std::vector<md2::ImportPart> parts;
  parts.push_back({std::move(*src.result.mesh), input.name, part_stem(input)});
  src.result.mesh.reset();
  for (const Input& in : input.joined) {
    ImportSource more = read_import(in.file, io);
    src.bytes_in += more.bytes_in;
    src.files.insert(src.files.end(), more.files.begin(), more.files.end());
    if (!more.read_error.empty()) {
      report_code(ctx.err, in.name, CliCode::IO_READ) << more.read_error << '\n';
      return false;
    }
    promote(more.result.diagnostics, o.strict);
    report_diagnostics(ctx, in.name, more.result.diagnostics);
    if (!more.result.mesh || has_error(more.result.diagnostics)) return false;
    parts.push_back({std::move(*more.result.mesh), in.name, part_stem(in)});
  }
  md2::ImportResult merged = md2::merge_imports(std::move(parts));
  src.result.mesh = std::move(merged.mesh);
  src.result.diagnostics.insert(src.result.diagnostics.end(), merged.diagnostics.begin(), merged.diagnostics.end());
  return true;
}

}  // namespace

bool valid_skin_size(const std::string& s) {
  int32_t w = 0, h = 0;
  return s.empty() || parse_size(s, w, h);
}

int convert_to_md2(const ConvertOptions& o, const Input& input, const fs::path& out, Context& ctx) {
  const md2::ImportOptions io = import_options(o);
  ImportSource src = read_import(input.file, io);
  if (!src.read_error.empty()) {
    report_code(ctx.err, input.name, CliCode::IO_READ) << src.read_error << '\n';
    return kExitBadInput;
  }
  const bool joined = join_parts(o, input, io, src, ctx);
  if (ctx.stats) ctx.stats->bytes_in += src.bytes_in;
  if (!joined) return kExitBadInput;
  // The one palette resolver the MD2 direction uses (resolve/skin_images.cpp): --palette, then the game
  // folder's colormap.pcx, in its PAKs too.
  const GameDir game = o.game_dir.empty() ? GameDir{} : find_game_dir(input, md2::Model{}, o.game_dir, ctx);
  const std::optional<md2::Palette> palette =
      skin_format(o) == "pcx" ? engine_palette({o.skins, o.game_dir, o.strict, &o.palette}, game, ctx)
                              : md2::quake2_palette();
  if (!palette) return kExitBadInput;
  const FitPlan plan = fit_plan(o);
  std::vector<md2::Diagnostic> diags = src.result.diagnostics;
  Skin skin;
  const std::optional<md2::Model> model = fitted_model(o, src, out, *palette, plan, ctx, skin, diags);
  const std::vector<std::byte> bytes = model ? md2::encode(*model) : std::vector<std::byte>{};
  if (model) {
    const std::vector<md2::Diagnostic> j = judge(bytes, o.strict, plan);
    diags.insert(diags.end(), j.begin(), j.end());
  }
  promote(diags, o.strict);
  report_diagnostics(ctx, input.name, diags);  // counts the warnings too
  if (!model || has_error(diags)) return kExitBadInput;
  if (!skin.bytes.empty() && fs::absolute(skin.file).lexically_normal() == fs::absolute(out).lexically_normal()) {
    report_code(ctx.err, input.name, CliCode::USAGE)
        << "the skin " << skin.file.string() << " would overwrite the MD2\n";
    return kExitUsage;
  }
  // -o names a game path (models/x/tris.md2, its skin beside it): its folders are made.
  if (!make_parent_folder(out, ctx)) return kExitCannotWrite;
  OutputSet set(ctx);
  if (!skin.bytes.empty() && !set.put(skin.file, skin.bytes)) return kExitCannotWrite;
  if (!set.put(out, bytes)) return kExitCannotWrite;
  if (ctx.verbosity > 0) report(input.name, out, *model, skin, src, ctx);
  return kExitOk;
}

}  // namespace md2tool
