// --files-from LIST (and -0): inputs named by a list, as find and xargs write them; --relative-to
// for mirrored outputs of listed files; JSON lines that merge across runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli.hpp"
#include "inputs/batch.hpp"
#include "inputs/inputs.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

md2tool::PathList list_of(const std::string& text, bool nul = false) {
  std::istringstream in(text);
  return md2tool::read_path_list(in, nul);
}

void write_text(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

// Every line of a --json run: each must be one JSON object.
std::vector<nlohmann::json> json_lines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << "not JSON: " << line;
    EXPECT_TRUE(j.is_object()) << line;
    lines.push_back(std::move(j));
  }
  return lines;
}

}  // namespace

TEST(FilesFrom, ReadsOnePathALine) {
  const md2tool::PathList l = list_of("a.md2\nsub dir/b.md2\n");
  EXPECT_TRUE(l.error.empty()) << l.error;
  EXPECT_EQ(l.paths, (std::vector<std::string>{"a.md2", "sub dir/b.md2"}));
  // No newline at the end: the last line still counts.
  EXPECT_EQ(list_of("a.md2\nb.md2").paths, (std::vector<std::string>{"a.md2", "b.md2"}));
}

TEST(FilesFrom, DropsCrAndSkipsEmptyLines) {
  EXPECT_EQ(list_of("a.md2\r\n\r\n\nb.md2\r\n\n").paths, (std::vector<std::string>{"a.md2", "b.md2"}));
  EXPECT_TRUE(list_of("").paths.empty());
  EXPECT_TRUE(list_of("\n\n\r\n").error.empty());
}

TEST(FilesFrom, ReadsNulSeparatedLists) {
  using namespace std::string_literals;
  // A name may hold a newline (or end in '\r'): only NUL ends it.
  const md2tool::PathList l = list_of("a.md2\0odd\nname.md2\0\0c\r.md2\0"s, true);
  EXPECT_TRUE(l.error.empty()) << l.error;
  EXPECT_EQ(l.paths, (std::vector<std::string>{"a.md2", "odd\nname.md2", "c\r.md2"}));
  EXPECT_EQ(list_of("a.md2\0b.md2"s, true).paths, (std::vector<std::string>{"a.md2", "b.md2"}));
  // A -print0 list read as lines is refused, not split into wrong paths.
  const md2tool::PathList wrong = list_of("a.md2\0b.md2\0"s, false);
  EXPECT_TRUE(wrong.paths.empty());
  EXPECT_NE(wrong.error.find("-0"), std::string::npos) << wrong.error;
  EXPECT_EQ(wrong.offset, 5u) << "the NUL byte's offset";
}

TEST(FilesFrom, BoundsEachEntry) {
  const std::string longest(md2tool::kMaxListEntry, 'x');
  EXPECT_EQ(list_of(longest + "\r\n").paths, (std::vector<std::string>{longest}));
  EXPECT_EQ(list_of(longest).paths.size(), 1u);
  const md2tool::PathList l = list_of("a.md2\n" + longest + "y\nb.md2\n");
  EXPECT_TRUE(l.paths.empty());
  EXPECT_NE(l.error.find("entry 2 is longer than 4096 bytes"), std::string::npos) << l.error;
  EXPECT_EQ(l.offset, 6u) << "where entry 2 starts";
  EXPECT_FALSE(list_of(longest + "y").error.empty());
  EXPECT_FALSE(list_of(longest + "yy", true).error.empty());
}

