// catalog: index.html, one table row per model with the data the sorting and filtering read
// (catalog_assets.cpp's script), and the summary line.
#include <algorithm>
#include <functional>
#include <iterator>
#include <map>
#include <sstream>

#include "base/verdicts.hpp"
#include "catalog_html.hpp"
#include "catalog_page.hpp"

namespace md2tool {
namespace {

// Every verdict of one engine over the entry's parts, with where it holds: the renderer and,
// for a part but the body, the part ("weapon gl").
struct Placed {
  const md2::EngineVerdict* v;
  std::string where;
};
std::vector<Placed> verdicts_of(const CatalogEntry& e, const std::string& engine) {
  std::vector<Placed> out;
  for (std::size_t i = 0; i < e.parts.size(); ++i)
    for (const md2::EngineVerdict& v : e.parts[i].engines) {
      if (v.engine != engine) continue;
      std::string where = i == 0 ? "" : e.parts[i].role;
      if (!v.renderer.empty()) where += (where.empty() ? "" : " ") + std::string(v.renderer);
      out.push_back({&v, where});
    }
  return out;
}

bool all_load(const std::vector<Placed>& vs) {
  return !vs.empty() && std::all_of(vs.begin(), vs.end(), [](const Placed& p) { return p.v->loads; });
}

// The cell: the worst outcome in words; when the renderers or parts differ, each outcome with
// where it holds, the worst first ("draws nothing: soft; loads: gl").
void engine_cell(const std::vector<Placed>& vs, std::size_t column, std::ostream& h) {
  std::map<md2::EngineOutcome, std::vector<std::string>, std::greater<>> by;
  for (const Placed& p : vs) by[p.v->outcome].push_back(p.where);
  const std::string worst = by.empty() ? "none" : std::string(md2::to_string(by.begin()->first));
  h << "<td class=\"verdict o-" << worst << "\" data-engine=\"" << column << "\" data-loads=\"" << all_load(vs)
    << "\">";
  for (auto it = by.begin(); it != by.end(); ++it) {  // one line each, "; " ending all but the last
    h << "<span class=\"o-" << md2::to_string(it->first) << "\">" << outcome_words(it->first);
    if (by.size() > 1) {
      std::string where;
      for (const std::string& w : it->second) where += (where.empty() ? "" : ", ") + (w.empty() ? "body" : w);
      h << ": <span class=\"where\">" << esc(where) << "</span>";
    }
    h << (std::next(it) == by.end() ? "" : "; ") << "</span>";
  }
  h << "</td>";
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
    for (const CatalogEntry& e : entries) loads += all_load(verdicts_of(e, engine));
    s << "<span class=\"count\" data-engine=\"" << esc(engine) << "\">" << esc(engine) << " loads " << loads
      << "</span>, ";
  }
  std::size_t notes = 0;
  for (const CatalogEntry& e : entries) notes += e.notes.size();
  s << "<span class=\"count\" data-severity=\"error\">" << errors << " with errors</span>, "
    << "<span class=\"count\" data-severity=\"warning\">" << warnings << " with warnings</span>, "
    << "<span class=\"count\" data-notes=\"" << notes << "\">" << notes << (notes == 1 ? " diagnostic" : " diagnostics")
    << "</span>.</p>\n";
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
       "<th data-type=\"number\">vertices</th><th data-type=\"number\">skins</th>"
       "<th data-type=\"number\">diagnostics</th>";
  for (const std::string& e : engines) h << "<th data-type=\"text\" class=\"engine\">" << esc(e) << "</th>";
  h << "<th data-type=\"severity\">severity</th></tr></thead>\n";
}

// How many diagnostic lines the model's parts got, by severity ("1 warning, 2 notes").
void notes_cell(const CatalogEntry& e, std::ostream& h) {
  std::string text;
  for (const char* sev : {"error", "warning", "note"}) {
    const auto n =
        std::count_if(e.notes.begin(), e.notes.end(), [&](const PrintedLine& l) { return l.severity == sev; });
    if (n == 0) continue;
    text += (text.empty() ? "" : ", ") + std::to_string(n) + " " + sev + (n == 1 ? "" : "s");
  }
  h << "<td class=\"n notes\" data-v=\"" << e.notes.size() << "\">" << text << "</td>";
}

void row(const CatalogEntry& e, const std::vector<std::string>& engines, std::ostream& h) {
  const std::string sev = e.severity();
  std::string codes;
  for (const PrintedLine& l : e.notes) codes += l.code + " ";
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
  notes_cell(e, h);
  for (std::size_t i = 0; i < engines.size(); ++i) engine_cell(verdicts_of(e, engines[i]), i, h);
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
  for (const std::string_view engine : md2::engine_names())
    for (const CatalogEntry& e : entries)
      if (!verdicts_of(e, std::string(engine)).empty()) {
        out.emplace_back(engine);
        break;
      }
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
