#include "skin_images.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <optional>
#include <ostream>
#include <utility>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/imageio.hpp"
#include "base/io.hpp"
#include "base/report.hpp"
#include "inputs/inputs.hpp"
#include "inputs/player.hpp"
#include "skins.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

constexpr uint64_t kMaxImageFile = uint64_t{64} << 20;

}  // namespace

namespace {

// The palette for a PCX that has none, found once per model on first need: --palette, else the
// game folder's pics/colormap.pcx, else the built-in Quake 2 palette. A --palette that is not
// one fails the input; a broken colormap.pcx is skipped with a warning (an error with --strict).
struct Fallback {
  bool resolved = false, ok = true;
  md2::Palette palette{};
  std::string source;
};

bool try_palette(const FileRef& file, bool asked, const SkinArgs& args, const Context& ctx, Fallback& fb) {
  ReadResult in = read_ref(file, kMaxImageFile);
  md2::PaletteResult p = in.error.empty() ? md2::parse_palette(in.bytes) : md2::PaletteResult{};
  if (p.palette) {
    fb.palette = *p.palette;
    fb.source = "the palette of " + file.shown;
    return true;
  }
  md2::Diagnostic d = p.error ? *p.error : md2::Diagnostic{md2::Code::PALETTE_BAD, md2::Severity::error, 0, {in.error}};
  if (!asked) d.severity = md2::Severity::warning;
  std::vector<md2::Diagnostic> diags = {d};
  promote(diags, args.strict);
  report_diagnostics(ctx, file.shown, diags);
  fb.ok = !has_error(diags);
  return false;
}

void resolve_fallback(const SkinArgs& args, const GameDir& game, const Context& ctx, Fallback& fb) {
  if (fb.resolved) return;
  fb.resolved = true;
  if (args.palette && !args.palette->empty() && (try_palette(disk_ref(*args.palette), true, args, ctx, fb) || !fb.ok))
    return;
  if (auto f = game.find("pics/colormap.pcx"); f && (try_palette(*f, false, args, ctx, fb) || !fb.ok)) return;
  fb.palette = md2::quake2_palette();
  fb.source = "the built-in Quake 2 palette";
}

}  // namespace

std::optional<md2::Palette> engine_palette(const SkinArgs& args, const GameDir& game, const Context& ctx) {
  Fallback fb;
  resolve_fallback(args, game, ctx, fb);
  if (!fb.ok) return std::nullopt;
  return fb.palette;
}