TEST(FilesFrom, ListAndArgumentsTogether) {
  const auto dir = temp_dir();
  fs::create_directories(dir / "folder" / "sub");
  write_bytes(dir / "a.md2", kSample);
  write_bytes(dir / "b.md2", kTiny);
  write_bytes(dir / "folder" / "sub" / "c.md2", kTiny);
  write_bytes(dir / "game.pak", make_pak({{"models/box/tris.md2", kTiny}, {"models/tank/tris.md2", kSample}}));
  // CRLF, an empty line, a folder, an archive's entry.
  write_text(dir / "list.txt", (dir / "b.md2").string() + "\r\n\r\n" + (dir / "folder").string() + "\n" +
                                   (dir / "game.pak").string() + ":models/tank/tris.md2\n");
  const CliResult r =
      run_cli({"info", (dir / "a.md2").string(), "--files-from", (dir / "list.txt").string(), "-r", "--json"});
  EXPECT_EQ(r.code, 0) << r.err;
  const std::vector<nlohmann::json> lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 5u) << r.out;
  // The arguments first, then the list in its order.
  EXPECT_EQ(lines[0]["file"], (dir / "a.md2").string());
  EXPECT_EQ(lines[1]["file"], (dir / "b.md2").string());
  EXPECT_EQ(lines[2]["file"], (dir / "folder" / "sub" / "c.md2").string());
  EXPECT_EQ(lines[3]["file"], (dir / "game.pak").string() + ":models/tank/tris.md2");
  EXPECT_EQ(lines[4]["summary"]["inputs"], 4);
  EXPECT_EQ(lines[4]["summary"]["ok"], 4);
}

