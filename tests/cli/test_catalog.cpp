// md2tool catalog: escaping and file names (hostile names stay text and stay inside the site),
// the incremental re-run, and output that does not depend on -j. The browser checks are
// tests/clients/catalog_check.mjs (ctest clients.chromium.catalog). The tests that draw are
// RenderCatalog.*: Mesa's llvmpipe leaks at exit, so the sanitizer run checks them without
// leak checking, as the other Render* tests.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "catalog/catalog_html.hpp"
#include "catalog/catalog_manifest.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

// A model whose skin and frame names try to be markup and paths.
Bytes hostile_model() {
  md2::Model m = md2::make_sample().model;
  m.skins = {"../../<script>alert(1)</script>\"'.pcx"};
  m.frames[0].name = "<script>'\"../x";
  return md2::encode(m);
}

// The sample, the sample player, a broken MD2 and a PAK holding the hostile model.
std::vector<std::string> make_inputs(const fs::path& dir) {
  fs::create_directories(dir / "s");
  write_sample(dir / "s");
  std::ofstream(dir / "s" / "sample.txt") << "Author: <b>Someone</b> & co.\n";
  EXPECT_EQ(run_cli({"make-sample", "--player", "-q", "-o", (dir / "p").string()}).code, 0);
  Bytes broken = sample_bytes();
  broken.resize(100);
  write_bytes(dir / "broken.md2", broken);
  write_bytes(dir / "mod.pak", make_pak({{"models/<i>x'/tris.md2", hostile_model()}}));
  return {(dir / "s" / "sample.md2").string(), (dir / "p" / "players" / "robot").string(),
          (dir / "broken.md2").string(), (dir / "mod.pak").string()};
}

CliResult catalog(const std::vector<std::string>& inputs, const fs::path& site, const std::string& jobs = "2") {
  std::vector<std::string> args = {"catalog", "-o", site.string(), "-j", jobs};
  args.insert(args.end(), inputs.begin(), inputs.end());
  return run_cli(args);
}

std::map<std::string, fs::file_time_type> mtimes(const fs::path& site) {
  std::map<std::string, fs::file_time_type> t;
  for (const std::string& f : file_tree(site)) t[f] = fs::last_write_time(site / f);
  return t;
}

std::string page_of(const fs::path& site, const std::string& part) {
  for (const std::string& f : file_tree(site))
    if (f.ends_with(".html") && f.find(part) != std::string::npos) return read_text(site / f);
  ADD_FAILURE() << "no page for " << part;
  return {};
}

}  // namespace

TEST(CatalogHtml, EscapesMarkupQuotesAndBadBytes) {
  EXPECT_EQ(md2tool::html_escape("<script>a&b</script>\"'"), "&lt;script&gt;a&amp;b&lt;/script&gt;&quot;&#39;");
  EXPECT_EQ(md2tool::html_escape("caf\xc3\xa9\ttab\nline"), "caf\xc3\xa9\ttab\nline");
  EXPECT_EQ(md2tool::html_escape(std::string("a\xff"
                                             "b\x01"
                                             "c\xc0\x80",
                                             7)),
            "a\xef\xbf\xbd"
            "b\xef\xbf\xbd"
            "c\xef\xbf\xbd\xef\xbf\xbd");
}

TEST(CatalogHtml, SiteNamesAreSafeAndDistinct) {
  for (const std::string& name :
       std::vector<std::string>{"../../etc/passwd", "..", ".", "", "a/b", "a_b", "<script>", std::string(300, 'x')}) {
    const std::string s = md2tool::site_name(name);
    EXPECT_FALSE(s.empty());
    EXPECT_NE(s[0], '.') << s;
    EXPECT_LE(s.size(), 70u) << s;
    EXPECT_TRUE(md2tool::model_file_name("m/" + s + ".html")) << s;
  }
  EXPECT_NE(md2tool::site_name("a/b"), md2tool::site_name("a_b"));  // they sanitise alike; the hash parts them
  EXPECT_EQ(md2tool::site_name("a/b"), md2tool::site_name("a/b"));
  EXPECT_FALSE(md2tool::model_file_name("m/../x"));
  EXPECT_FALSE(md2tool::model_file_name("../x"));
  EXPECT_FALSE(md2tool::model_file_name("m/.hidden"));
  EXPECT_EQ(md2tool::url_path("m/a b\"<.png"), "m/a%20b%22%3C.png");
}

