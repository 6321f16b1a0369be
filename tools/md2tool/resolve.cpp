// Clips and skins for the commands that write models (convert, bake-frames).
#include <filesystem>
#include <ostream>

#include "cli.hpp"
#include "commands.hpp"
#include "io.hpp"
#include "skins.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

constexpr uint64_t kMaxImageFile = uint64_t{64} << 20;
constexpr uint64_t kMaxClipsFile = uint64_t{1} << 20;

void promote(std::vector<md2::Diagnostic>& diags, bool strict) {
  if (!strict) return;
  for (md2::Diagnostic& d : diags)
    if (d.severity == md2::Severity::warning) d.severity = md2::Severity::error;
}

bool has_error(const std::vector<md2::Diagnostic>& diags) {
  for (const md2::Diagnostic& d : diags)
    if (d.severity == md2::Severity::error) return true;
  return false;
}

}  // namespace

bool is_clip_mode(const std::string& s) {
  for (const std::string& m : clip_mode_names())
    if (s == m) return true;
  return false;
}

bool resolve_clips(const std::string& clips, float fps, const md2::Model& m, const Context& ctx,
                   std::vector<md2::Clip>& out) {
  if (is_clip_mode(clips)) {
    out = md2::make_clips(m, parse_clip_mode(clips));
    for (md2::Clip& c : out) c.fps = fps;
    return true;
  }
  ReadResult in = read_file(clips, kMaxClipsFile);
  if (!in.error.empty()) {
    ctx.err << clips << ": error[IO_READ]: " << in.error << '\n';
    return false;
  }
  const std::string text(reinterpret_cast<const char*>(in.bytes.data()), in.bytes.size());
  md2::ClipsFileResult parsed = md2::parse_clips_file(text, static_cast<uint32_t>(m.frames.size()));
  report_diagnostics(ctx, clips, parsed.diagnostics);
  if (has_error(parsed.diagnostics)) return false;
  out = std::move(parsed.clips);
  return true;
}

bool resolve_skins(const SkinArgs& args, const Input& model, const md2::DecodeResult& decoded,
                   const Context& ctx, std::vector<md2::GltfSkin>& skins) {
  const std::string& model_file = model.name;
  std::vector<FoundSkin> found;
  std::vector<md2::Diagnostic> skin_diags;
  if (!args.files.empty()) {
    for (const std::string& s : args.files) found.push_back({s, fs::path(s).stem().string()});
  } else {
    SkinLookup lookup = model.pak ? find_skins_in_pak(*decoded.model, decoded.header, model.pak->index, model.entry->name, model.file)
                                  : find_skins(*decoded.model, decoded.header, {model.file, args.game_dir});
    found = std::move(lookup.skins);
    skin_diags = std::move(lookup.diagnostics);
  }
  std::vector<std::string> found_paths;  // beside skins: where each came from
  for (const FoundSkin& f : found) {
    const std::string where = f.entry ? model.pak->shown + ":" + f.entry->name : f.path.string();
    // The same file named twice is decoded once (the writer then shares the image).
    bool again = false;
    for (std::size_t k = 0; k < skins.size() && !again; ++k)
      if (found_paths[k] == where) {
        skins.push_back({f.name, skins[k].png});
        found_paths.push_back(where);
        again = true;
      }
    if (again) continue;
    ReadResult in = f.entry ? read_range(f.path, f.entry->offset, f.entry->length, kMaxImageFile) : read_file(f.path, kMaxImageFile);
    if (!in.error.empty()) {
      ctx.err << where << ": " << (args.strict ? "error" : "warning") << "[IO_READ]: " << in.error << '\n';
      if (ctx.stats && !args.strict) ++ctx.stats->warnings;
      if (args.strict) return false;
      continue;
    }
    md2::ImageResult img = md2::decode_image(in.bytes);
    if (!img.image) {
      std::vector<md2::Diagnostic> d = {*img.error};
      promote(d, args.strict);
      report_diagnostics(ctx, where, d);
      if (has_error(d)) return false;
      continue;
    }
    skins.push_back({f.name, md2::encode_png(*img.image)});
    found_paths.push_back(where);
    if (ctx.verbosity > 0)
      ctx.err << model_file << ": skin " << where << " (" << img.image->width << "x" << img.image->height << ")\n";
  }
  if (skins.empty())
    skin_diags.push_back({md2::Code::SKIN_NONE, md2::code_info(md2::Code::SKIN_NONE).severity, md2::field::num_skins, {}});
  promote(skin_diags, args.strict);
  report_diagnostics(ctx, model_file, skin_diags);
  return !has_error(skin_diags);
}

bool OutputSet::put(const fs::path& path, std::span<const std::span<const std::byte>> pieces) {
  if (std::string e = write_file_atomic(path, pieces, ctx_.max_output); !e.empty()) {
    ctx_.err << path.string() << ": error[IO_WRITE]: " << e << '\n';
    std::error_code ignored;
    for (const fs::path& w : written_) fs::remove(w, ignored);
    written_.clear();
    return false;
  }
  written_.push_back(path);
  if (ctx_.stats) {
    for (const auto& piece : pieces) ctx_.stats->bytes_out += piece.size();
    ctx_.stats->outputs.push_back(path.generic_string());
  }
  return true;
}

bool OutputSet::put(const fs::path& path, std::span<const std::byte> bytes) {
  const std::span<const std::byte> one[] = {bytes};
  return put(path, one);
}

void name_gltf_files(const fs::path& out, std::size_t skins, md2::GltfOptions& g) {
  g.binary = out.extension() != ".gltf";
  if (g.binary) return;
  const std::string stem = out.stem().string();
  g.bin_uri = stem + ".bin";
  for (std::size_t i = 0; i < skins; ++i) g.image_uris.push_back(stem + "_skin" + std::to_string(i) + ".png");
}

std::vector<OutFile> gltf_files(const fs::path& out, const md2::GltfOptions& g, const md2::GltfOutput& w,
                                const std::vector<md2::GltfSkin>& skins) {
  if (g.binary) return {{out, {w.glb_head, w.bin}}};
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  std::vector<OutFile> files = {{dir / g.bin_uri, {w.bin}}};
  for (std::size_t i = 0; i < skins.size(); ++i) {
    bool shared = false;  // the writer references the first of equal images only
    for (std::size_t k = 0; k < i; ++k) shared |= skins[k].png == skins[i].png;
    if (!shared) files.push_back({dir / g.image_uris[i], {skins[i].png}});
  }
  files.push_back({out, {std::as_bytes(std::span(w.json))}});
  return files;
}

}  // namespace md2tool
