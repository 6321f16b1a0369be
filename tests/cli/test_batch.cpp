// Quake 2 PAK archives (the library's checks and the command line's use of them) and batch
// runs: folders, -r, content detection, -j, --fail-fast, output collisions, summaries.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli.hpp"
#include "support/gltf_reader.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;
using md2::Code;

namespace {

// A game archive: two models, the tank's skin next to it (named as the model names it), and
// one entry of each hostile kind. Record i sits at directory offset + 64 * i.
Bytes game_pak() {
  const md2::Sample s = md2::make_sample();
  md2::Model tank = s.model;
  tank.skins = {"models/monsters/tank/skin.pcx"};
  return make_pak(
      {
          {"models/monsters/tank/tris.md2", md2::encode(tank)},        // 0
          {"models/monsters/tank/skin.pcx", md2::encode_pcx(s.skin)},  // 1
          {"models/items/box/tris.md2", kTiny},                        // 2
          {"../../evil.md2", kSample},                                 // 3: traversal
          {"/abs/evil.md2", kSample},                                  // 4: absolute
          {"models/ctl\x01.md2", kSample},                             // 5: control character
          {"MODELS/Monsters/Tank/TRIS.md2", kTiny},                    // 6: repeats entry 0's name
          {"pics/readme.txt", Bytes(5, std::byte{'x'})},               // 7: not a model
      },
      {
          {"models/far/tris.md2", 1 << 20, 100},  // 8: past the end of the file
          {std::string(56, 'a'), 12, 4},          // 9: no terminator
      });
}

uint64_t record_at(const Bytes& pak, std::size_t i) { return static_cast<uint64_t>(get_i32(pak, 4)) + 64 * i; }

}  // namespace

TEST(Pak, HeaderIsChecked) {
  const Bytes good = game_pak();
  const md2::PakHeaderResult ok = md2::parse_pak_header(good, good.size());
  ASSERT_TRUE(ok.directory);
  EXPECT_EQ(ok.directory->offset, static_cast<uint64_t>(get_i32(good, 4)));
  EXPECT_EQ(ok.directory->length, 10u * 64);

  const auto error_of = [](const Bytes& b) {
    const md2::PakHeaderResult r = md2::parse_pak_header(b, b.size());
    EXPECT_FALSE(r.directory);
    return r.error ? r.error->code : Code::MD2_BAD_IDENT;
  };
  EXPECT_EQ(error_of(Bytes(good.begin(), good.begin() + 8)), Code::PAK_TRUNCATED_HEADER);
  Bytes ident = good;
  ident[0] = std::byte{'X'};
  EXPECT_EQ(error_of(ident), Code::PAK_BAD_IDENT);
  Bytes ragged = good;
  put_i32(ragged, 8, 65);  // not a whole number of records
  EXPECT_EQ(error_of(ragged), Code::PAK_DIRECTORY_OUT_OF_RANGE);
  Bytes past = good;
  put_i32(past, 4, static_cast<int32_t>(good.size()) - 63);  // the directory runs off the end
  EXPECT_EQ(error_of(past), Code::PAK_DIRECTORY_OUT_OF_RANGE);
  Bytes negative = good;
  put_i32(negative, 8, -64);
  EXPECT_EQ(error_of(negative), Code::PAK_DIRECTORY_OUT_OF_RANGE);
}