TEST(RenderCatalog, HostileNamesStayTextAndInsideTheSite) {
  const fs::path dir = temp_dir();
  const std::vector<std::string> inputs = make_inputs(dir);
  const auto before = file_tree(dir);
  const CliResult r = catalog(inputs, dir / "site");
  ASSERT_EQ(r.code, 0) << r.err;
  // Everything new is below site/, and only where catalog puts files.
  for (const std::string& f : file_tree(dir))
    if (std::find(before.begin(), before.end(), f) == before.end()) {
      EXPECT_TRUE(f.starts_with("site/")) << f;
      const std::string rel = f.substr(5);
      EXPECT_TRUE(md2tool::model_file_name(rel) || !rel.starts_with("m/")) << f;
    }
  const std::string page = page_of(dir / "site", "tris.md2");  // the PAK's entry
  EXPECT_EQ(page.find("<script>alert"), std::string::npos);
  EXPECT_EQ(page.find("<script>'"), std::string::npos);
  EXPECT_NE(page.find("&lt;script&gt;alert(1)&lt;/script&gt;&quot;&#39;.pcx"), std::string::npos);
  EXPECT_NE(page.find("&lt;script&gt;&#39;&quot;../x"), std::string::npos);
  EXPECT_NE(page.find("mod.pak:models/&lt;i&gt;x&#39;/tris.md2"), std::string::npos);
  const std::string index = read_text(dir / "site" / "index.html");
  EXPECT_EQ(index.find("<i>"), std::string::npos);
  // The only script elements are the site's own.
  for (const std::string& f : file_tree(dir / "site"))
    if (f.ends_with(".html")) {
      const std::string t = read_text(dir / "site" / f);
      std::size_t n = 0;
      for (std::size_t at = t.find("<script"); at != std::string::npos; at = t.find("<script", at + 1)) ++n;
      EXPECT_EQ(n, 1u) << f;
    }
}

TEST(RenderCatalog, BrokenModelHasItsRowAndReadmeIsShown) {
  const fs::path dir = temp_dir();
  const CliResult r = catalog(make_inputs(dir), dir / "site");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string index = read_text(dir / "site" / "index.html");
  std::size_t rows = 0;
  for (std::size_t at = index.find("<tr data-severity"); at != std::string::npos;
       at = index.find("<tr data-severity", at + 1))
    ++rows;
  EXPECT_EQ(rows, 4u);
  EXPECT_NE(index.find("<tr data-severity=\"error\" data-codes=\"MD2_SECTION_OUT_OF_BOUNDS"), std::string::npos)
      << index;
  const std::string broken = page_of(dir / "site", "broken");
  EXPECT_NE(broken.find("id=\"error\""), std::string::npos);
  EXPECT_NE(broken.find("MD2_SECTION_OUT_OF_BOUNDS"), std::string::npos);
  // The diagnostics table's explanation (the text docs/diagnostics.md is made from).
  const md2::CodeInfo& info = md2::code_info(md2::Code::MD2_SECTION_OUT_OF_BOUNDS);
  EXPECT_NE(broken.find(md2tool::html_escape(info.repair)), std::string::npos);
  const std::string sample = page_of(dir / "site", "sample.md2");
  EXPECT_NE(sample.find("<pre>Author: &lt;b&gt;Someone&lt;/b&gt; &amp; co.\n</pre>"), std::string::npos);
  const std::string player = page_of(dir / "site", "robot");
  EXPECT_NE(player.find("_variants.png"), std::string::npos);
  EXPECT_NE(player.find(".gif"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "site" / "catalog.json"));
}

