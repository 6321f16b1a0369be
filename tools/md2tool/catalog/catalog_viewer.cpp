#include "catalog_viewer.hpp"

#include <nlohmann/json.hpp>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "catalog_html.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

// What three 0.187's GLTFLoader imports, as read in the package: three.module.js imports
// ./three.core.js; GLTFLoader.js imports 'three', ../utils/BufferGeometryUtils.js and
// ../utils/SkeletonUtils.js, which import 'three'. The meshopt decoder (the catalog's .glb is
// EXT_meshopt_compression by default) imports nothing. `key` is the path in the package, the name
// viewer.js resolves imports against; `site` the file in SITE/viewer/, in loading order.
struct ViewerFile {
  const char* key;
  const char* site;
};
constexpr ViewerFile kFiles[] = {
    {"build/three.core.js", "three.core.js.js"},
    {"build/three.module.js", "three.module.js.js"},
    {"examples/jsm/utils/BufferGeometryUtils.js", "BufferGeometryUtils.js.js"},
    {"examples/jsm/utils/SkeletonUtils.js", "SkeletonUtils.js.js"},
    {"examples/jsm/loaders/GLTFLoader.js", "GLTFLoader.js.js"},
    {"examples/jsm/libs/meshopt_decoder.module.js", "meshopt_decoder.module.js.js"},
};
constexpr uint64_t kMaxSource = uint64_t{32} << 20;  // three.core.js is 1.5 MB

void remove_viewer(const fs::path& site) {
  std::error_code ec;
  for (const ViewerFile& f : kFiles) fs::remove(site / "viewer" / f.site, ec);
  fs::remove(site / "viewer" / "viewer.js", ec);
  fs::remove(site / "viewer", ec);  // only when empty: nothing else of anyone's goes
}

}  // namespace

std::string viewer_missing(const fs::path& dir) {
  std::error_code ec;
  for (const ViewerFile& f : kFiles)
    if (!fs::is_regular_file(dir / f.key, ec)) return f.key;
  return {};
}

std::string wrap_source(const std::string& key, std::string_view source) {
  using nlohmann::json;
  // ensure_ascii: the script is ASCII whatever three holds; bad UTF-8 becomes U+FFFD.
  const auto quote = [](std::string_view s) {
    return json(std::string(s)).dump(-1, ' ', true, json::error_handler_t::replace);
  };
  return "window.md2Sources = window.md2Sources || {};\nmd2Sources[" + quote(key) + "] = " + quote(source) + ";\n";
}

std::string glb_script(std::span<const std::byte> glb) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out = "window.md2Glb = \"";
  out.reserve(out.size() + glb.size() / 3 * 4 + 8);
  for (std::size_t i = 0; i < glb.size(); i += 3) {
    uint32_t v = static_cast<uint32_t>(glb[i]) << 16;
    if (i + 1 < glb.size()) v |= static_cast<uint32_t>(glb[i + 1]) << 8;
    if (i + 2 < glb.size()) v |= static_cast<uint32_t>(glb[i + 2]);
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += i + 1 < glb.size() ? digits[(v >> 6) & 63] : '=';
    out += i + 2 < glb.size() ? digits[v & 63] : '=';
  }
  return out + "\";\n";
}

bool write_viewer(CatalogRun& run, Context& ctx) {
  if (run.o.viewer.empty()) {
    remove_viewer(run.site);
    return true;
  }
  std::error_code ec;
  fs::create_directories(run.site / "viewer", ec);
  for (const ViewerFile& f : kFiles) {
    const fs::path from = fs::path(run.o.viewer) / f.key;
    const ReadResult r = read_file(from, kMaxSource);
    if (!r.error.empty()) {
      report_code(ctx.err, from.string(), CliCode::IO_READ) << r.error << '\n';
      return false;
    }
    const std::string_view text(reinterpret_cast<const char*>(r.bytes.data()), r.bytes.size());
    if (!put_if_changed(run, std::string("viewer/") + f.site, wrap_source(f.key, text), ctx)) return false;
  }
  return put_if_changed(run, "viewer/viewer.js", viewer_script(), ctx);
}

std::string viewer_section(const CatalogEntry& e) {
  if (e.glb_js.empty()) return {};
  std::string h =
      "<section id=\"viewer\" data-state=\"loading\"><h2>3D view</h2>\n<canvas width=\"512\" height=\"512\">"
      "</canvas>\n<p><label>Clip <select id=\"clip\"></select></label> <label>Skin <select id=\"variant\">"
      "</select></label> <label><input id=\"play\" type=\"checkbox\" checked> play</label> "
      "<span id=\"viewer-status\">loading</span></p></section>\n";
  for (const ViewerFile& f : kFiles) h += "<script src=\"../viewer/" + url_path(f.site) + "\"></script>\n";
  h += "<script src=\"" + url_path(e.glb_js.substr(e.glb_js.find('/') + 1)) + "\"></script>\n";
  return h + "<script src=\"../viewer/viewer.js\"></script>\n";
}

std::string download_section(const CatalogRun& run, const CatalogEntry& e) {
  const std::string what =
      ": glTF 2.0 binary (morph targets, one animation per clip, every skin a KHR_materials_variants variant" +
      std::string(run.o.compress == "meshopt" ? "; EXT_meshopt_compression" : "") + ")";
  std::string link;
  if (!e.glb.empty()) {
    const std::string file = e.glb.substr(e.glb.find('/') + 1);
    link = "<a href=\"" + url_path(file) + "\" download>" + esc(file) + "</a>";
  } else if (!e.glb_js.empty()) {
    // viewer.js gives it the Blob URL and download="<id>.glb" as it is about to be used (pressed,
    // focused); until then, and with no script, it points at its own section.
    const std::string file = esc(e.id + ".glb");
    link = "<a id=\"glb-download\" href=\"#download\" data-file=\"" + file + "\">" + file + "</a>";
  } else {
    return {};
  }
  return "<section id=\"download\"><h2>Download</h2>\n<p>" + link + what + "</p></section>\n";
}

}  // namespace md2tool