namespace {

// TIFF, DDS, EXR, WebP, PSD and HDR (needs_imageio) go to OpenImageIO (loaded now, on first
// need), so that float images all take one linear-to-sRGB path. Without the module, PSD and HDR
// fall back to stb; `unavailable` is set, with the reason printed, when stb cannot read the file
// either. IMAGE_UNSUPPORTED only when neither reads it.
md2::ImageResult decode_with_imageio(std::span<const std::byte> bytes, const FileRef& file, const Context& ctx,
                                     bool& unavailable) {
  std::string why;
  const ImageIo* io = ImageIo::get(why);
  md2::ImageResult stb;
  if (!io) {
    stb = md2::decode_image(bytes);
    if (stb.image) return stb;
    report_code(ctx.err, file.shown, CliCode::IMAGEIO_UNAVAILABLE) << why << '\n';
    unavailable = true;
    return stb;
  }
  md2::RgbaImage img;
  why = io->decode(bytes, img);
  if (!why.empty()) {
    stb.error = md2::diagnostic(md2::Code::IMAGE_UNSUPPORTED, 0, {io->library() + " cannot read it (" + why + ")"});
    return stb;
  }
  if (ctx.verbosity > 0) ctx.err << file.shown << ": read with " << io->library() << '\n';
  return {std::move(img), std::nullopt, {}};
}

// `decode(palette)` (an ImageResult or an IndexedResult), again with the engine's palette when
// a PCX has none of its own (decode(nullptr) said IMAGE_PCX_NO_PALETTE).
template <typename Decode>
auto with_engine_palette(Decode decode, const SkinArgs& args, const GameDir& game, const Context& ctx, Fallback& fb) {
  auto img = decode(nullptr);
  if (img.image || !img.error || img.error->code != md2::Code::IMAGE_PCX_NO_PALETTE) return img;
  resolve_fallback(args, game, ctx, fb);
  if (!fb.ok) return img;
  img = decode(&fb.palette);
  if (img.image) img.notes.push_back({md2::Code::IMAGE_PCX_FALLBACK_PALETTE, md2::Severity::note, 0, {fb.source}});
  return img;
}

// One image decoded, with the engine's palette when a PCX has none of its own.
md2::ImageResult decode_skin(std::span<const std::byte> bytes, const FileRef& file, const SkinArgs& args,
                             const GameDir& game, const Context& ctx, Fallback& fb, bool& unavailable) {
  if (needs_imageio(bytes)) return decode_with_imageio(bytes, file, ctx, unavailable);
  return with_engine_palette([&](const md2::Palette* p) { return md2::decode_image(bytes, p); }, args, game, ctx, fb);
}

// A PCX decoded as its indices (it goes on to a palette PNG as it is), with the engine's
// palette when it has none of its own, as decode_skin does.
md2::IndexedResult decode_pcx_skin(std::span<const std::byte> bytes, const SkinArgs& args, const GameDir& game,
                                   const Context& ctx, Fallback& fb) {
  return with_engine_palette([&](const md2::Palette* p) { return md2::decode_pcx_indexed(bytes, p); }, args, game, ctx,
                             fb);
}

// A decoded skin: a PCX as its indices, anything else as RGBA.
struct SkinImage {
  std::optional<md2::IndexedImage> indexed;
  std::optional<md2::RgbaImage> rgba;
  bool empty() const { return !indexed && !rgba; }
  std::array<uint32_t, 2> size() const {
    return indexed ? std::array{indexed->width, indexed->height} : std::array{rgba->width, rgba->height};
  }
  std::vector<std::byte> png() const { return indexed ? md2::encode_palette_png(*indexed) : md2::encode_png(*rgba); }
};

// A decoded skin on its way to PNG: encoded as soon as it is decoded (so the next skin's
// decode reuses its memory: on a virtual machine a fresh page costs microseconds), except a
// player folder's image of another shape than the skin, which waits for drop_pictures.
struct SkinPng {
  const FoundSkin* found = nullptr;
  std::string size;  // "WxH", for -v
  std::vector<std::byte> png;
  std::optional<SkinImage> waiting;
  bool shaped = false;  // a player folder's image of the skin's shape (md2::skin_shaped)
};

// A player folder's images of another shape than the skin are pictures (a screenshot, artwork),
// dropped with a note when md2::pictures_to_drop says so.
void drop_pictures(std::vector<SkinPng>& skins, const Context& ctx) {
  std::vector<bool> shaped;
  for (const SkinPng& s : skins) shaped.push_back(s.shaped);
  const std::vector<bool> drop = md2::pictures_to_drop(shaped);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < skins.size(); ++i) {
    SkinPng& s = skins[i];
    if (s.waiting && drop[i]) {
      const auto [sw, sh] = *s.found->aspect_of;
      if (ctx.verbosity >= 0)
        report_code(ctx.err, s.found->file.shown, CliCode::PLAYER_IMAGE_SKIPPED)
            << s.size << " is not the shape of the model's " << sw << "x" << sh
            << " skin: a picture, not a skin or a variant\n";
      continue;
    }
    if (s.waiting) s.png = s.waiting->png(), s.waiting.reset();
    if (kept != i) skins[kept] = std::move(s);
    ++kept;
  }
  skins.resize(kept);
}

// A decode's notes and error reported: kExitOk, or kExitBadInput at an error.
template <typename Result>
int report_decode(const Result& r, const std::string& where, const SkinArgs& args, const Context& ctx) {
  std::vector<md2::Diagnostic> d = r.notes;
  if (r.error) d.push_back(*r.error);
  promote(d, args.strict);
  report_diagnostics(ctx, where, d);
  return has_error(d) ? kExitBadInput : kExitOk;
}