TEST(RenderCatalog, RerunRewritesOnlyWhatChanged) {
  const fs::path dir = temp_dir();
  const std::vector<std::string> inputs = make_inputs(dir);
  ASSERT_EQ(catalog(inputs, dir / "site").code, 0);
  const auto first = mtimes(dir / "site");
  const CliResult again = catalog(inputs, dir / "site");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("0 drawn, 0 files written"), std::string::npos) << again.err;
  EXPECT_EQ(mtimes(dir / "site"), first);
  // One source changes: its outputs and page, the index and the manifest are rewritten.
  md2::Model m = md2::make_sample().model;
  m.frames[0].name = "changed";
  write_bytes(dir / "s" / "sample.md2", md2::encode(m));
  const CliResult third = catalog(inputs, dir / "site");
  ASSERT_EQ(third.code, 0) << third.err;
  EXPECT_NE(third.err.find(" 1 drawn, "), std::string::npos) << third.err;
  const auto now = mtimes(dir / "site");
  std::vector<std::string> changed;
  for (const auto& [f, t] : now)
    if (first.at(f) != t) changed.push_back(f);
  for (const std::string& f : changed)
    EXPECT_TRUE(f.find("sample.md2") != std::string::npos || f == "index.html" || f == "catalog.json") << f;
  EXPECT_NE(std::find_if(
                changed.begin(), changed.end(),
                [](const std::string& f) { return f.find("sample.md2") != std::string::npos && f.ends_with(".html"); }),
            changed.end());
  // A source that is gone takes its files with it.
  const CliResult fewer = catalog({inputs[0], inputs[1], inputs[2]}, dir / "site");
  ASSERT_EQ(fewer.code, 0) << fewer.err;
  const std::string gone = md2tool::site_name("mod.pak:models/<i>x'/tris.md2", inputs[3] + ":models/<i>x'/tris.md2");
  std::size_t had = 0;
  for (const auto& [f, t] : now) had += f.find(gone) != std::string::npos;
  EXPECT_EQ(had, 4u);  // its page, still, animation and .glb
  for (const std::string& f : file_tree(dir / "site")) EXPECT_EQ(f.find(gone), std::string::npos) << f;
  EXPECT_EQ(file_tree(dir / "site").size(), now.size() - had);
}

TEST(RenderCatalog, SameBytesWhateverTheJobs) {
  const fs::path dir = temp_dir();
  const std::vector<std::string> inputs = make_inputs(dir);
  ASSERT_EQ(catalog(inputs, dir / "one", "1").code, 0);
  ASSERT_EQ(catalog(inputs, dir / "two", "2").code, 0);
  const auto files = file_tree(dir / "one");
  ASSERT_EQ(files, file_tree(dir / "two"));
  EXPECT_GE(files.size(), 14u);
  for (const std::string& f : files) EXPECT_EQ(read_bytes(dir / "one" / f), read_bytes(dir / "two" / f)) << f;
}

namespace {

// A folder shaped like the three npm package, holding what the 3D view copies: stand-ins
// whose text must reach the site escaped (quotes, a closing script tag, a byte that is not UTF-8).
fs::path fake_three(const fs::path& dir) {
  for (const char* f : {"build/three.core.js", "build/three.module.js", "examples/jsm/utils/BufferGeometryUtils.js",
                        "examples/jsm/utils/SkeletonUtils.js", "examples/jsm/loaders/GLTFLoader.js",
                        "examples/jsm/libs/meshopt_decoder.module.js"}) {
    fs::create_directories((dir / f).parent_path());
    std::ofstream(dir / f) << "export const s = \"</script>'\\n\xff\";\n";
  }
  return dir;
}

}  // namespace

TEST(Catalog, ViewerRefusesAFolderWithoutThreeAndWritesNothing) {
  const fs::path dir = temp_dir();
  const std::vector<std::string> inputs = make_inputs(dir);
  fs::create_directories(dir / "empty");
  fake_three(dir / "partial");
  fs::remove(dir / "partial" / "examples/jsm/loaders/GLTFLoader.js");
  for (const fs::path& bad : {dir / "empty", dir / "partial", dir / "missing"}) {
    std::vector<std::string> args = {"catalog", "-o", (dir / "site").string(), "--viewer", bad.string()};
    args.insert(args.end(), inputs.begin(), inputs.end());
    const CliResult r = run_cli(args);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("error[CATALOG_VIEWER_MISSING]"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "site")) << bad;
  }
}

