// The command line's own codes: one table (cli_codes.cpp) names them, gives each its severity
// and exit code, prints them, and docs/cli.md's list is generated from it.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "base/cli_codes.hpp"
#include "cli/cli.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;
using md2tool::CliCode;

TEST(CliCodes, EveryCodeHasOneRowWithAUniqueNameAndADocumentedExit) {
  std::set<std::string_view> names;
  for (const md2tool::CliCodeInfo& c : md2tool::cli_codes()) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_EQ(&md2tool::cli_code_info(c.code), &c) << c.name;
    EXPECT_TRUE(c.severity == "error" || c.severity == "warning" || c.severity == "note") << c.name;
    EXPECT_EQ(c.severity != "error", c.exit == md2tool::kExitOk) << c.name;
    EXPECT_GE(c.exit, 0);
    EXPECT_LE(c.exit, 4);
    EXPECT_FALSE(c.meaning.empty()) << c.name;
  }
  EXPECT_EQ(md2tool::cli_codes().size(), static_cast<std::size_t>(CliCode::CATALOG_VIEWER_MISSING) + 1)
      << "a code without a row";
  EXPECT_EQ(md2tool::cli_code_info(CliCode::GAME_PAK_SKIPPED).name, "GAME_PAK_SKIPPED");
}

TEST(CliCodes, ALineNamesTheFileTheOffsetAndTheCode) {
  std::ostringstream os;
  md2tool::report_code(os, "list.txt", CliCode::INPUT_LIST, 12) << "entry 2\n";
  md2tool::report_code(os, "a.md2", CliCode::GAME_PAK_SKIPPED) << "why\n";
  EXPECT_EQ(os.str(), "list.txt:@12: error[INPUT_LIST]: entry 2\na.md2: warning[GAME_PAK_SKIPPED]: why\n");
}

TEST(CliCodes, TheListInCliMdIsUpToDate) {
  const std::string page = read_text(fs::path(MD2_SOURCE_DIR) / "docs" / "cli.md");
  const std::string begin = "<!-- cli-codes:begin -->\n", end = "<!-- cli-codes:end -->";
  const std::size_t a = page.find(begin), b = page.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(page.substr(a + begin.size(), b - a - begin.size()), md2tool::cli_codes_markdown())
      << "docs/cli.md's codes are stale: run `make docs`";
}

// Every code the tool prints comes from the table: no source writes `error[` or `warning[` by
// hand (comments aside), so a new code cannot skip docs/cli.md.
TEST(CliCodes, NoToolSourcePrintsACodeByHand) {
  const fs::path dir = fs::path(MD2_SOURCE_DIR) / "tools" / "md2tool";
  std::size_t files = 0;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".cpp" || name == "manpages.cpp" || name == "cli_codes.cpp") continue;
    ++files;
    std::ifstream in(e.path());
    int n = 0;
    for (std::string line; std::getline(in, line);) {
      ++n;
      const std::size_t code = line.find_first_not_of(' ');
      if (code != std::string::npos && line.compare(code, 2, "//") == 0) continue;
      const std::string text = line.substr(0, line.find("//"));
      EXPECT_EQ(text.find("error["), std::string::npos) << e.path().filename().string() << ":" << n << ": " << line;
      EXPECT_EQ(text.find("warning["), std::string::npos) << e.path().filename().string() << ":" << n << ": " << line;
      const std::size_t open = text.find("\"[");  // a code in a literal of its own: "[IO_READ]: "
      EXPECT_TRUE(open == std::string::npos || !std::isupper(static_cast<unsigned char>(text[open + 2])))
          << e.path().filename().string() << ":" << n << ": " << line;
    }
  }
  EXPECT_GT(files, 20u);
}

TEST(CliCodes, UsageErrorsCarryTheirCode) {
  const CliResult both = run_cli({"convert", "a.md2", "-o", "a.glb", "--out-dir", "x"});
  EXPECT_EQ(both.code, md2tool::kExitUsage);
  EXPECT_NE(both.err.find("md2tool: error[USAGE]: -o and --out-dir cannot be used together"), std::string::npos)
      << both.err;
  const CliResult flag = run_cli({"info", "--no-such-flag"});
  EXPECT_EQ(flag.code, md2tool::kExitUsage);
  EXPECT_NE(flag.err.find("md2tool: error[USAGE]: "), std::string::npos) << flag.err;
}