// One found skin read and decoded: kExitOk with `img` (empty when it is skipped with a
// warning), or the convert's exit code.
int read_skin(const FileRef& file, const SkinArgs& args, const GameDir& game, const Context& ctx, Fallback& fallback,
              SkinImage& img) {
  const std::string& where = file.shown;
  ReadResult in = read_ref(file, kMaxImageFile);
  if (!in.error.empty()) {
    report_code(ctx.err, where, CliCode::SKIN_UNREADABLE, {}, args.strict) << in.error << '\n';
    if (ctx.stats && !args.strict) ++ctx.stats->warnings;
    return args.strict ? kExitBadInput : kExitOk;
  }
  if (md2::is_pcx(in.bytes)) {
    md2::IndexedResult r = decode_pcx_skin(in.bytes, args, game, ctx, fallback);
    if (!fallback.ok) return kExitBadInput;
    if (const int s = report_decode(r, where, args, ctx); s != kExitOk) return s;
    img.indexed = std::move(r.image);
    return kExitOk;
  }
  bool unavailable = false;
  md2::ImageResult r = decode_skin(in.bytes, file, args, game, ctx, fallback, unavailable);
  if (unavailable) {
    if (ctx.stats) ctx.stats->unavailable_here = true;
    return kExitUnavailable;
  }
  if (!fallback.ok) return kExitBadInput;
  if (const int s = report_decode(r, where, args, ctx); s != kExitOk) return s;
  img.rgba = std::move(r.image);
  return kExitOk;
}

// A player skin of another shape than the skin, whose stem has other files: the file
// md2::stem_skin_choice takes becomes `f.file` (and `img`), the picture it replaces `f.picture`,
// with a note. The others are decoded only here, when the first is not the skin.
int pick_stem_file(FoundSkin& f, const SkinArgs& args, const GameDir& game, const Context& ctx, Fallback& fallback,
                   SkinImage& img) {
  std::vector<std::string> names = {f.file.filename()};
  std::vector<std::array<uint32_t, 2>> sizes = {img.size()};
  std::vector<SkinImage> images;
  std::vector<const FileRef*> files;
  for (const FileRef& other : f.same_stem) {
    SkinImage o;
    if (const int s = read_skin(other, args, game, ctx, fallback, o); s != kExitOk) return s;
    if (o.empty()) continue;
    names.push_back(other.filename()), sizes.push_back(o.size());
    images.push_back(std::move(o)), files.push_back(&other);
  }
  const uint32_t k = md2::stem_skin_choice(names, sizes, *f.aspect_of);
  if (k == 0) return kExitOk;
  const auto [sw, sh] = *f.aspect_of;
  if (ctx.verbosity >= 0)
    report_code(ctx.err, f.file.shown, CliCode::PLAYER_IMAGE_SKIPPED)
        << sizes[0][0] << "x" << sizes[0][1] << " is not the shape of the model's " << sw << "x" << sh
        << " skin: a picture named like the skin " << f.name << ", whose skin is " << files[k - 1]->filename()
        << " (q2pro would load the picture in its place)\n";
  f.picture = std::exchange(f.file, *files[k - 1]);
  img = std::move(images[k - 1]);
  return kExitOk;
}

}  // namespace

int load_skins(std::vector<FoundSkin>& found, const SkinArgs& args, const GameDir& game, const std::string& model_file,
               const Context& ctx, std::vector<md2::GltfSkin>& skins) {
  Fallback fallback;
  std::vector<SkinPng> loaded;
  for (FoundSkin& f : found) {
    SkinImage img;
    if (const int s = read_skin(f.file, args, game, ctx, fallback, img); s != kExitOk) return s;
    if (img.empty()) continue;
    if (f.aspect_of && !f.same_stem.empty() && !md2::skin_shaped(img.size()[0], img.size()[1], *f.aspect_of))
      if (const int s = pick_stem_file(f, args, game, ctx, fallback, img); s != kExitOk) return s;
    SkinPng& p = loaded.emplace_back();
    p.found = &f;
    const auto [w, h] = img.size();
    p.size = std::to_string(w) + "x" + std::to_string(h);
    p.shaped = f.aspect_of && md2::skin_shaped(w, h, *f.aspect_of);
    if (f.aspect_of && !p.shaped)
      p.waiting = std::move(img);
    else
      p.png = img.png();
  }
  drop_pictures(loaded, ctx);
  for (SkinPng& p : loaded) {
    skins.push_back({p.found->name, std::move(p.png)});
    if (ctx.verbosity > 0)
      ctx.err << model_file << ": skin " << p.found->name << " from " << p.found->file.shown << " (" << p.size << ")\n";
  }
  return kExitOk;
}