TEST(RenderCatalog, ViewerFilesLandInsideTheSiteOnly) {
  const fs::path dir = temp_dir();
  const std::vector<std::string> inputs = make_inputs(dir);
  const fs::path three = fake_three(dir / "three");
  const auto before = file_tree(dir);
  std::vector<std::string> args = {"catalog", "-o", (dir / "site").string(), "--viewer", three.string()};
  args.insert(args.end(), inputs.begin(), inputs.end());
  const CliResult r = run_cli(args);
  ASSERT_EQ(r.code, 0) << r.err;
  std::size_t viewer = 0, glb_js = 0;
  for (const std::string& f : file_tree(dir)) {
    if (std::find(before.begin(), before.end(), f) != before.end()) continue;
    EXPECT_TRUE(f.starts_with("site/")) << f;
    viewer += f.starts_with("site/viewer/");
    glb_js += f.ends_with(".glb.js");
    if (f.starts_with("site/m/")) {
      EXPECT_TRUE(md2tool::model_file_name(f.substr(5))) << f;
    }
  }
  EXPECT_EQ(viewer, 7u);  // six files of three, viewer.js
  EXPECT_EQ(glb_js, 3u);  // the models that convert: not the broken one
  const std::string core = read_text(dir / "site" / "viewer" / "three.core.js.js");
  EXPECT_NE(core.find("md2Sources[\"build/three.core.js\"] = \"export const s = \\\"</script>'\\\\n\\ufffd\\\";\\n\";"),
            std::string::npos)
      << core;
  const std::string player = page_of(dir / "site", "robot");
  EXPECT_NE(player.find("<canvas"), std::string::npos);
  EXPECT_NE(player.find("<script src=\"../viewer/GLTFLoader.js.js\"></script>"), std::string::npos);
  EXPECT_NE(player.find(".glb.js\"></script>"), std::string::npos);
  EXPECT_EQ(page_of(dir / "site", "broken").find("<canvas"), std::string::npos);
  // Unchanged: nothing rewritten. Without --viewer: the view's files go, the pages lose it.
  const CliResult again = run_cli(args);
  EXPECT_NE(again.err.find("0 drawn, 0 files written"), std::string::npos) << again.err;
  ASSERT_EQ(catalog(inputs, dir / "site").code, 0);
  EXPECT_FALSE(fs::exists(dir / "site" / "viewer"));
  for (const std::string& f : file_tree(dir / "site")) EXPECT_FALSE(f.ends_with(".glb.js")) << f;
  EXPECT_EQ(page_of(dir / "site", "robot").find("<canvas"), std::string::npos);
}

// Readmes as the 1990s wrote them (issue 39): CRLF line ends, a DOS code page 437 frame, a
// Windows-1252 apostrophe and accent, DOS's end-of-file byte. The page shows them as text, with
// no U+FFFD where a line ended or a byte was above ASCII.
TEST(RenderCatalog, OldReadmesAreShownAsTheirText) {
  const fs::path dir = temp_dir();
  const std::pair<const char*, std::string> cases[] = {
      {"dos", "\xC9\xCD\xCD\xBB\r\n\xBA Tank \xBA\r\n\xC8\xCD\xCD\xBC\r\n\x1A"},
      {"win", "It\x92s caf\xE9 art\r\nby someone\r\n"},
  };
  std::vector<std::string> inputs;
  for (const auto& [name, text] : cases) {
    fs::create_directories(dir / name);
    write_bytes(dir / name / (std::string(name) + ".md2"), sample_bytes());
    std::ofstream(dir / name / (std::string(name) + ".txt"), std::ios::binary) << text;
    inputs.push_back((dir / name / (std::string(name) + ".md2")).string());
  }
  const CliResult r = catalog(inputs, dir / "site");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string dos = page_of(dir / "site", "dos.md2"), win = page_of(dir / "site", "win.md2");
  EXPECT_NE(dos.find("<pre>\u2554\u2550\u2550\u2557\n\u2551 Tank \u2551\n\u255a\u2550\u2550\u255d\n</pre>"),
            std::string::npos)
      << dos;
  EXPECT_NE(win.find("<pre>It\u2019s caf\u00e9 art\nby someone\n</pre>"), std::string::npos) << win;
  for (const std::string* page : {&dos, &win}) EXPECT_EQ(page->find("\uFFFD"), std::string::npos);
}

