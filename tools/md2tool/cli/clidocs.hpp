// The man pages and shell completions, generated from the CLI11 App that run() parses
// (make_app), so a flag, a default or an allowed value cannot drift from the parser.
// cli_model.cpp walks the App into the plain structs below (CLI11 stays there); manpages.cpp and
// completions.cpp write text from them. `make docs` writes the files (md2-gen-cli-docs) and a
// test fails when a committed one differs.
#pragma once

#include <string>
#include <vector>

namespace md2tool {

// What an option's value is, for completion: the validator says it where there is one
// (IsMember, ExistingFile, ExistingDirectory), else a small table by flag name in cli_model.cpp.
enum class ValueKind {
  none,       // a flag: no value
  text,       // a value with nothing to suggest (a number, a name)
  choice,     // one of OptionDoc::choices
  clips,      // a clip mode (OptionDoc::choices) or a clips file
  model,      // MD2 files, PAK archives, folders
  image,      // skin images
  palette,    // colormap.pcx or a raw palette
  directory,  // a folder
  file,       // any file
};

struct OptionDoc {
  std::vector<std::string> names;  // "-o", "--output" (short first); empty for a positional
  std::string positional;          // the positional's name ("files"), else ""
  std::string placeholder;         // the value's name (TEXT, UINT, FILE, DIR); "" for a flag
  std::string description;
  std::string default_value;                 // as --help prints it; "" when none was captured
  std::string range;                         // "[1 - 256]" from a Range validator
  std::vector<std::string> choices;          // IsMember's values, or the clip modes for --clips
  std::vector<std::string> needs, excludes;  // other options' long names, sorted
  ValueKind kind = ValueKind::none;
  bool repeatable = false;  // a list (--skin a --skin b) or a counted flag (-vv)
  bool required = false;
};

struct CommandDoc {
  std::string name;  // "convert"
  std::string description;
  std::vector<OptionDoc> options;  // in --help order; the positional (if any) last
};

struct CliDoc {
  std::string program, description, version;
  std::vector<OptionDoc> globals;  // accepted before or after the command (-v, -q, ...)
  std::vector<CommandDoc> commands;
};

// The md2tool App described. Throws std::logic_error when the table of value kinds names a
// flag that no command has (so that table cannot go stale either).
CliDoc describe_cli();

// One generated file: its path below the source tree and its text.
struct GeneratedFile {
  std::string path;
  std::string text;
};

// md2tool.1 and md2tool-COMMAND.1 for each command, in roff (man macros). Throws
// std::logic_error when an example uses a flag its command does not have.
std::vector<GeneratedFile> man_pages(const CliDoc& cli);
std::string bash_completion(const CliDoc& cli);
std::string zsh_completion(const CliDoc& cli);
std::string fish_completion(const CliDoc& cli);

// Everything `make docs` writes for the CLI: docs/man/*.1 and completions/*.
std::vector<GeneratedFile> cli_docs();

}  // namespace md2tool
