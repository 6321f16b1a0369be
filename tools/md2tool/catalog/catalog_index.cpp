// catalog: index.html, one table row per model with the data the sorting and filtering read
// (catalog_assets.cpp's script), and the summary line.
#include <algorithm>
#include <map>
#include <sstream>

#include "base/verdicts.hpp"
#include "catalog_html.hpp"
#include "catalog_page.hpp"

namespace md2tool {
namespace {

const md2::EngineVerdict* verdict_of(const CatalogEntry& e, const std::string& engine) {
  for (const md2::EngineVerdict& v : e.engines)
    if (verdict_engine(v) == engine) return &v;
  return nullptr;
}

std::string summary(const std::vector<CatalogEntry>& entries, const std::vector<std::string>& engines) {
  std::ostringstream s;
  std::size_t errors = 0, warnings = 0;
  for (const CatalogEntry& e : entries) {
    const std::string sev = e.severity();
    errors += sev == "error";
    warnings += sev == "warning";
  }
  s << "<p id=\"summary\">" << entries.size() << (entries.size() == 1 ? " model" : " models") << "; ";
  for (const std::string& engine : engines) {
    std::size_t loads = 0;
    for (const CatalogEntry& e : entries)
      if (const md2::EngineVerdict* v = verdict_of(e, engine)) loads += v->loads;
    s << "<span class=\"count\" data-engine=\"" << esc(engine) << "\">" << esc(engine) << " loads " << loads
      << "</span>, ";
  }
  s << "<span class=\"count\" data-severity=\"error\">" << errors << " with errors</span>, "
    << "<span class=\"count\" data-severity=\"warning\">" << warnings << " with warnings</span>.</p>\n";
  return s.str();
}

void controls(const std::vector<std::string>& engines, std::ostream& h) {
  h << "<form id=\"controls\" onsubmit=\"return false\">\n"
       "<label>Filter <input id=\"filter\" type=\"search\" placeholder=\"name, folder or code\"></label>\n"
       "<label>Severity <select id=\"severity\"><option value=\"\">any</option><option>error</option>"
       "<option>warning</option><option>note</option><option>clean</option></select></label>\n"
       "<label>Engine <select id=\"engine\"><option value=\"\">any</option>";
  for (std::size_t i = 0; i < engines.size(); ++i)
    h << "<option value=\"" << i << ":1\">" << esc(engines[i]) << " loads</option><option value=\"" << i << ":0\">"
      << esc(engines[i]) << " does not</option>";
  h << "</select></label>\n<span id=\"shown\"></span>\n</form>\n";
}

void head_row(const std::vector<std::string>& engines, std::ostream& h) {
  h << "<thead><tr><th></th><th data-type=\"text\">model</th><th data-type=\"text\">folder</th>"
       "<th data-type=\"number\">frames</th><th data-type=\"number\">triangles</th>"
       "<th data-type=\"number\">vertices</th><th data-type=\"number\">skins</th>";
  for (const std::string& e : engines) h << "<th data-type=\"text\" class=\"engine\">" << esc(e) << "</th>";
  h << "<th data-type=\"severity\">severity</th></tr></thead>\n";
}

void row(const CatalogEntry& e, const std::vector<std::string>& engines, std::ostream& h) {
  const std::string sev = e.severity();
  std::string codes;
  for (const md2::Diagnostic& d : e.diagnostics) codes += std::string(md2::code_info(d.code).name) + " ";
  h << "<tr data-severity=\"" << sev << "\" data-codes=\"" << esc(codes) << "\">";
  h << "<td>";
  if (!e.thumb.empty())
    h << "<img class=\"thumb\" src=\"" << url_path(e.thumb)
      << "\" width=\"64\" height=\"64\" loading=\"lazy\" alt=\"\">";
  h << "</td><td class=\"name\"><a href=\"" << url_path("m/" + e.id + ".html") << "\">" << esc(e.name) << "</a>";
  if (!e.error.empty()) h << "<div class=\"error\">" << esc(e.error) << "</div>";
  h << "</td><td class=\"folder\">" << esc(e.folder) << "</td>";
  const bool hr = e.header_read;
  // skins: the model's own found and read (a player folder's every skin; not the weapon's), not
  // the names the MD2 stores
  const auto loaded = static_cast<int32_t>(std::count_if(
      e.skins.begin(), e.skins.end(), [](const CatalogSkin& k) { return k.loaded && k.how != "weapon"; }));
  for (const int32_t n : {e.header.num_frames, e.header.num_tris, e.header.num_xyz, loaded})
    h << "<td class=\"n\" data-v=\"" << (hr ? n : -1) << "\">" << (hr ? std::to_string(n) : "") << "</td>";
  for (std::size_t i = 0; i < engines.size(); ++i) {
    const md2::EngineVerdict* v = verdict_of(e, engines[i]);
    h << "<td class=\"verdict " << (v && v->loads ? "loads" : "fails") << "\" data-engine=\"" << i << "\" data-loads=\""
      << (v && v->loads ? 1 : 0) << "\">" << (v ? esc(md2::to_string(v->outcome)) : "") << "</td>";
  }
  h << "<td class=\"sev " << sev << "\">" << sev << "</td></tr>\n";
}

}  // namespace

std::string page_head(const std::string& title, const std::string& root, const std::string& body_class) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
         html_escape(title) +
         " - md2tool catalog</title>\n<link rel=\"icon\" href=\"data:,\">\n<link rel=\"stylesheet\" href=\"" + root +
         "catalog.css\">\n</head>\n<body class=\"" + body_class + "\">\n<nav><a href=\"" + root +
         "index.html\">md2tool catalog</a></nav>\n<main>\n";
}

std::string page_tail(const std::string& root) {
  return "</main>\n<script src=\"" + root + "catalog.js\"></script>\n</body>\n</html>\n";
}

std::vector<std::string> engine_columns(const std::vector<CatalogEntry>& entries) {
  std::vector<std::string> out;
  for (const CatalogEntry& e : entries)
    for (const md2::EngineVerdict& v : e.engines)
      if (std::find(out.begin(), out.end(), verdict_engine(v)) == out.end()) out.push_back(verdict_engine(v));
  return out;
}

std::string index_page(const CatalogRun& run, const std::vector<CatalogEntry>& entries) {
  (void)run;
  const std::vector<std::string> engines = engine_columns(entries);
  std::ostringstream h;
  h << page_head("Models", "", "index") << "<h1>Models</h1>\n" << summary(entries, engines);
  controls(engines, h);
  h << "<table id=\"models\">\n";
  head_row(engines, h);
  h << "<tbody>\n";
  for (const CatalogEntry& e : entries) row(e, engines, h);
  h << "</tbody>\n</table>\n" << page_tail("");
  return h.str();
}

}  // namespace md2tool
