// The command line, called in-process through run().
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli.hpp"
#include "support/helpers.hpp"

using namespace md2test;

namespace {
using Result = CliResult;
Result run(const std::vector<std::string>& args) { return run_cli(args); }
}  // namespace

TEST(Cli, VersionAndHelp) {
  Result r = run({"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("md2tool 0."), std::string::npos);
  r = run({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("info"), std::string::npos);
  r = run({"info", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--strict"), std::string::npos);
  EXPECT_NE(r.out.find("--clips"), std::string::npos);
}

TEST(Cli, UsageErrorsExitOne) {
  EXPECT_EQ(run({}).code, md2tool::kExitUsage);
  Result r = run({"info", "--no-such-flag", "x.md2"});
  EXPECT_EQ(r.code, md2tool::kExitUsage);
  EXPECT_NE(r.err.find("--no-such-flag"), std::string::npos);
  EXPECT_EQ(run({"info"}).code, md2tool::kExitUsage);
  EXPECT_EQ(run({"info", "--clips", "bogus", "x.md2"}).code, md2tool::kExitUsage);
  EXPECT_EQ(run({"frobnicate"}).code, md2tool::kExitUsage);
}

TEST(Cli, InfoOnTheSample) {
  const auto dir = temp_dir();
  ASSERT_EQ(run({"make-sample", "-q", "-o", dir.string()}).code, 0);
  ASSERT_TRUE(std::filesystem::exists(dir / "sample.md2"));
  ASSERT_TRUE(std::filesystem::exists(dir / "skin.pcx"));
  const Result r = run({"info", (dir / "sample.md2").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("frames 19"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("death"), std::string::npos);
  EXPECT_NE(r.out.find("    q2pro: loads\n"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");
}

TEST(Cli, InfoJsonIsOneDocumentWithTheDocumentedFields) {
  const auto dir = temp_dir();
  write_bytes(dir / "s.md2", sample_bytes());
  const Result r = run({"info", "--json", "--frames", (dir / "s.md2").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["schema"], "md2tool.info/1");
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["header"]["num_frames"], 19);
  EXPECT_EQ(j["header"]["num_xyz"], 48);
  EXPECT_EQ(j["clips"].size(), 4u);
  EXPECT_EQ(j["clips"][3]["name"], "death");
  EXPECT_EQ(j["clips"][3]["loop"], false);
  EXPECT_EQ(j["frames"].size(), 19u);
  EXPECT_EQ(j["engines"].size(), 3u);
  EXPECT_TRUE(j["diagnostics"].empty());
}

TEST(Cli, BadInputNamesFileOffsetAndCode) {
  const auto dir = temp_dir();
  Bytes b = sample_bytes();
  put_i32(b, md2::field::ofs_frames, static_cast<int32_t>(b.size()));
  write_bytes(dir / "bad.md2", b);
  const Result r = run({"info", (dir / "bad.md2").string()});
  EXPECT_EQ(r.code, md2tool::kExitBadInput);
  EXPECT_NE(r.err.find("bad.md2:@56: error[MD2_SECTION_OUT_OF_BOUNDS]"), std::string::npos) << r.err;
}

TEST(Cli, StrictTurnsAWarningIntoFailure) {
  const auto dir = temp_dir();
  Bytes b = sample_bytes();
  b.push_back(std::byte{0});
  write_bytes(dir / "t.md2", b);
  Result r = run({"info", (dir / "t.md2").string()});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.err.find("warning[MD2_TRAILING_BYTES]"), std::string::npos);
  r = run({"info", "--strict", (dir / "t.md2").string()});
  EXPECT_EQ(r.code, md2tool::kExitBadInput);
  EXPECT_NE(r.err.find("error[MD2_TRAILING_BYTES]"), std::string::npos);
}

TEST(Cli, ManyFilesKeepGoingAndListFailuresSorted) {
  const auto dir = temp_dir();
  write_bytes(dir / "good.md2", sample_bytes());
  write_bytes(dir / "z_short.md2", Bytes(10));
  const Result r =
      run({"info", (dir / "z_short.md2").string(), (dir / "good.md2").string(), (dir / "missing.md2").string()});
  EXPECT_EQ(r.code, md2tool::kExitBadInput);
  EXPECT_NE(r.out.find("good.md2: "), std::string::npos);  // still inspected
  EXPECT_NE(r.err.find("z_short.md2:@10: error[MD2_TRUNCATED_HEADER]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing.md2: error[IO_READ]"), std::string::npos) << r.err;
  const auto list = r.err.find("2 of 3 files failed");
  ASSERT_NE(list, std::string::npos);
  EXPECT_LT(r.err.find("missing.md2", list), r.err.find("z_short.md2", list));
}

TEST(Cli, JsonForManyFilesIsOneObjectPerLine) {
  const auto dir = temp_dir();
  write_bytes(dir / "a.md2", sample_bytes());
  write_bytes(dir / "b.md2", Bytes(3));
  const Result r = run({"info", "--json", (dir / "a.md2").string(), (dir / "b.md2").string()});
  EXPECT_EQ(r.code, md2tool::kExitBadInput);
  std::istringstream lines(r.out);
  std::string line;
  std::vector<nlohmann::json> docs;
  while (std::getline(lines, line)) docs.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(docs.size(), 3u);  // one per file, then the batch summary
  EXPECT_EQ(docs[2]["summary"]["inputs"], 2);
  EXPECT_EQ(docs[2]["summary"]["ok"], 1);
  EXPECT_EQ(docs[2]["summary"]["failed"], 1);
  EXPECT_EQ(docs[2]["summary"]["failures"][0]["file"], (dir / "b.md2").string());
  EXPECT_EQ(docs[0]["ok"], true);
  EXPECT_EQ(docs[1]["ok"], false);
  EXPECT_EQ(docs[1]["diagnostics"][0]["code"], "MD2_TRUNCATED_HEADER");
  EXPECT_EQ(docs[1]["diagnostics"][0]["offset"], 3);
}
