// md2tool(1) and md2tool-COMMAND(1) in roff with the man macros, from CliDoc. Text from the
// App is escaped: '-' as \- (a minus, so it can be searched and copied), '\' as \e, non-ASCII
// as \[uXXXX], `code` in bold, and a line never starts with '.' or '\''.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "base/cli_codes.hpp"
#include "cli.hpp"
#include "clidocs.hpp"

namespace md2tool {
namespace {

struct Example {
  const char* command;  // the subcommand's page that shows it; "" for md2tool(1)
  const char* what;
  const char* line;
};
// Real command lines, checked against the App: a flag that is not the command's (or a value
// not among its choices) fails generation, and so the CliDocs tests.
constexpr Example kExamples[] = {
    {"", "Write the built-in sample model, then inspect and convert it:",
     "md2tool make-sample -o demo\nmd2tool info demo/sample.md2\nmd2tool convert -v demo/sample.md2 -o "
     "demo/sample.glb"},
    {"", "The flags of one command:", "md2tool convert --help"},
    {"info",
     "Header, skins, clips, bounds, diagnostics, and which engines would load the model:", "md2tool info tris.md2"},
    {"info",
     "A JSON report, with warnings counted as errors (exit status 2):", "md2tool info --json --strict tris.md2"},
    {"info", "Every model below a folder, and every model inside an archive:",
     "md2tool info -r baseq2/models\nmd2tool info pak0.pak"},
    {"info", "One model inside an archive:", "md2tool info pak0.pak:models/monsters/tank/tris.md2"},
    {"convert", "An animated binary glTF, one animation per clip:", "md2tool convert tris.md2 -o tank.glb"},
    {"convert", "The smallest animated output:", "md2tool convert tris.md2 --compress meshopt -o tank.glb"},
    {"convert", "A folder tree to .gltf files below out/, mirroring its structure:",
     "md2tool convert -r baseq2/models --format gltf --out-dir out"},
    {"convert", "A player folder (body, weapon and every skin) with a chosen default skin:",
     "md2tool convert players/male --skin players/male/grunt.pcx -o male.glb"},
    {"convert", "One frame as a static mesh: Draco-compressed glTF, or OBJ:",
     "md2tool convert tris.md2 --frame 0 --compress draco -o tank_static.glb\nmd2tool convert tris.md2 --frame 0 -o "
     "tank.obj"},
    {"bake-frames", "An OBJ sequence at 30 frames per second:", "md2tool bake-frames tris.md2 --rate 30 --out-dir obj"},
    {"bake-frames", "One clip as a glTF flipbook:", "md2tool bake-frames tris.md2 --clip run -o run.glb"},
    {"bake-frames", "A smoother MD2 for engines that allow 1024 frames:",
     "md2tool bake-frames tris.md2 --rate 20 --q2pro -o smooth.md2"},
    {"render-thumbnail", "A 256x256 preview:", "md2tool render-thumbnail tris.md2 -o tank.png"},
    {"render-thumbnail", "A contact sheet of one clip's frames:",
     "md2tool render-thumbnail tris.md2 --clip run --sheet --size 128 -o run_sheet.png"},
    {"render-thumbnail",
     "One cell per skin of a player:", "md2tool render-thumbnail players/male --sheet --variants -o skins.png"},
    {"render-thumbnail", "From another angle, on a transparent background:",
     "md2tool render-thumbnail tris.md2 --yaw 45 --pitch 20 --background transparent -o tank.png"},
    {"catalog", "A browsable site of a mod's models and an archive's, opened from the disk:",
     "md2tool catalog -r mymod/models mymod/players baseq2/pak0.pak -o site -j 2"},
    {"make-sample", "The sample model (sample.md2 and skin.pcx) in demo/:", "md2tool make-sample -o demo"},
    {"make-sample", "A player folder, converted with its weapon and skins:",
     "md2tool make-sample --player -o demo\nmd2tool convert demo/players/robot -o robot.glb"},
};

void append_utf8_escape(std::string& out, const std::string& s, std::size_t& i) {
  const auto b = static_cast<unsigned char>(s[i]);
  const int extra = b >= 0xF0 ? 3 : b >= 0xE0 ? 2 : 1;
  uint32_t cp = b & (0x3Fu >> extra);
  for (int k = 0; k < extra && i + 1 < s.size(); ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[++i]) & 0x3Fu);
  char buf[16];
  std::snprintf(buf, sizeof buf, "\\[u%04X]", static_cast<unsigned>(cp));
  out += buf;
}

// Running text: escapes, `code` in bold.
std::string roff(const std::string& s) {
  std::string out;
  bool code = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '\\')
      out += "\\e";
    else if (c == '-')
      out += "\\-";
    else if (c == '`')
      out += (code = !code) ? "\\fB" : "\\fR";
    else if (static_cast<unsigned char>(c) >= 0x80)
      append_utf8_escape(out, s, i);
    else
      out += c;
  }
  if (code) out += "\\fR";
  return out;
}

