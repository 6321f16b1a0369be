// The man pages and shell completions: generated from the parser's App, committed, and checked
// against what the parser itself says (--help, its error for a bad value).
#include <gtest/gtest.h>

#include <filesystem>
#include <cctype>
#include <set>

#include "cli/cli.hpp"
#include "cli/clidocs.hpp"
#include "support/helpers.hpp"

using namespace md2test;
namespace fs = std::filesystem;

namespace {

const md2tool::GeneratedFile& generated(const std::vector<md2tool::GeneratedFile>& files, const std::string& path) {
  for (const md2tool::GeneratedFile& f : files)
    if (f.path == path) return f;
  throw std::runtime_error("not generated: " + path);
}

// The long flags `md2tool [COMMAND] --help` lists, as it prints them.
std::set<std::string> help_flags(const std::vector<std::string>& args) {
  const CliResult r = run_cli(args);
  EXPECT_EQ(r.code, 0);
  std::set<std::string> out;
  // An indented line that starts with `--name`, or with `-x, --name` (no std::regex: GCC 12's
  // <regex> trips -Wmaybe-uninitialized under the sanitizer build's -Werror).
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    std::size_t i = line.find_first_not_of(" \t");
    if (i == 0 || i == std::string::npos) continue;
    if (line.compare(i, 1, "-") == 0 && i + 2 < line.size() && std::isalnum(static_cast<unsigned char>(line[i + 1])) &&
        line[i + 2] == ',')
      i = line.find_first_not_of(' ', i + 3);
    if (i == std::string::npos || line.compare(i, 2, "--") != 0) continue;
    std::size_t end = i + 2;
    while (end < line.size() && (std::islower(static_cast<unsigned char>(line[end])) ||
                                 std::isdigit(static_cast<unsigned char>(line[end])) || line[end] == '-'))
      ++end;
    if (end > i + 2) out.insert(line.substr(i, end - i));
  }
  return out;
}

std::string roff_minus(const std::string& s) {
  std::string out;
  for (const char c : s) out += c == '-' ? std::string("\\-") : std::string(1, c);
  return out;
}

}  // namespace

TEST(CliDocs, CommittedFilesAreUpToDate) {
  for (const md2tool::GeneratedFile& f : md2tool::cli_docs())
    EXPECT_EQ(read_text(fs::path(MD2_SOURCE_DIR) / f.path), f.text) << f.path << " is stale: run `make docs`";
}

TEST(CliDocs, NoManPageWithoutACommand) {
  std::set<std::string> expected, found;
  for (const md2tool::GeneratedFile& f : md2tool::cli_docs())
    if (f.path.starts_with("docs/man/")) expected.insert(f.path);
  for (const fs::directory_entry& e : fs::directory_iterator(fs::path(MD2_SOURCE_DIR) / "docs" / "man"))
    found.insert("docs/man/" + e.path().filename().string());
  EXPECT_EQ(found, expected) << "remove the pages of commands that are gone, then `make docs`";
}

TEST(CliDocs, EveryFlagOfHelpIsOnItsPageAndCompleted) {
  const std::vector<md2tool::GeneratedFile> files = md2tool::cli_docs();
  const std::string& bash = generated(files, "completions/md2tool.bash").text;
  const std::string& zsh = generated(files, "completions/_md2tool").text;
  const std::string& fish = generated(files, "completions/md2tool.fish").text;
  const md2tool::CliDoc cli = md2tool::describe_cli();
  ASSERT_EQ(cli.commands.size(), 6u);
  for (const std::string command :
       {"", "info", "convert", "bake-frames", "render-thumbnail", "catalog", "make-sample"}) {
    const std::string page = command.empty() ? "docs/man/md2tool.1" : "docs/man/md2tool-" + command + ".1";
    const std::string& man = generated(files, page).text;
    std::vector<std::string> args;
    if (!command.empty()) args.push_back(command);
    args.push_back("--help");
    const std::set<std::string> flags = help_flags(args);
    EXPECT_GE(flags.size(), 2u) << command;
    if (command == "convert") {  // the parser of --help's lines finds short-and-long and long-only flags
      EXPECT_TRUE(flags.count("--output") && flags.count("--compress") && flags.count("--no-weapon")) << flags.size();
    }
    for (const std::string& flag : flags) {
      EXPECT_NE(man.find("\\fB" + roff_minus(flag) + "\\fR"), std::string::npos) << page << ": " << flag;
      EXPECT_NE(bash.find(" " + flag), std::string::npos) << flag;
      EXPECT_NE(zsh.find(flag), std::string::npos) << flag;
      EXPECT_NE(fish.find(" -l " + flag.substr(2)), std::string::npos) << flag;
    }
    if (!command.empty()) {
      EXPECT_NE(bash.find("        " + command + ")\n"), std::string::npos) << command;
      EXPECT_NE(fish.find("__fish_seen_subcommand_from " + command + "'"), std::string::npos) << command;
    }
  }
}

