#include "cli.hpp"

#include <algorithm>
#include <ostream>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "io.hpp"

namespace md2tool {

void print_diagnostics(std::ostream& os, const std::string& file, const std::vector<md2::Diagnostic>& diags) {
  for (const md2::Diagnostic& d : diags)
    os << file << ":@" << d.offset << ": " << md2::to_string(d.severity) << '['
       << md2::code_info(d.code).name << "]: " << md2::message(d) << '\n';
}

Loaded load_md2(const std::string& file, bool strict) {
  Loaded l;
  ReadResult in = read_file(file);
  if (!in.error.empty()) {
    l.read_error = in.error;
    return l;
  }
  l.result = md2::decode(in.bytes, {.strict = strict});
  return l;
}

void report_load(const Context& ctx, const std::string& file, const Loaded& l) {
  if (!l.read_error.empty()) {
    ctx.err << file << ": error[IO_READ]: " << l.read_error << '\n';
    return;
  }
  report_diagnostics(ctx, file, l.result.diagnostics);
}

void report_diagnostics(const Context& ctx, const std::string& file, const std::vector<md2::Diagnostic>& diags) {
  std::vector<md2::Diagnostic> shown;
  for (const md2::Diagnostic& d : diags)
    if (ctx.verbosity >= 0 || d.severity == md2::Severity::error) shown.push_back(d);
  print_diagnostics(ctx.err, file, shown);
}

void print_failures(std::ostream& err, std::vector<std::string> failed, std::size_t total) {
  if (total < 2 || failed.empty()) return;
  std::sort(failed.begin(), failed.end());
  err << failed.size() << " of " << total << " files failed:\n";
  for (const std::string& f : failed) err << "  " << f << '\n';
}

int for_each_input(const std::vector<std::string>& files, const Context& ctx,
                   const std::function<int(const std::string&)>& one, bool list_failures) {
  int status = kExitOk;
  std::vector<std::string> failed;
  for (const std::string& file : files) {
    const int s = one(file);
    if (s == kExitOk) continue;
    failed.push_back(file);
    if (status == kExitOk) status = s;
    if (s == kExitUnavailable) return s;
  }
  if (list_failures) print_failures(ctx.err, failed, files.size());
  return status;
}

bool one_output(const std::string& output, std::size_t inputs, const Context& ctx) {
  if (output.empty() || inputs <= 1) return true;
  ctx.err << "md2tool: -o names one output; use --out-dir for " << inputs << " inputs\n";
  return false;
}

const char* clip_mode_name(md2::ClipMode m) {
  switch (m) {
    case md2::ClipMode::automatic: return "auto";
    case md2::ClipMode::stem: return "stem";
    case md2::ClipMode::q2player: return "q2player";
    case md2::ClipMode::none: return "none";
  }
  return "auto";
}

std::vector<std::string> clip_mode_names() { return {"auto", "stem", "q2player", "none"}; }

md2::ClipMode parse_clip_mode(const std::string& name) {
  for (md2::ClipMode m : {md2::ClipMode::automatic, md2::ClipMode::stem, md2::ClipMode::q2player, md2::ClipMode::none})
    if (name == clip_mode_name(m)) return m;
  return md2::ClipMode::automatic;
}

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{"md2tool: inspect and convert Quake 2 MD2 models", "md2tool"};
  app.set_version_flag("--version", std::string("md2tool ") + MD2TOOL_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // -v and -q are accepted before or after the subcommand
  int verbose = 0;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbose, "Say more (repeatable)");
  app.add_flag("-q,--quiet", quiet, "Print errors only");
  uint64_t max_output = kDefaultMaxOutput;
  app.add_option("--max-output", max_output, "Largest output file in bytes; a larger one is refused before writing")
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 40))
      ->capture_default_str();

  InfoOptions info;
  SampleOptions sample;
  ConvertOptions convert;
  BakeOptions bake;
  RenderCmdOptions render;
  CLI::App* info_cmd = register_info(app, info);
  CLI::App* render_cmd = register_render(app, render);
  CLI::App* bake_cmd = register_bake(app, bake);
  CLI::App* convert_cmd = register_convert(app, convert);
  CLI::App* sample_cmd = register_sample(app, sample);

  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses from the back
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    out << app.help();  // the help of the subcommand named, if one was
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::CallForVersion& e) {
    out << e.what() << '\n';
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    err << "md2tool: " << e.what() << '\n';
    err << "Run 'md2tool --help' or 'md2tool COMMAND --help' for usage.\n";
    return kExitUsage;
  }
  Context ctx{out, err, quiet ? -1 : verbose, max_output};
  if (info_cmd->parsed()) return run_info(info, ctx);
  if (sample_cmd->parsed()) return run_sample(sample, ctx);
  if (convert_cmd->parsed()) return run_convert(convert, ctx);
  if (bake_cmd->parsed()) return run_bake(bake, ctx);
  if (render_cmd->parsed()) return run_render(render, ctx);
  return kExitUsage;
}

}  // namespace md2tool