GameDir model_game_dir(const SkinArgs& args, const Input& model, const md2::Model& m, const Context& ctx) {
  GameDir game = find_game_dir(model, m, args.game_dir, ctx);
  if (ctx.verbosity > 0)
    ctx.err << model.name << ": game folder " << (game.empty() ? "none found" : game.shown + " (" + game.reason + ")")
            << '\n';
  return game;
}

int finish_skins(const SkinArgs& args, const std::string& model_file, std::vector<md2::Diagnostic> diags, bool none,
                 const Context& ctx) {
  if (none) diags.push_back(md2::diagnostic(md2::Code::SKIN_NONE, md2::field::num_skins));
  promote(diags, args.strict);
  report_diagnostics(ctx, model_file, diags);
  return has_error(diags) ? kExitBadInput : kExitOk;
}

// The other files of a skin's stem, left out: the source ports show the first in their order
// (png, jpg, tga, then pcx, as q2pro), unless that one was a picture named like the skin.
static void note_left_out(const PlayerFolder& p, const std::vector<FoundSkin>& found, const Context& ctx) {
  if (ctx.verbosity < 0) return;
  for (const FileRef& f : p.left_out) {
    const auto kept = std::find_if(found.begin(), found.end(), [&](const FoundSkin& s) {
      return md2::ascii_lower(s.file.stem()) == md2::ascii_lower(f.stem());
    });
    if (kept != found.end() && kept->file.identity() == f.identity()) continue;  // it is the skin now
    const bool picked = kept != found.end() && kept->picture;
    report_code(ctx.err, f.shown, CliCode::PLAYER_IMAGE_SKIPPED)
        << "another file of the skin " << f.stem() << ": " << (picked ? "md2tool shows " : "the source ports show ")
        << (kept == found.end() ? std::string("another") : kept->file.filename())
        << (picked ? ", the one of the skin's shape\n" : " (png, jpg, tga, then pcx, as q2pro; docs/gltf.md)\n");
  }
}

int resolve_skins(const SkinArgs& args, const Input& model, const md2::DecodeResult& decoded, const Context& ctx,
                  std::vector<md2::GltfSkin>& skins, SkinLookup* found) {
  const GameDir game = model_game_dir(args, model, *decoded.model, ctx);
  SkinLookup lookup;
  if (!args.files.empty()) {
    for (const std::string& s : args.files)
      lookup.skins.push_back({disk_ref(s), fs::path(s).stem().string(), {}, {}, {}});
  } else if (model.player) {
    lookup = player_skins(*decoded.model, *model.player);
  } else {
    lookup = find_skins(*decoded.model, decoded.header, model, model_folder(model), game);
  }
  const int loaded = load_skins(lookup.skins, args, game, model.name, ctx, skins);
  if (model.player && args.files.empty() && loaded == kExitOk) note_left_out(*model.player, lookup.skins, ctx);
  if (found) *found = lookup;
  if (loaded != kExitOk) return loaded;
  return finish_skins(args, model.name, std::move(lookup.diagnostics), skins.empty(), ctx);
}

int resolve_weapon_skins(const SkinArgs& args, const Input& weapon, const md2::DecodeResult& decoded,
                         const PlayerFolder& player, const Context& ctx, std::vector<md2::GltfSkin>& skins) {
  const GameDir game = find_game_dir(weapon, *decoded.model, args.game_dir, ctx);
  SkinLookup lookup;
  // A VWep (w_railgun.md2) wears its own image, weapon.md2 (and a VWep without one) weapon.*.
  const std::string file = fs::path(model_path(weapon)).filename().string();
  if (const auto f = md2::player_weapon_skin(player.files, filenames(player.listing), file))
    lookup.skins.push_back({player.listing[*f], player.listing[*f].stem(), {}, {}, {}});
  else
    lookup = find_skins(*decoded.model, decoded.header, weapon, model_folder(weapon), game);
  if (const int s = load_skins(lookup.skins, args, game, weapon.name, ctx, skins); s != kExitOk) return s;
  return finish_skins(args, weapon.name, std::move(lookup.diagnostics), skins.empty(), ctx);
}

}  // namespace md2tool