// The allowed values come from the IsMember validators: the parser's own error for a bad value
// lists the same set that the completions and the page offer.
TEST(CliDocs, ChoicesAreTheParsersOwn) {
  const std::vector<md2tool::GeneratedFile> files = md2tool::cli_docs();
  const std::string& bash = generated(files, "completions/md2tool.bash").text;
  const std::string& convert_page = generated(files, "docs/man/md2tool-convert.1").text;
  const CliResult r = run_cli({"convert", "--compress", "bogus", "x.md2"});
  EXPECT_EQ(r.code, md2tool::kExitUsage);
  EXPECT_NE(r.err.find("{none,meshopt,draco}"), std::string::npos) << r.err;
  EXPECT_NE(bash.find("--compress) COMPREPLY=($(compgen -W \"none meshopt draco\""), std::string::npos);
  EXPECT_NE(convert_page.find("\\fB\\-\\-compress\\fR \\fInone\\fR|\\fImeshopt\\fR|\\fIdraco\\fR"), std::string::npos);
  EXPECT_NE(convert_page.find("Default: \\fBnone\\fR."), std::string::npos);
  // --clips takes a mode or a file: the modes are clip_mode_names(), which info's IsMember uses.
  EXPECT_NE(bash.find("--clips) COMPREPLY=($(compgen -W \"auto stem q2player none\" -- \"$cur\")); _md2tool_files;"),
            std::string::npos);
  for (const md2tool::CommandDoc& c : md2tool::describe_cli().commands)
    for (const md2tool::OptionDoc& d : c.options) {
      if (d.kind == md2tool::ValueKind::choice) {
        EXPECT_GE(d.choices.size(), 2u) << c.name;
      }
      if (!d.positional.empty()) {
        EXPECT_EQ(d.kind, md2tool::ValueKind::model) << c.name;
      }
    }
}

// Requests are only the man macros used; every '-' is \- (a literal minus).
TEST(CliDocs, RoffIsPlain) {
  static const std::set<std::string> macros = {".TH", ".SH", ".SS", ".TP", ".PP", ".RS", ".RE", ".nf", ".fi", ".BR"};
  for (const md2tool::GeneratedFile& f : md2tool::cli_docs()) {
    if (!f.path.starts_with("docs/man/")) continue;
    std::istringstream lines(f.text);
    int n = 0;
    for (std::string line; std::getline(lines, line);) {
      ++n;
      if (line.starts_with(".\\\"")) continue;
      if (line.starts_with(".") || line.starts_with("'")) {
        EXPECT_TRUE(macros.count(line.substr(0, line.find(' ')))) << f.path << ":" << n << ": " << line;
      }
      for (std::size_t i = 0; i < line.size(); ++i) {
        if (line[i] == '-') {
          EXPECT_TRUE(i > 0 && line[i - 1] == '\\') << f.path << ":" << n << ": " << line;
        }
      }
      for (const char c : line) EXPECT_LT(static_cast<unsigned char>(c), 0x80) << f.path << ":" << n;
    }
  }
}