std::string bold(const std::string& s) { return "\\fB" + roff(s) + "\\fR"; }
std::string italic(const std::string& s) { return "\\fI" + roff(s) + "\\fR"; }

// A text line: one starting with '.' or '\'' would be read as a request.
std::string text_line(const std::string& escaped) {
  return (!escaped.empty() && (escaped[0] == '.' || escaped[0] == '\'')) ? "\\&" + escaped : escaped;
}

// Descriptions are written without a final full stop (as --help shows them); a page needs one.
// The first letter is left alone: some start with a value ("auto (...)", "meshopt: ...").
std::string sentence(std::string s) {
  if (!s.empty() && s.back() != '.') s += '.';
  return s;
}

std::string capitalized(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return s;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
  return s;
}

std::string join_escaped(const std::vector<std::string>& items, const std::string& sep,
                         std::string (*f)(const std::string&)) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + f(items[i]);
  return out;
}

std::string value_of(const OptionDoc& d) {
  switch (d.kind) {
    case ValueKind::none:
      return "";
    case ValueKind::choice:
      return join_escaped(d.choices, "|", italic);
    case ValueKind::clips:
      return italic("MODE") + "|" + italic("FILE");
    default:
      return italic(d.placeholder);
  }
}

// The .TP tag: "-o, --output TEXT".
std::string option_tag(const OptionDoc& d) {
  if (!d.positional.empty()) return italic(upper(d.positional)) + (d.repeatable ? "\\ ..." : "");
  std::string tag = join_escaped(d.names, ", ", bold);
  const std::string v = value_of(d);
  if (!v.empty()) tag += " " + v;
  return tag;
}

std::string option_body(const OptionDoc& d) {
  std::string body = roff(sentence(d.description));
  if (d.kind == ValueKind::clips) body += " Modes: " + join_escaped(d.choices, ", ", bold) + ".";
  if (!d.range.empty()) body += " Range: " + roff(d.range) + ".";
  if (!d.default_value.empty()) body += " Default: " + bold(d.default_value) + ".";
  if (d.repeatable && d.positional.empty() && d.description.find("repeatable") == std::string::npos)
    body += " Repeatable.";
  if (!d.needs.empty()) body += " Requires " + join_escaped(d.needs, ", ", bold) + ".";
  if (!d.excludes.empty()) body += " Cannot be combined with " + join_escaped(d.excludes, ", ", bold) + ".";
  return body;
}

void write_options(std::ostream& os, const std::vector<OptionDoc>& options) {
  for (const OptionDoc& d : options)
    os << ".TP\n" << text_line(option_tag(d)) << '\n' << text_line(option_body(d)) << '\n';
}

bool has_name(const std::vector<OptionDoc>& opts, const std::string& name) {
  for (const OptionDoc& d : opts)
    for (const std::string& n : d.names)
      if (n == name) return true;
  return false;
}

const OptionDoc* find_option(const std::vector<OptionDoc>& opts, const std::string& name) {
  for (const OptionDoc& d : opts)
    for (const std::string& n : d.names)
      if (n == name) return &d;
  return nullptr;
}