TEST(Pak, HostileEntriesAreRefusedWithTheirRecordOffsets) {
  const Bytes pak = game_pak();
  const md2::PakHeaderResult h = md2::parse_pak_header(pak, pak.size());
  ASSERT_TRUE(h.directory);
  const std::span<const std::byte> dir(pak.data() + h.directory->offset, h.directory->length);
  const md2::PakIndex index = md2::parse_pak_directory(dir, *h.directory, pak.size());

  std::vector<std::string> names;
  for (const md2::PakEntry& e : index.entries) names.push_back(e.name);
  EXPECT_EQ(names, (std::vector<std::string>{"models/monsters/tank/tris.md2", "models/monsters/tank/skin.pcx",
                                             "models/items/box/tris.md2", "pics/readme.txt"}));

  std::map<uint64_t, Code> got;
  for (const md2::Diagnostic& d : index.diagnostics) {
    got[d.offset] = d.code;
    EXPECT_EQ(d.severity, md2::Severity::warning);
    EXPECT_EQ(md2::message(d).find('{'), std::string::npos) << md2::message(d);
  }
  const std::map<uint64_t, Code> want = {
      {record_at(pak, 3), Code::PAK_ENTRY_NAME_REFUSED}, {record_at(pak, 4), Code::PAK_ENTRY_NAME_REFUSED},
      {record_at(pak, 5), Code::PAK_ENTRY_NAME_REFUSED}, {record_at(pak, 6), Code::PAK_ENTRY_DUPLICATE},
      {record_at(pak, 8), Code::PAK_ENTRY_OUT_OF_RANGE}, {record_at(pak, 9), Code::PAK_ENTRY_NAME_REFUSED},
  };
  EXPECT_EQ(got, want);
  for (const md2::Diagnostic& d : index.diagnostics)
    if (d.code == Code::PAK_ENTRY_NAME_REFUSED && d.offset == record_at(pak, 5)) {
      EXPECT_NE(md2::message(d).find("\\x01"), std::string::npos) << "control characters are shown escaped";
    }

  // Lookup ignores ASCII case, as Quake 2's does, and the first of a repeated name wins.
  const md2::PakEntry* e = index.find("Models/Monsters/TANK/tris.MD2");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->name, "models/monsters/tank/tris.md2");
  EXPECT_EQ(e->length, md2::encode([] {
                         md2::Model m = md2::make_sample().model;
                         m.skins = {"models/monsters/tank/skin.pcx"};
                         return m;
                       }())
                           .size());
  EXPECT_EQ(index.find("../../evil.md2"), nullptr);
  EXPECT_EQ(index.find("models/far/tris.md2"), nullptr);
}

TEST(Pak, UnsafePathReasons) {
  EXPECT_EQ(md2::unsafe_path_reason("models/a/tris.md2"), "");
  EXPECT_EQ(md2::unsafe_path_reason("a..b/c"), "");
  for (const char* bad : {"", "/etc/passwd", "\\x", "c:/x", "../x", "a/../../x", "a\\..\\x", "a/..", "a\tb"})
    EXPECT_NE(md2::unsafe_path_reason(bad), "") << bad;
}