TEST(FilesFrom, NulListWithoutArguments) {
  const auto dir = temp_dir();
  write_bytes(dir / "a.md2", kSample);
  write_bytes(dir / "b.md2", kTiny);
  const std::string list = (dir / "a.md2").string() + '\0' + (dir / "b.md2").string() + '\0';
  write_text(dir / "list0", list);
  const CliResult r =
      run_cli({"convert", "--files-from", (dir / "list0").string(), "-0", "--out-dir", (dir / "out").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(file_tree(dir / "out"), (std::vector<std::string>{"a.glb", "b.glb"}));
  // -0 means nothing without a list.
  EXPECT_EQ(run_cli({"convert", (dir / "a.md2").string(), "-0", "-o", (dir / "x.glb").string()}).code, 1);
}

TEST(FilesFrom, AListOfOneIsABatch) {
  const auto dir = temp_dir();
  write_bytes(dir / "a.md2", kSample);
  write_text(dir / "list.txt", (dir / "a.md2").string() + "\n");
  const CliResult r = run_cli({"info", "--json", "--files-from", (dir / "list.txt").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  const std::vector<nlohmann::json> lines = json_lines(r.out);  // compact, and a summary: shards merge alike
  ASSERT_EQ(lines.size(), 2u) << r.out;
  EXPECT_EQ(lines[1]["summary"]["inputs"], 1);
}

TEST(FilesFrom, AMissingListIsAnError) {
  const auto dir = temp_dir();
  write_bytes(dir / "a.md2", kSample);
  const std::string missing = (dir / "nope.txt").string();
  const CliResult r =
      run_cli({"convert", (dir / "a.md2").string(), "--files-from", missing, "--out-dir", (dir / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(missing + ": error[IO_READ]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out")) << "nothing runs when the list cannot be read";
  const CliResult folder = run_cli({"info", "--files-from", dir.string()});
  EXPECT_EQ(folder.code, 2);
  EXPECT_NE(folder.err.find("not a folder"), std::string::npos) << folder.err;
}

TEST(FilesFrom, ATooLongLineIsAnError) {
  const auto dir = temp_dir();
  write_bytes(dir / "a.md2", kSample);
  write_text(dir / "list.txt", (dir / "a.md2").string() + "\n" + std::string(5000, 'x') + "\n");
  const CliResult r = run_cli({"info", "--files-from", (dir / "list.txt").string()});
  EXPECT_EQ(r.code, 2);
  const std::string at = ":@" + std::to_string((dir / "a.md2").string().size() + 1);
  EXPECT_NE(r.err.find("list.txt" + at + ": error[INPUT_LIST]: entry 2 is longer than 4096 bytes"), std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(FilesFrom, NeitherFilesNorListIsAUsageError) {
  for (const char* command : {"info", "convert", "bake-frames", "render-thumbnail"}) {
    const CliResult r = run_cli({command});
    EXPECT_EQ(r.code, 1) << command;
    EXPECT_NE(r.err.find("no inputs"), std::string::npos) << command << ": " << r.err;
    EXPECT_NE(r.err.find("--files-from"), std::string::npos) << r.err;
  }
  // Every command takes the flags.
  for (const char* command : {"info", "convert", "bake-frames", "render-thumbnail"}) {
    const CliResult help = run_cli({command, "--help"});
    EXPECT_NE(help.out.find("--files-from"), std::string::npos) << command;
    EXPECT_NE(help.out.find("--null"), std::string::npos) << command;
  }
}

TEST(FilesFrom, AnEmptyListHasNoModels) {
  const auto dir = temp_dir();
  write_text(dir / "list.txt", "\n");
  const CliResult r =
      run_cli({"convert", "--files-from", (dir / "list.txt").string(), "--json", "--out-dir", (dir / "out").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("no models found"), std::string::npos) << r.err;
  const std::vector<nlohmann::json> lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 1u) << r.out;
  EXPECT_EQ(lines[0]["summary"]["inputs"], 0);
}

// Listed files mirror their folders below --relative-to, as -r over that folder names them,
// so shards of one tree never write the same output.
TEST(FilesFrom, RelativeToMirrorsListedFiles) {
  const auto dir = temp_dir();
  const fs::path root = dir / "root";
  fs::create_directories(root / "x" / "deep");
  fs::create_directories(root / "y");
  write_bytes(root / "x" / "deep" / "tris.md2", kTiny);
  write_bytes(root / "y" / "tris.md2", kSample);
  write_bytes(root / "y" / "game.pak", make_pak({{"models/box/tris.md2", kTiny}}));
  const CliResult whole = run_cli({"convert", "-r", root.string(), "--out-dir", (dir / "whole").string()});
  EXPECT_EQ(whole.code, 0) << whole.err;

  // Without --relative-to the two tris.md2 collide.
  write_text(dir / "list.txt",
             (root / "x" / "deep" / "tris.md2").string() + "\n" + (root / "y" / "tris.md2").string() + "\n");
  const CliResult flat =
      run_cli({"convert", "--files-from", (dir / "list.txt").string(), "--out-dir", (dir / "flat").string()});
  EXPECT_EQ(flat.code, 1);
  EXPECT_NE(flat.err.find("error[OUTPUT_COLLISION]"), std::string::npos) << flat.err;

  // In two shards, one of them an archive and a folder, from a relative path with a trailing '/'.
  write_text(dir / "shard1.txt", (root / "y" / "game.pak").string() + "\n" + (root / "x").string() + "\n");
  write_text(dir / "shard2.txt", (root / "y" / "tris.md2").string() + "\n");
  for (const char* shard : {"shard1.txt", "shard2.txt"}) {
    const CliResult r = run_cli({"convert", "-r", "--files-from", (dir / shard).string(), "--relative-to",
                                 root.string() + "/", "--out-dir", (dir / "sharded").string()});
    EXPECT_EQ(r.code, 0) << r.err;
  }
  EXPECT_EQ(file_tree(dir / "sharded"), file_tree(dir / "whole"));
  EXPECT_EQ(file_tree(dir / "whole"),
            (std::vector<std::string>{"x/deep/tris.glb", "y/models/box/tris.glb", "y/tris.glb"}));
  for (const std::string& f : file_tree(dir / "whole"))
    EXPECT_EQ(read_bytes(dir / "whole" / f), read_bytes(dir / "sharded" / f)) << f;

  // ARCHIVE:ENTRY too.
  const CliResult entry = run_cli({"convert", (root / "y" / "game.pak").string() + ":models/box/tris.md2",
                                   "--relative-to", root.string(), "--out-dir", (dir / "entry").string()});
  EXPECT_EQ(entry.code, 0) << entry.err;
  EXPECT_EQ(file_tree(dir / "entry"), (std::vector<std::string>{"y/models/box/tris.glb"}));

  // An input outside the base is refused; the others run.
  write_bytes(dir / "outside.md2", kTiny);
  const CliResult out = run_cli({"convert", (dir / "outside.md2").string(), (root / "y" / "tris.md2").string(),
                                 "--relative-to", root.string(), "--out-dir", (dir / "o").string()});
  EXPECT_EQ(out.code, 1);
  EXPECT_NE(out.err.find((dir / "outside.md2").string() + ": error[USAGE]: not below --relative-to"), std::string::npos)
      << out.err;
  EXPECT_EQ(file_tree(dir / "o"), (std::vector<std::string>{"y/tris.glb"}));
}

// The lines of several runs, concatenated, still parse one by one, and what a merge needs is
// on each: the input, ok, its exit code, its outputs; the summaries' counts add up.
TEST(FilesFrom, JsonLinesOfSeveralRunsMerge) {
  const auto dir = temp_dir();
  fs::create_directories(dir / "in");
  write_bytes(dir / "in" / "a.md2", kSample);
  write_bytes(dir / "in" / "b.md2", kTiny);
  Bytes broken = kTiny;
  broken.resize(40);
  write_bytes(dir / "in" / "c.md2", broken);
  write_text(dir / "one.txt", (dir / "in" / "a.md2").string() + "\n" + (dir / "in" / "c.md2").string() + "\n");
  write_text(dir / "two.txt", (dir / "in" / "b.md2").string() + "\n");
  std::string all;
  for (const char* shard : {"one.txt", "two.txt"}) {
    const CliResult r = run_cli({"convert", "--files-from", (dir / shard).string(), "--relative-to",
                                 (dir / "in").string(), "--out-dir", (dir / "out").string(), "--json", "-v"});
    EXPECT_EQ(r.code, std::string(shard) == "one.txt" ? 2 : 0) << r.err;
    all += r.out;
  }
  const std::vector<nlohmann::json> lines = json_lines(all);
  ASSERT_EQ(lines.size(), 5u) << all;
  std::size_t inputs = 0, ok = 0, failed = 0, per_input = 0;
  for (const nlohmann::json& j : lines) {
    if (j.contains("summary")) {
      inputs += j["summary"]["inputs"].get<std::size_t>();
      ok += j["summary"]["ok"].get<std::size_t>();
      failed += j["summary"]["failed"].get<std::size_t>();
      EXPECT_TRUE(j["summary"].contains("exit"));
      continue;
    }
    ++per_input;
    for (const char* key : {"file", "ok", "exit", "outputs", "error"})
      EXPECT_TRUE(j.contains(key)) << key << ": " << j.dump();
    EXPECT_EQ(j["ok"].get<bool>(), j["exit"].get<int>() == 0);
  }
  EXPECT_EQ(per_input, 3u);
  EXPECT_EQ(inputs, 3u);
  EXPECT_EQ(ok, 2u);
  EXPECT_EQ(failed, 1u);
  EXPECT_EQ(lines[1]["file"], (dir / "in" / "c.md2").string());
  EXPECT_EQ(lines[1]["exit"], 2);
  EXPECT_EQ(lines[2]["summary"]["exit"], 2);
  EXPECT_EQ(lines[0]["outputs"][0], (dir / "out" / "a.glb").string());

  // bake-frames's own objects are one a line too; an input that failed before its report gets
  // the generic object, so it has a line as well.
  const CliResult bake = run_cli({"bake-frames", "--files-from", (dir / "one.txt").string(), "--json", "--out-dir",
                                  (dir / "baked").string(), "--format", "md2"});
  EXPECT_EQ(bake.code, 2) << bake.err;
  const std::vector<nlohmann::json> baked = json_lines(bake.out);
  ASSERT_EQ(baked.size(), 3u) << bake.out;
  EXPECT_EQ(baked[0]["schema"], "md2tool.bake/1");
  EXPECT_EQ(baked[1]["file"], (dir / "in" / "c.md2").string());
  EXPECT_EQ(baked[1]["ok"], false);
  EXPECT_EQ(baked[1]["exit"], 2);
  EXPECT_EQ(baked[2]["summary"]["failed"], 1);
}
