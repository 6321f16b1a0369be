#include "files.hpp"

#include <ostream>
#include <system_error>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "inputs/inputs.hpp"

namespace md2tool {
namespace fs = std::filesystem;

bool one_output(const std::string& output, std::size_t inputs, const Context& ctx) {
  if (output.empty() || inputs <= 1) return true;
  report_code(ctx.err, "md2tool", CliCode::USAGE) << "-o names one output; use --out-dir for " << inputs << " inputs\n";
  return false;
}

bool make_parent_folder(const fs::path& file, const Context& ctx) {
  std::error_code ec;
  if (file.has_parent_path()) fs::create_directories(file.parent_path(), ec);
  if (ec) {
    report_code(ctx.err, file.parent_path().string(), CliCode::IO_WRITE)
        << "cannot create folder: " << ec.message() << '\n';
    return false;
  }
  return true;
}

fs::path output_base(const std::string& out_dir, const Input& in, const Context& ctx) {
  const fs::path base = fs::path(out_dir.empty() ? "." : out_dir) / in.rel;
  return make_parent_folder(base, ctx) ? base : fs::path();
}

bool OutputSet::put(const fs::path& path, std::span<const std::span<const std::byte>> pieces) {
  if (std::string e = write_file_atomic(path, pieces, ctx_.max_output); !e.empty()) {
    report_code(ctx_.err, path.string(), CliCode::IO_WRITE) << e << '\n';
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
  if (g.binary) {
    const auto pieces = w.glb_pieces();
    return {{out, {pieces.begin(), pieces.end()}}};
  }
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