TEST(Batch, InfoListsAnArchiveAndAddressesOneEntry) {
  const auto dir = temp_dir();
  const fs::path pak = dir / "pak0.pak";
  const Bytes bytes = game_pak();
  write_bytes(pak, bytes);
  CliResult r = run_cli({"info", pak.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(pak.string() + ": PAK archive, " + std::to_string(bytes.size()) +
                       " bytes, 4 usable entries, 2 models, 6 entries refused"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(pak.string() + ":models/monsters/tank/tris.md2: "), std::string::npos);
  EXPECT_NE(r.out.find(pak.string() + ":models/items/box/tris.md2: "), std::string::npos);
  EXPECT_EQ(r.out.find("evil"), std::string::npos) << "a refused entry is never inspected";
  EXPECT_NE(r.err.find(pak.string() + ":@" + std::to_string(record_at(bytes, 3)) + ": warning[PAK_ENTRY_NAME_REFUSED]"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("warning[PAK_ENTRY_OUT_OF_RANGE]"), std::string::npos);
  EXPECT_NE(r.err.find("warning[PAK_ENTRY_DUPLICATE]"), std::string::npos);
  EXPECT_NE(r.err.find("2 inputs: 2 ok"), std::string::npos) << r.err;

  // --strict refuses the archive as a whole.
  r = run_cli({"info", "--strict", pak.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("error[PAK_ENTRY_NAME_REFUSED]"), std::string::npos);

  // One entry, by name (any case); the JSON names the archive and the entry.
  r = run_cli({"info", "--json", pak.string() + ":MODELS/items/box/tris.md2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["archive"], pak.string());
  EXPECT_EQ(j["entry"], "models/items/box/tris.md2");
  EXPECT_EQ(j["header"]["num_xyz"], 3);

  // A refused or missing entry cannot be addressed.
  for (const std::string entry : {"../../evil.md2", "models/far/tris.md2", "models/none.md2"}) {
    r = run_cli({"info", pak.string() + ":" + entry});
    EXPECT_EQ(r.code, 2) << entry;
    EXPECT_NE(r.err.find(pak.string() + ":@0: error[PAK_ENTRY_NOT_FOUND]: no usable entry named " + entry),
              std::string::npos)
        << r.err;
  }

  // A broken archive is a failure with its code and offset.
  Bytes broken = bytes;
  put_i32(broken, 8, 65);
  write_bytes(dir / "broken.pak", broken);
  r = run_cli({"info", (dir / "broken.pak").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("broken.pak:@4: error[PAK_DIRECTORY_OUT_OF_RANGE]"), std::string::npos) << r.err;
}

TEST(Batch, ConvertingAnArchiveMirrorsItAndWritesNothingOutside) {
  const auto dir = temp_dir();
  write_bytes(dir / "pak0.pak", game_pak());
  const CliResult r = run_cli({"-v", "convert", (dir / "pak0.pak").string(), "--out-dir", (dir / "out").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(file_tree(dir), (std::vector<std::string>{"out/models/items/box/tris.glb",
                                                      "out/models/monsters/tank/tris.glb", "pak0.pak"}));
  // The tank's skin came from inside the archive (the archive is its game folder).
  EXPECT_NE(r.err.find("skin skin from " + (dir / "pak0.pak").string() + ":models/monsters/tank/skin.pcx (128x64)"),
            std::string::npos)
      << r.err;
  const Gltf g = Gltf::from_glb(read_bytes(dir / "out/models/monsters/tank/tris.glb"));
  ASSERT_EQ(g.j["images"].size(), 1u);
  EXPECT_EQ(g.j["images"][0]["mimeType"], "image/png");
  // The box names no skin and the archive has none beside it.
  EXPECT_NE(r.err.find("models/items/box/tris.md2:@20: warning[SKIN_NONE]"), std::string::npos) << r.err;
}

TEST(Batch, FoldersFindModelsByContentAndMirrorTheirStructure) {
  const auto dir = temp_dir();
  const fs::path in = dir / "in";
  fs::create_directories(in / "sub" / "deeper");
  write_bytes(in / "a.md2", kSample);
  write_bytes(in / "sub" / "noext", kTiny);           // a model without the extension
  write_bytes(in / "sub" / "notes.txt", Bytes(100));  // not a model: skipped
  write_bytes(in / "sub" / "deeper" / "b.MD2", kTiny);
  write_bytes(in / "sub" / "deeper" / "game.pak", make_pak({{"models/c/tris.md2", kTiny}}));

  CliResult r = run_cli({"convert", in.string(), "--out-dir", (dir / "flat").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(file_tree(dir / "flat"), (std::vector<std::string>{"a.glb"}));

  r = run_cli({"convert", "-r", in.string(), "--out-dir", (dir / "deep").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(file_tree(dir / "deep"),
            (std::vector<std::string>{"a.glb", "sub/deeper/b.glb", "sub/deeper/models/c/tris.glb", "sub/noext.glb"}));
  EXPECT_NE(r.err.find("md2tool: 4 inputs: 4 ok"), std::string::npos) << r.err;
}

TEST(Batch, OutputsDoNotDependOnTheThreadCount) {
  const auto dir = temp_dir();
  const fs::path in = dir / "in";
  fs::create_directories(in);
  for (int i = 0; i < 9; ++i) {
    md2::Model m = md2::make_sample().model;
    for (md2::Frame& f : m.frames) f.translate[0] += static_cast<float>(i);
    write_bytes(in / ("m" + std::to_string(i) + ".md2"), md2::encode(m));
  }
  write_bytes(in / "m9_broken.md2", Bytes(30));
  std::vector<CliResult> runs;
  for (const char* jobs : {"1", "2", "4"}) {
    runs.push_back(
        run_cli({"convert", in.string(), "-j", jobs, "--out-dir", (dir / (std::string("j") + jobs)).string()}));
    EXPECT_EQ(runs.back().code, 2);
  }
  const auto files = file_tree(dir / "j1");
  ASSERT_EQ(files.size(), 9u);
  for (const char* other : {"j2", "j4"}) {
    ASSERT_EQ(file_tree(dir / other), files);
    for (const std::string& f : files)
      EXPECT_EQ(read_bytes(dir / "j1" / f), read_bytes(dir / other / f)) << other << '/' << f;
  }
  // The messages too, in input order, save the summary's timing and folder names.
  const auto without_summary = [&](std::string s, const char* jobs) {
    s = s.substr(0, s.find("md2tool: 10 inputs"));
    for (std::size_t at; (at = s.find(std::string("/j") + jobs + "/")) != std::string::npos;) s.replace(at, 4, "/jN/");
    return s;
  };
  EXPECT_EQ(without_summary(runs[0].err, "1"), without_summary(runs[1].err, "2"));
  EXPECT_EQ(without_summary(runs[0].err, "1"), without_summary(runs[2].err, "4"));
  EXPECT_NE(runs[1].err.find("1 of 10 files failed:\n  " + (in / "m9_broken.md2").string() +
                             ":@30: error[MD2_TRUNCATED_HEADER]"),
            std::string::npos)
      << runs[1].err;
}

TEST(Batch, FailFastStopsAndKeepGoingIsTheDefault) {
  const auto dir = temp_dir();
  write_bytes(dir / "a_broken.md2", Bytes(30));
  write_bytes(dir / "b.md2", kSample);
  write_bytes(dir / "c.md2", kSample);
  CliResult r = run_cli({"convert", "-j", "1", "--fail-fast", (dir / "a_broken.md2").string(), (dir / "b.md2").string(),
                         (dir / "c.md2").string(), "--out-dir", (dir / "ff").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(dir / "ff" / "b.glb"));
  EXPECT_NE(r.err.find("3 inputs: 0 ok, 1 failed, 2 not run (stopped)"), std::string::npos) << r.err;

  r = run_cli({"convert", "-j", "1", "--keep-going", (dir / "a_broken.md2").string(), (dir / "b.md2").string(),
               (dir / "c.md2").string(), "--out-dir", (dir / "all").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(fs::exists(dir / "all" / "b.glb"));
  EXPECT_TRUE(fs::exists(dir / "all" / "c.glb"));
  EXPECT_EQ(run_cli({"convert", "--keep-going", "--fail-fast", (dir / "b.md2").string()}).code, 1);
}

TEST(Batch, TwoInputsWithOneOutputAreRefused) {
  const auto dir = temp_dir();
  fs::create_directories(dir / "x");
  fs::create_directories(dir / "y");
  write_bytes(dir / "x" / "tris.md2", kSample);
  write_bytes(dir / "y" / "tris.md2", kTiny);
  const CliResult r = run_cli({"convert", (dir / "x" / "tris.md2").string(), (dir / "y" / "tris.md2").string(),
                               "--out-dir", (dir / "out").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find((dir / "y" / "tris.md2").string() + ": error[OUTPUT_COLLISION]"), std::string::npos) << r.err;
  // The first keeps its output; the second never overwrote it.
  const Gltf g = Gltf::from_glb(read_bytes(dir / "out" / "tris.glb"));
  EXPECT_EQ(g.j["meshes"][0]["primitives"][0]["targets"].size(), md2::make_sample().model.frames.size() - 1);
}

TEST(Batch, JsonIsOneObjectPerInputThenASummary) {
  const auto dir = temp_dir();
  write_bytes(dir / "a.md2", kSample);
  write_bytes(dir / "b.md2", Bytes(3));
  const CliResult r = run_cli(
      {"convert", "--json", (dir / "a.md2").string(), (dir / "b.md2").string(), "--out-dir", (dir / "out").string()});
  EXPECT_EQ(r.code, 2);
  std::istringstream lines(r.out);
  std::vector<nlohmann::json> docs;
  for (std::string line; std::getline(lines, line);) docs.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(docs.size(), 3u);
  EXPECT_EQ(docs[0]["ok"], true);
  EXPECT_EQ(docs[0]["outputs"], nlohmann::json::array({(dir / "out" / "a.glb").generic_string()}));
  EXPECT_EQ(docs[0]["bytes_in"], kSample.size());
  EXPECT_EQ(docs[0]["bytes_out"], fs::file_size(dir / "out" / "a.glb"));
  EXPECT_EQ(docs[1]["ok"], false);
  EXPECT_EQ(docs[1]["exit"], 2);
  EXPECT_NE(docs[1]["error"].get<std::string>().find("error[MD2_TRUNCATED_HEADER]"), std::string::npos);
  const nlohmann::json& s = docs[2]["summary"];
  EXPECT_EQ(s["inputs"], 2);
  EXPECT_EQ(s["ok"], 1);
  EXPECT_EQ(s["failed"], 1);
  EXPECT_EQ(s["bytes_out"], docs[0]["bytes_out"]);
  EXPECT_EQ(s["failures"][0]["file"], (dir / "b.md2").string());
}

TEST(Batch, ProgressBarOnlyOnATerminal) {
  const auto dir = temp_dir();
  write_bytes(dir / "a.md2", kSample);
  write_bytes(dir / "b.md2", kSample);
  const std::vector<std::string> args = {"info", (dir / "a.md2").string(), (dir / "b.md2").string()};
  std::ostringstream out, err;
  EXPECT_EQ(md2tool::run(args, out, err, true), 0);
  EXPECT_NE(err.str().find("\r\033[K"), std::string::npos) << "the bar is cleared before output";
  const CliResult plain = run_cli(args);
  EXPECT_EQ(plain.err.find('\r'), std::string::npos);
  EXPECT_EQ(plain.err.find("\033["), std::string::npos);
}

TEST(Batch, AnEmptyFolderSaysSo) {
  const auto dir = temp_dir();
  fs::create_directories(dir / "empty");
  write_bytes(dir / "empty" / "readme.txt", Bytes(10));
  const CliResult r = run_cli({"convert", (dir / "empty").string(), "--out-dir", (dir / "out").string()});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.err.find("no models found"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}