const CommandDoc* find_command(const CliDoc& cli, const std::string& name) {
  for (const CommandDoc& c : cli.commands)
    if (c.name == name) return &c;
  return nullptr;
}

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// Every example names a command, and its flags (and their values, for a choice) are that
// command's or global ones.
void check_example(const CliDoc& cli, const std::string& line) {
  const std::vector<std::string> w = words(line);
  const CommandDoc* cmd = w.size() >= 2 && w[0] == cli.program ? find_command(cli, w[1]) : nullptr;
  if (!cmd) throw std::logic_error("manpages: example does not name a command: " + line);
  for (std::size_t i = 2; i < w.size(); ++i) {
    if (w[i].size() < 2 || w[i][0] != '-') continue;
    const OptionDoc* d = find_option(cmd->options, w[i]);
    if (!d) d = find_option(cli.globals, w[i]);
    if (!d)
      throw std::logic_error("manpages: example uses " + w[i] + ", which " + cmd->name + " does not have: " + line);
    if (d->kind == ValueKind::choice &&
        (i + 1 >= w.size() || std::find(d->choices.begin(), d->choices.end(), w[i + 1]) == d->choices.end()))
      throw std::logic_error("manpages: example gives " + w[i] + " a value it does not take: " + line);
  }
}

void write_examples(std::ostream& os, const CliDoc& cli, const std::string& command) {
  os << ".SH EXAMPLES\n";
  for (const Example& e : kExamples) {
    if (command != e.command) continue;
    os << ".PP\n" << text_line(roff(e.what)) << "\n.PP\n.RS 4\n.nf\n";
    std::istringstream lines(e.line);
    for (std::string line; std::getline(lines, line);) {
      check_example(cli, line);
      os << text_line(bold(line)) << '\n';
    }
    os << ".fi\n.RE\n";
  }
}

void write_exit_status(std::ostream& os) {
  const std::pair<int, const char*> codes[] = {
      {kExitOk, "Success (warnings and notes may have been printed)."},
      {kExitUsage, "Usage error: an unknown flag, a missing argument, a bad value."},
      {kExitBadInput, "Invalid input: a file could not be read, is not a valid MD2, or failed --strict."},
      {kExitUnavailable, "A feature this build or machine lacks (render-thumbnail without OpenGL)."},
      {kExitCannotWrite, "An output could not be written."},
  };
  os << ".SH \"EXIT STATUS\"\n";
  for (const auto& [code, what] : codes) os << ".TP\n" << bold(std::to_string(code)) << '\n' << roff(what) << '\n';
  os << ".PP\n"
     << roff(
            "A batch (several inputs, a folder or an archive) goes on after a failed input, unless --fail-fast "
            "is given, and exits with the first failure's status in input order.")
     << '\n';
}

std::string page_name(const CliDoc& cli, const std::string& command) {
  return command.empty() ? cli.program : cli.program + "-" + command;
}

// The command line's own codes, from their table (cli_codes.cpp).
std::string own_codes() {
  std::string out;
  for (const CliCodeInfo& c : cli_codes()) out += (out.empty() ? "" : ", ") + std::string(c.name);
  return out;
}

void write_see_also(std::ostream& os, const CliDoc& cli, const std::string& command) {
  os << ".SH \"SEE ALSO\"\n";
  std::vector<std::string> pages;
  if (!command.empty()) pages.push_back(page_name(cli, ""));
  for (const CommandDoc& c : cli.commands)
    if (c.name != command) pages.push_back(page_name(cli, c.name));
  for (std::size_t i = 0; i < pages.size(); ++i)
    os << ".BR " << roff(pages[i]) << " (1)" << (i + 1 < pages.size() ? "," : "") << '\n';
  os << ".PP\n"
     << roff(
            "Diagnostics are printed as `file.md2:@OFFSET: error[CODE]: message`; every code, its severity and "
            "its repair are listed in diagnostics.md: docs/diagnostics.md in the source tree, "
            "share/doc/md2tool/diagnostics.md below the installation prefix. The command line as a whole, "
            "inputs, batches and output paths are described in docs/cli.md, with the command line's own codes: " +
            own_codes() + ".")
     << '\n';
}