// Names are the inputs' below the folder of the argument they came from, whatever the machine's
// path: a player by its folder. Nothing the site holds names the folder the run was given.
TEST(RenderCatalog, NamesAreRelativeToTheArguments) {
  const fs::path dir = temp_dir();
  const CliResult r = catalog(make_inputs(dir), dir / "site");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string index = read_text(dir / "site" / "index.html");
  for (const char* name :
       {">sample.md2</a>", ">robot</a>", ">broken.md2</a>", ">mod.pak:models/&lt;i&gt;x&#39;/tris.md2</a>"})
    EXPECT_NE(index.find(name), std::string::npos) << name << "\n" << index;
  for (const std::string& f : file_tree(dir / "site")) {
    EXPECT_EQ(f.find(dir.filename().string()), std::string::npos) << f;
    if (f.ends_with(".html") || f == "catalog.json") {
      const std::string text = read_text(dir / "site" / f);
      if (f == "catalog.json") continue;  // its "input" keeps the path the run was given, for tools
      EXPECT_EQ(text.find(dir.string()), std::string::npos) << f;
    }
  }
  EXPECT_NE(page_of(dir / "site", "robot").find("<h1>robot</h1>"), std::string::npos);
}

// A player is judged as the engines draw it: the body with its folder's skins (none of its own
// is no fault), the weapon with its own. Every part's notes are on its page, and the index has
// one column per engine saying in words which part and renderer differs.
TEST(RenderCatalog, APlayersPartsAreJudgedAndNotedOnItsPage) {
  const fs::path dir = temp_dir();
  ASSERT_EQ(run_cli({"make-sample", "--player", "-q", "-o", (dir / "p").string()}).code, 0);
  const fs::path robot = dir / "p" / "players" / "robot";
  for (const char* part : {"tris.md2", "weapon.md2"}) {
    Bytes b = read_bytes(robot / part);
    put_i32(b, 20, 0);  // num_skins: the skin names' section is read as empty
    write_bytes(robot / part, b);
  }
  fs::copy_file(robot / "tris.md2", robot / "tris (1).md2");
  const CliResult r = catalog({robot.string()}, dir / "site");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string index = read_text(dir / "site" / "index.html");
  std::vector<std::string> columns;
  for (std::size_t at = index.find("class=\"engine\">"); at != std::string::npos;
       at = index.find("class=\"engine\">", at + 1))
    columns.push_back(index.substr(at + 15, index.find('<', at) - at - 15));
  EXPECT_EQ(columns, (std::vector<std::string>{"quake2", "yamagi", "q2pro"}));
  EXPECT_NE(index.find("o-draws_nothing\" data-engine=\"0\" data-loads=\"1\"><span class=\"o-draws_nothing\">draws "
                       "nothing: <span class=\"where\">weapon soft</span>; </span><span class=\"o-loads\">loads: <span "
                       "class=\"where\">body, weapon gl</span></span>"),
            std::string::npos)
      << index;
  EXPECT_NE(index.find(">1 note</td>"), std::string::npos);
  EXPECT_EQ(index.find("draws_nothing</td>"), std::string::npos);  // words, not identifiers
  const std::string page = page_of(dir / "site", "robot");
  EXPECT_NE(page.find("<code>robot/tris (1).md2</code></td><td>note</td><td><code>PLAYER_MODEL_SKIPPED"),
            std::string::npos)
      << page;
  // The body draws everywhere; the weapon draws nothing in the software renderers.
  std::size_t body_nothing = 0, weapon_nothing = 0;
  const std::string row = "<tr data-outcome=\"draws_nothing\"><td>";
  for (std::size_t at = page.find(row); at != std::string::npos; at = page.find(row, at + 1)) {
    const std::string part = page.substr(at + row.size(), page.find(' ', at + row.size()) - at - row.size());
    body_nothing += part == "robot/tris.md2";
    weapon_nothing += part == "robot/weapon.md2";
  }
  EXPECT_EQ(body_nothing, 0u);
  EXPECT_EQ(weapon_nothing, 2u) << page;  // id's ref_soft and Yamagi's soft
}
