// md2tool convert through run_md2tool(): outputs, skin lookup and its refusals, clips files, failures
// that leave nothing behind.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <csignal>
#include <cstdlib>
#include <sstream>

#include "cli/cli.hpp"
#include "support/gltf_reader.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {
using Result = CliResult;
Result run_md2tool(const std::vector<std::string>& args) { return run_cli(args); }
std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}
md2::Model model_with_skins(std::vector<std::string> names) {
  md2::Model m = md2::make_sample().model;
  m.skins = std::move(names);
  return m;
}
}  // namespace

TEST(Convert, SampleToGlbWithItsSkin) {
  const auto dir = temp_dir();
  write_sample(dir);
  const Result r = run_md2tool({"convert", "-v", (dir / "sample.md2").string(), "-o", (dir / "out.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("vertices 48 in, 121 out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("18 morph targets"), std::string::npos) << r.err;
  const Gltf g = Gltf::from_glb(read_bytes(dir / "out.glb"));
  EXPECT_EQ(g.j["images"].size(), 1u);
  EXPECT_EQ(g.j["animations"].size(), 4u);
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"out.glb", "sample.md2", "skin.pcx"}));  // no temp files left
}

TEST(Convert, GltfWritesBinAndPngBesideIt) {
  const auto dir = temp_dir();
  write_sample(dir);
  fs::create_directories(dir / "out");
  const Result r = run_md2tool({"convert", (dir / "sample.md2").string(), "-o", (dir / "out" / "robot.gltf").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(files_in(dir / "out"), (std::vector<std::string>{"robot.bin", "robot.gltf", "robot_skin0.png"}));
  const auto j = nlohmann::json::parse(read_text(dir / "out" / "robot.gltf"));
  EXPECT_EQ(j["buffers"][0]["byteLength"], fs::file_size(dir / "out" / "robot.bin"));
}

TEST(Convert, OutDirForSeveralInputs) {
  const auto dir = temp_dir();
  write_sample(dir);
  fs::copy_file(dir / "sample.md2", dir / "second.md2");
  const Result r = run_md2tool(
      {"convert", (dir / "sample.md2").string(), (dir / "second.md2").string(), "--out-dir", (dir / "o").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(files_in(dir / "o"), (std::vector<std::string>{"sample.glb", "second.glb"}));
}

TEST(Convert, SkinFoundUnderGameDirAndByOtherExtension) {
  const auto dir = temp_dir();
  const md2::Sample s = md2::make_sample();
  // Named players/robot/red.pcx; the game folder has it.
  fs::create_directories(dir / "game" / "players" / "robot");
  fs::create_directories(dir / "model");
  write_bytes(dir / "model" / "tris.md2",
              md2::encode(model_with_skins({"players/robot/red.pcx", "players/robot/blue.pcx"})));
  write_bytes(dir / "game" / "players" / "robot" / "red.pcx", md2::encode_pcx(s.skin));
  // blue.pcx exists only beside the model, as BLUE.PNG.
  md2::IndexedImage blue = s.skin;
  blue.palette[1] = {20, 20, 230};
  write_bytes(dir / "model" / "BLUE.PNG", md2::encode_png(md2::to_rgba(blue)));
  const Result r = run_md2tool({"convert", (dir / "model" / "tris.md2").string(), "--game-dir", (dir / "game").string(),
                                "-o", (dir / "t.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const Gltf g = Gltf::from_glb(read_bytes(dir / "t.glb"));
  EXPECT_EQ(g.j["images"].size(), 2u);
  EXPECT_EQ(g.j["extensions"]["KHR_materials_variants"]["variants"][0]["name"], "red");
}

TEST(Convert, SkinNamesLeavingTheRootsAreRefusedAndNeverRead) {
  const auto dir = temp_dir();
  const md2::Sample s = md2::make_sample();
  fs::create_directories(dir / "model");
  // A real image outside the model folder, reachable by '..', an absolute path, and a link.
  write_bytes(dir / "secret.pcx", md2::encode_pcx(s.skin));
  fs::create_symlink(dir / "secret.pcx", dir / "model" / "link.pcx");
  write_bytes(dir / "model" / "tris.md2",
              md2::encode(model_with_skins({"../secret.pcx", (dir / "secret.pcx").string(), "link.pcx"})));
  const Result r = run_md2tool({"convert", (dir / "model" / "tris.md2").string(), "-o", (dir / "t.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  std::size_t refused = 0;
  for (std::size_t at = r.err.find("SKIN_PATH_REFUSED"); at != std::string::npos;
       at = r.err.find("SKIN_PATH_REFUSED", at + 1))
    ++refused;
  EXPECT_EQ(refused, 3u) << r.err;
  EXPECT_NE(r.err.find("warning[SKIN_NONE]"), std::string::npos);
  EXPECT_NE(r.err.find("tris.md2:@68: warning[SKIN_PATH_REFUSED]"), std::string::npos) << r.err;
  const Gltf g = Gltf::from_glb(read_bytes(dir / "t.glb"));
  EXPECT_FALSE(g.j.contains("images"));
  // --strict makes the refusal an error: nothing is written.
  fs::remove(dir / "t.glb");
  const Result strict =
      run_md2tool({"convert", "--strict", (dir / "model" / "tris.md2").string(), "-o", (dir / "t.glb").string()});
  EXPECT_EQ(strict.code, md2tool::kExitBadInput);
  EXPECT_FALSE(fs::exists(dir / "t.glb"));
}

TEST(Convert, MissingSkinWarnsAndGuessesBesideTheModel) {
  const auto dir = temp_dir();
  const md2::Sample s = md2::make_sample();
  write_bytes(dir / "robot.md2", md2::encode(model_with_skins({"models/robot/none.pcx"})));
  Result r = run_md2tool({"convert", (dir / "robot.md2").string(), "-o", (dir / "a.glb").string()});
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.err.find("robot.md2:@68: warning[SKIN_NOT_FOUND]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("warning[SKIN_NONE]"), std::string::npos);
  write_bytes(dir / "robot.png", md2::encode_png(md2::to_rgba(s.skin)));
  r = run_md2tool({"convert", (dir / "robot.md2").string(), "-o", (dir / "b.glb").string()});
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.err.find("note[SKIN_GUESSED]: no named skin was found; using robot.png"), std::string::npos) << r.err;
  EXPECT_EQ(Gltf::from_glb(read_bytes(dir / "b.glb")).j["images"].size(), 1u);
}

TEST(Convert, BrokenSkinImageIsReportedAgainstTheImage) {
  const auto dir = temp_dir();
  write_sample(dir);
  Bytes pcx = read_bytes(dir / "skin.pcx");
  pcx.resize(pcx.size() - 769);  // palette gone
  write_bytes(dir / "skin.pcx", pcx);
  const Result r = run_md2tool({"convert", (dir / "sample.md2").string(), "-o", (dir / "a.glb").string()});
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.err.find("skin.pcx:@"), std::string::npos) << r.err;
  // A PCX with no palette of its own is drawn in the engine's colours, as Quake 2 draws skins.
  EXPECT_NE(r.err.find("note[IMAGE_PCX_FALLBACK_PALETTE]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("built-in Quake 2 palette"), std::string::npos) << r.err;
}

TEST(Convert, SkinFlagOverrides) {
  const auto dir = temp_dir();
  write_sample(dir);
  write_bytes(dir / "other.png", md2::encode_png(md2::to_rgba(md2::make_sample().skin)));
  const Result r = run_md2tool({"convert", (dir / "sample.md2").string(), "--skin", (dir / "other.png").string(),
                                "--skin", (dir / "skin.pcx").string(), "-o", (dir / "a.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const Gltf g = Gltf::from_glb(read_bytes(dir / "a.glb"));
  EXPECT_EQ(g.j["materials"][0]["name"], "other");
  EXPECT_EQ(g.j["materials"].size(), 2u);
}

TEST(Convert, ClipsFile) {
  const auto dir = temp_dir();
  write_sample(dir);
  std::ofstream(dir / "clips.txt") << "# name first last [fps] [loop|once]\nidle 0 3 5\nfall 14 18 once\n";
  Result r = run_md2tool({"convert", (dir / "sample.md2").string(), "--clips", (dir / "clips.txt").string(), "-o",
                          (dir / "a.glb").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const Gltf g = Gltf::from_glb(read_bytes(dir / "a.glb"));
  ASSERT_EQ(g.j["animations"].size(), 2u);
  EXPECT_EQ(g.j["animations"][0]["name"], "idle");
  const auto times = g.read(g.j["animations"][0]["samplers"][0]["input"]);
  EXPECT_EQ(times.size(), 5u);                                                 // 4 frames + closing key
  EXPECT_NEAR(times[1], 0.2, 1e-6);                                            // 5 fps
  EXPECT_EQ(g.read(g.j["animations"][1]["samplers"][0]["input"]).size(), 5u);  // once: no closing key

  std::ofstream(dir / "bad.txt") << "idle 0 3\nwalk 5\n";
  r = run_md2tool({"convert", (dir / "sample.md2").string(), "--clips", (dir / "bad.txt").string(), "-o",
                   (dir / "b.glb").string()});
  EXPECT_EQ(r.code, md2tool::kExitBadInput);
  EXPECT_NE(r.err.find("bad.txt:@9: error[CLIPS_SYNTAX]: line 2"), std::string::npos) << r.err;
  std::ofstream(dir / "range.txt") << "idle 0 30\n";
  r = run_md2tool({"convert", (dir / "sample.md2").string(), "--clips", (dir / "range.txt").string(), "-o",
                   (dir / "b.glb").string()});
  EXPECT_EQ(r.code, md2tool::kExitBadInput);
  EXPECT_NE(r.err.find("error[CLIPS_RANGE]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "b.glb"));
}

TEST(Convert, BadInputWritesNothing) {
  const auto dir = temp_dir();
  Bytes b = sample_bytes();
  b.resize(b.size() - 5);
  write_bytes(dir / "cut.md2", b);
  const Result r = run_md2tool({"convert", (dir / "cut.md2").string(), "--out-dir", (dir / "o").string()});
  EXPECT_EQ(r.code, md2tool::kExitBadInput);
  EXPECT_NE(r.err.find("cut.md2:@64: error[MD2_OFS_END_OUT_OF_BOUNDS]"), std::string::npos) << r.err;
  EXPECT_TRUE(files_in(dir / "o").empty());
}

TEST(Convert, UnwritableOutputExitsFourAndLeavesNothing) {
  const auto dir = temp_dir();
  write_sample(dir);
  const Result r =
      run_md2tool({"convert", (dir / "sample.md2").string(), "-o", (dir / "no" / "such" / "x.glb").string()});
  EXPECT_EQ(r.code, md2tool::kExitCannotWrite);
  EXPECT_NE(r.err.find("error[IO_WRITE]"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "no"));
}

TEST(Convert, UsageErrors) {
  const auto dir = temp_dir();
  write_sample(dir);
  const std::string in = (dir / "sample.md2").string();
  EXPECT_EQ(run_md2tool({"convert", in, in, "-o", (dir / "x.glb").string()}).code, md2tool::kExitUsage);
  EXPECT_EQ(run_md2tool({"convert", in, "-o", (dir / "x.fbx").string()}).code, md2tool::kExitUsage);
  EXPECT_EQ(run_md2tool({"convert", in, "--fps", "0", "-o", (dir / "x.glb").string()}).code, md2tool::kExitUsage);
  EXPECT_EQ(run_md2tool({"convert", in, "--interpolation", "cubic"}).code, md2tool::kExitUsage);
  EXPECT_EQ(run_md2tool({"convert", in, "--clips", "nonsense"}).code, md2tool::kExitUsage);
  EXPECT_EQ(run_md2tool({"convert", in, "--base-frame", "99", "-o", (dir / "x.glb").string()}).code,
            md2tool::kExitUsage);
  EXPECT_FALSE(fs::exists(dir / "x.glb"));
}

TEST(Convert, OutputOverTheCapIsRefusedBeforeWriting) {
  const auto dir = temp_dir();
  write_sample(dir);
  const Result r =
      run_md2tool({"--max-output", "1000", "convert", (dir / "sample.md2").string(), "-o", (dir / "big.glb").string()});
  EXPECT_EQ(r.code, md2tool::kExitCannotWrite);
  EXPECT_NE(r.err.find("over the --max-output cap of 1000"), std::string::npos) << r.err;
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"sample.md2", "skin.pcx"}));
}

TEST(Convert, GltfSideFilesAreRemovedWhenTheGltfCannotBeWritten) {
  const auto dir = temp_dir();
  write_sample(dir);
  fs::create_directories(dir / "o" / "robot.gltf");  // a folder where the file should go
  const Result r = run_md2tool({"convert", (dir / "sample.md2").string(), "-o", (dir / "o" / "robot.gltf").string()});
  EXPECT_EQ(r.code, md2tool::kExitCannotWrite);
  EXPECT_EQ(files_in(dir / "o"), (std::vector<std::string>{"robot.gltf"}));  // only the folder we made
}

// Ctrl-C (SIGINT) or SIGTERM at the worst moment — the temporary file complete, not yet renamed
// into place — leaves no file at all: the handler removes the temporary file, then the process
// dies of the signal. The signal is injected by the binary itself (MD2TOOL_TEST_SIGNAL_BEFORE_RENAME).
TEST(Convert, InterruptedConversionLeavesNoFile) {
  const auto dir = temp_dir();
  write_sample(dir);
  fs::create_directories(dir / "out");
  for (const int sig : {SIGINT, SIGTERM}) {
    const std::string cmd = "MD2TOOL_TEST_SIGNAL_BEFORE_RENAME=" + std::to_string(sig) +
                            " '" MD2TOOL_BINARY "' -q convert '" + (dir / "sample.md2").string() + "' -o '" +
                            (dir / "out" / "s.glb").string() + "' 2>/dev/null";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig) << "the shell reports the child's death by the signal";
    EXPECT_TRUE(fs::is_empty(dir / "out")) << "a temporary or partial file was left behind";
  }
  // Without the injection the same command writes the file.
  const std::string ok = "'" MD2TOOL_BINARY "' -q convert '" + (dir / "sample.md2").string() + "' -o '" +
                         (dir / "out" / "s.glb").string() + "'";
  EXPECT_EQ(std::system(ok.c_str()), 0);
  EXPECT_TRUE(fs::exists(dir / "out" / "s.glb"));
}
