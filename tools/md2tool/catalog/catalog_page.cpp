// catalog: one model's page. Sections in the order a person choosing models reads them: the
// pictures, the downloads, what is wrong, then the details.
#include <sstream>

#include "base/verdicts.hpp"
#include "catalog_html.hpp"
#include "catalog_page.hpp"
#include "catalog_viewer.hpp"

namespace md2tool {
namespace {

using E = std::string;  // escaped text, ready for the page

// A file of the model's own beside its page: m/<id>.png -> <id>.png.
E local(const std::string& rel) { return url_path(rel.substr(rel.find('/') + 1)); }

void previews(const CatalogRun& run, const CatalogEntry& e, std::ostream& h) {
  if (e.thumb.empty()) return;
  const std::string w = std::to_string(run.still.width), ht = std::to_string(run.still.height);
  h << "<section class=\"previews\">\n<figure><img src=\"" << local(e.thumb) << "\" width=\"" << w << "\" height=\""
    << ht << "\" loading=\"lazy\" alt=\"still\"><figcaption>frame 0</figcaption></figure>\n";
  if (!e.anim.empty())
    h << "<figure><img src=\"" << local(e.anim) << "\" width=\"" << run.moving.width << "\" height=\""
      << run.moving.height << "\" loading=\"lazy\" alt=\"animation\"><figcaption>every clip</figcaption></figure>\n";
  if (!e.variants.empty())
    h << "<figure><img class=\"sheet\" src=\"" << local(e.variants)
      << "\" loading=\"lazy\" alt=\"skins\"><figcaption>every skin</figcaption></figure>\n";
  h << "</section>\n";
}

void header_table(const CatalogEntry& e, std::ostream& h) {
  if (!e.header_read) return;
  const md2::Header& d = e.header;
  h << "<section><h2>Header</h2>\n<table class=\"kv\">\n";
  const std::pair<const char*, int64_t> rows[] = {
      {"frames", d.num_frames},         {"triangles", d.num_tris}, {"vertices (num_xyz)", d.num_xyz},
      {"texcoords (num_st)", d.num_st}, {"skins", d.num_skins},    {"skin width", d.skinwidth},
      {"skin height", d.skinheight},    {"glcmds", d.num_glcmds},  {"file size", static_cast<int64_t>(e.file_size)}};
  for (const auto& [k, v] : rows) h << "<tr><th>" << k << "</th><td>" << v << "</td></tr>\n";
  h << "</table></section>\n";
}

void clips_table(const CatalogEntry& e, std::ostream& h) {
  if (!e.decoded) return;
  h << "<section><h2>Clips</h2>\n";
  if (e.clips.empty()) h << "<p>No clips: the frames play as one.</p>\n";
  if (!e.clips.empty()) {
    h << "<table id=\"clips\"><tr><th>clip</th><th>frames</th><th>first</th><th>last</th><th>plays</th></tr>\n";
    for (const md2::Clip& c : e.clips)
      h << "<tr><td>" << esc(c.name) << "</td><td>" << c.last - c.first + 1 << "</td><td>" << c.first << "</td><td>"
        << c.last << "</td><td>" << (c.loop ? "loop" : "once") << "</td></tr>\n";
    h << "</table>\n";
  }
  h << "<details><summary>" << e.frame_names.size() << " frame names</summary><ol start=\"0\" class=\"frames\">";
  for (const std::string& f : e.frame_names) h << "<li>" << esc(f) << "</li>";
  h << "</ol></details></section>\n";
}

void skins_table(const CatalogEntry& e, std::ostream& h) {
  if (!e.decoded) return;
  h << "<section><h2>Skins</h2>\n<p>Named in the MD2:";
  if (e.skin_names.empty()) h << " none";
  for (const std::string& s : e.skin_names) h << " <code class=\"skin-name\">" << esc(s) << "</code>";
  h << "</p>\n<table id=\"skins\"><tr><th>variant</th><th>file</th><th>found</th><th>used</th></tr>\n";
  for (const CatalogSkin& s : e.skins)
    h << "<tr><td>" << esc(s.name) << "</td><td><code>" << esc(s.from) << "</code></td><td>" << esc(s.how)
      << "</td><td>" << (s.loaded ? "yes" : "no") << "</td></tr>\n";
  h << "</table></section>\n";
}

// Every part's verdicts: the body's, then a player's weapon and VWeps, each renderer apart
// where they differ.
void engines_table(const CatalogEntry& e, std::ostream& h) {
  if (e.parts.empty() || e.parts.front().engines.empty()) return;
  h << "<section><h2>Engines</h2>\n<table id=\"engines\"><tr><th>part</th><th>engine</th><th>outcome</th><th>why</th>"
       "<th>rule in the loader</th></tr>\n";
  for (const CatalogPart& part : e.parts) {
    if (!part.error.empty())
      h << "<tr data-outcome=\"\"><td>" << esc(part.name)
        << "</td><td colspan=\"4\" class=\"error\">not read: " << esc(part.error) << "</td></tr>\n";
    for (const md2::EngineVerdict& v : part.engines)
      h << "<tr data-outcome=\"" << md2::to_string(v.outcome) << "\"><td>" << esc(part.name) << " <small>"
        << esc(part.role) << "</small></td><td>" << esc(verdict_engine(v)) << "</td><td><span class=\"o-"
        << md2::to_string(v.outcome) << "\">" << outcome_words(v.outcome) << "</span></td><td>" << esc(v.reason)
        << "</td><td><code>" << esc(v.source) << "</code></td></tr>\n";
  }
  h << "</table></section>\n";
}

// Every line md2tool printed with a code, of every part (the body's decode, its skins, the
// weapon, the files of the folder it left out), with what md2tool does about it.
void diagnostics_table(const CatalogEntry& e, std::ostream& h) {
  h << "<section><h2>Diagnostics</h2>\n";
  if (e.notes.empty()) {
    h << "<p>None.</p></section>\n";
    return;
  }
  h << "<table id=\"diagnostics\"><tr><th>part</th><th>severity</th><th>code</th><th>offset</th><th>message</th>"
       "<th>what it means</th></tr>\n";
  for (const PrintedLine& l : e.notes)
    h << "<tr class=\"" << esc(l.severity) << "\"><td><code>" << esc(l.file) << "</code></td><td>" << esc(l.severity)
      << "</td><td><code>" << esc(l.code) << "</code></td><td>" << (l.offset ? "@" + std::to_string(*l.offset) : "")
      << "</td><td>" << esc(l.message) << "</td><td>" << esc(code_meaning(l.code)) << "</td></tr>\n";
  h << "</table></section>\n";
}

void text_sections(const CatalogEntry& e, std::ostream& h) {
  if (!e.readme_name.empty())
    h << "<section id=\"readme\"><h2>Readme</h2>\n<p><code>" << esc(e.readme_name) << "</code></p>\n<pre>"
      << esc(e.readme) << "</pre></section>\n";
  if (!e.messages.empty())
    h << "<section><h2>Messages</h2>\n<details><summary>what md2tool printed</summary><pre id=\"messages\">"
      << esc(e.messages) << "</pre></details></section>\n";
}

}  // namespace

std::string model_page(const CatalogRun& run, const CatalogEntry& e) {
  std::ostringstream h;
  h << page_head(e.name, "../", "model");
  h << "<h1>" << esc(e.name) << "</h1>\n<p class=\"source\">Source: <code>"
    << esc(e.parts.empty() ? e.name : e.parts.front().name) << "</code>" << (e.weapon ? ", with its weapon" : "")
    << "</p>\n";
  if (!e.error.empty()) h << "<p class=\"error\" id=\"error\">" << esc(e.error) << "</p>\n";
  h << viewer_section(e);
  previews(run, e, h);
  h << download_section(run, e);
  engines_table(e, h);
  diagnostics_table(e, h);
  text_sections(e, h);
  header_table(e, h);
  clips_table(e, h);
  skins_table(e, h);
  h << page_tail("../");
  return h.str();
}

}  // namespace md2tool