void write_header(std::ostream& os, const CliDoc& cli, const std::string& command, const std::string& summary) {
  const std::string name = page_name(cli, command);
  os << ".\\\" Generated by md2-gen-cli-docs from md2tool's command line (make docs); do not edit.\n"
     << ".TH " << roff(upper(name)) << " 1 \"\" \"" << roff(cli.program + " " + cli.version) << "\" \"User Commands\"\n"
     << ".SH NAME\n"
     << text_line(roff(name) + " \\- " + roff(summary)) << '\n';
}

std::string main_page(const CliDoc& cli) {
  std::ostringstream os;
  std::string summary = cli.description;
  if (const std::size_t colon = summary.find(": "); colon != std::string::npos) summary = summary.substr(colon + 2);
  write_header(os, cli, "", summary);
  os << ".SH SYNOPSIS\n"
     << bold(cli.program) << " [" << italic("GLOBAL OPTIONS") << "] " << italic("COMMAND") << " [" << italic("OPTIONS")
     << "] [" << italic("FILES") << "\\ ...]\n"
     << ".SH DESCRIPTION\n"
     << text_line(roff(sentence(capitalized(summary))))
     << roff(
            " Results go to standard output, diagnostics to standard error. The global options are accepted "
            "before or after the command; each command has its own page and its own --help.")
     << "\n.SH COMMANDS\n";
  for (const CommandDoc& c : cli.commands)
    os << ".TP\n"
       << bold(c.name) << '\n'
       << roff(sentence(c.description)) << " See " << bold(page_name(cli, c.name)) << "(1).\n";
  os << ".SH OPTIONS\n";
  write_options(os, cli.globals);
  write_examples(os, cli, "");
  write_exit_status(os);
  write_see_also(os, cli, "");
  return os.str();
}

std::string command_page(const CliDoc& cli, const CommandDoc& c) {
  std::ostringstream os;
  write_header(os, cli, c.name, c.description);
  std::string operands;
  for (const OptionDoc& d : c.options)
    if (!d.positional.empty()) operands += " " + option_tag(d);
  os << ".SH SYNOPSIS\n" << bold(cli.program + " " + c.name) << " [" << italic("OPTIONS") << "]" << operands << '\n';
  os << ".SH DESCRIPTION\n" << text_line(roff(sentence(c.description))) << '\n';
  os << ".SH OPTIONS\n";
  write_options(os, c.options);
  std::vector<OptionDoc> globals;
  for (const OptionDoc& g : cli.globals) {
    bool shadowed = false;  // the command's own -h, --help
    for (const std::string& n : g.names) shadowed = shadowed || has_name(c.options, n);
    if (!shadowed) globals.push_back(g);
  }
  os << ".SS \"Global options\"\n"
     << roff("Accepted before or after the command (see " + cli.program + "(1)):") << '\n';
  write_options(os, globals);
  write_examples(os, cli, c.name);
  write_exit_status(os);
  write_see_also(os, cli, c.name);
  return os.str();
}

}  // namespace

std::vector<GeneratedFile> man_pages(const CliDoc& cli) {
  std::vector<GeneratedFile> out;
  out.push_back({"docs/man/" + cli.program + ".1", main_page(cli)});
  for (const CommandDoc& c : cli.commands)
    out.push_back({"docs/man/" + page_name(cli, c.name) + ".1", command_page(cli, c)});
  return out;
}

std::vector<GeneratedFile> cli_docs() {
  const CliDoc cli = describe_cli();
  std::vector<GeneratedFile> out = man_pages(cli);
  out.push_back({"completions/" + cli.program + ".bash", bash_completion(cli)});
  out.push_back({"completions/_" + cli.program, zsh_completion(cli)});
  out.push_back({"completions/" + cli.program + ".fish", fish_completion(cli)});
  return out;
}

}  // namespace md2tool
