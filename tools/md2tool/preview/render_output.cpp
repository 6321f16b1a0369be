#include "render_output.hpp"

#include <algorithm>
#include <ostream>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/imageio.hpp"
#include "base/io.hpp"
#include "inputs/inputs.hpp"
#include "options/render.hpp"
#include "outputs/files.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  if (!e.empty()) e.erase(0, 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (e == "jpeg") e = "jpg";
  if (e == "tiff") e = "tif";
  return e;
}

bool usage(const Context& ctx, const std::string& what, int& status) {
  report_code(ctx.err, "md2tool", CliCode::USAGE) << what << '\n';
  status = kExitUsage;
  return false;
}

}  // namespace

const std::vector<std::string>& preview_extensions() {
  static const std::vector<std::string> v = {"png", "jpg", "webp", "tif", "exr", "gif"};
  return v;
}

bool preview_format(const RenderCmdOptions& o, bool transparent, PreviewFormat& out, int& status, const Context& ctx) {
  std::string ext = !o.output.empty()   ? lower_ext(o.output)
                    : !o.format.empty() ? lower_ext("x." + o.format)
                    : o.animate         ? "gif"
                                        : "png";
  const auto& known = preview_extensions();
  if (std::find(known.begin(), known.end(), ext) == known.end())
    return usage(ctx,
                 (o.output.empty() ? "--format " + o.format : "-o " + o.output) +
                     ": the preview formats are .png, .jpg, .webp, .tif, .exr and .gif",
                 status);
  out = {ext, ext != "jpg" && ext != "gif"};
  if (transparent && !out.alpha)
    return usage(ctx,
                 "--background transparent: " + ext + " has no alpha here; use .png, .webp, .tif or .exr, or a colour",
                 status);
  if (o.animate && ext != "gif") {
    if (ext != "webp") return usage(ctx, "--animate writes .gif (or .webp where OpenImageIO can), not ." + ext, status);
    report_code(ctx.err, "md2tool", CliCode::IMAGEIO_NO_ANIMATED_WEBP)
        << "--animate: the OpenImageIO of this build writes WebP stills only; use .gif\n";
    status = kExitUnavailable;
    return false;
  }
  return true;
}

fs::path preview_path(const RenderCmdOptions& o, const Input& input, const PreviewFormat& f, const std::string& suffix,
                      Context& job) {
  fs::path out = o.output;
  if (out.empty()) {
    const fs::path base = output_base(o.out_dir, input, job);
    if (base.empty()) return {};
    out = fs::path(base) += suffix + "." + f.ext;
  }
  std::error_code ec;
  if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
  return out;
}

int put_preview(const fs::path& out, const Input& input, const std::vector<std::byte>& bytes, const std::string& what,
                Context& job) {
  OutputSet set(job);
  if (!set.put(out, bytes)) return kExitCannotWrite;
  if (job.verbosity > 0) job.err << input.name << " -> " << out.string() << " (" << what << ")\n";
  return kExitOk;
}

int write_preview(const RenderCmdOptions& o, const PreviewFormat& f, const Input& input, const md2::RgbaImage& image,
                  Context& job) {
  const fs::path out = preview_path(o, input, f, o.sheet ? "_sheet" : "", job);
  if (out.empty()) return kExitCannotWrite;
  std::vector<std::byte> bytes;
  if (f.ext == "png") {
    bytes = md2::encode_png(image);
  } else {
    std::string why;
    const ImageIo* io = ImageIo::get(why);
    if (!io) {
      report_code(job.err, out.string(), CliCode::IMAGEIO_UNAVAILABLE)
          << "writing ." << f.ext << " needs " << why << '\n';
      return kExitUnavailable;
    }
    if (why = io->encode(image, f.ext, o.quality, bytes); !why.empty()) {
      report_code(job.err, out.string(), CliCode::IO_WRITE) << io->library() << " cannot write it: " << why << '\n';
      return kExitCannotWrite;
    }
  }
  return put_preview(out, input, bytes, std::to_string(image.width) + "x" + std::to_string(image.height), job);
}

}  // namespace md2tool
