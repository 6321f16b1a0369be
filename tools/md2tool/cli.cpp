#include "cli.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <ostream>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "io.hpp"

namespace md2tool {
namespace fs = std::filesystem;

void print_diagnostics(std::ostream& os, const std::string& file, const std::vector<md2::Diagnostic>& diags) {
  for (const md2::Diagnostic& d : diags)
    os << file << ":@" << d.offset << ": " << md2::to_string(d.severity) << '[' << md2::code_info(d.code).name
       << "]: " << md2::message(d) << '\n';
}

Loaded load_md2(const Input& input, bool strict, const Context& ctx) {
  Loaded l;
  ReadResult in = read_input(input, uint64_t{1} << 30);
  if (!in.error.empty()) {
    l.read_error = in.error;
    return l;
  }
  if (ctx.stats) ctx.stats->bytes_in += in.bytes.size();
  l.result = md2::decode(in.bytes, {.strict = strict});
  return l;
}

void report_load(const Context& ctx, const std::string& file, const Loaded& l) {
  if (!l.read_error.empty()) {
    report_code(ctx.err, file, CliCode::IO_READ) << l.read_error << '\n';
    return;
  }
  report_diagnostics(ctx, file, l.result.diagnostics);
}

void report_diagnostics(const Context& ctx, const std::string& file, const std::vector<md2::Diagnostic>& diags) {
  std::vector<md2::Diagnostic> shown;
  for (const md2::Diagnostic& d : diags) {
    if (ctx.stats && d.severity == md2::Severity::warning) ++ctx.stats->warnings;
    if (ctx.verbosity >= 0 || d.severity == md2::Severity::error) shown.push_back(d);
  }
  print_diagnostics(ctx.err, file, shown);
}

bool one_output(const std::string& output, std::size_t inputs, const Context& ctx) {
  if (output.empty() || inputs <= 1) return true;
  report_code(ctx.err, "md2tool", CliCode::USAGE) << "-o names one output; use --out-dir for " << inputs << " inputs\n";
  return false;
}

fs::path output_base(const std::string& out_dir, const Input& in, const Context& ctx) {
  const fs::path base = fs::path(out_dir.empty() ? "." : out_dir) / in.rel;
  std::error_code ec;
  if (base.has_parent_path()) fs::create_directories(base.parent_path(), ec);
  if (ec) {
    report_code(ctx.err, base.parent_path().string(), CliCode::IO_WRITE)
        << "cannot create folder: " << ec.message() << '\n';
    return {};
  }
  return base;
}

const char* clip_mode_name(md2::ClipMode m) {
  switch (m) {
    case md2::ClipMode::automatic:
      return "auto";
    case md2::ClipMode::stem:
      return "stem";
    case md2::ClipMode::q2player:
      return "q2player";
    case md2::ClipMode::none:
      return "none";
  }
  return "auto";
}

std::vector<std::string> clip_mode_names() { return {"auto", "stem", "q2player", "none"}; }

md2::ClipMode parse_clip_mode(const std::string& name) {
  for (md2::ClipMode m : {md2::ClipMode::automatic, md2::ClipMode::stem, md2::ClipMode::q2player, md2::ClipMode::none})
    if (name == clip_mode_name(m)) return m;
  return md2::ClipMode::automatic;
}

std::unique_ptr<CLI::App> make_app(AllOptions& o) {
  auto app = std::make_unique<CLI::App>("md2tool: inspect and convert Quake 2 MD2 models", "md2tool");
  app->set_version_flag("--version", std::string("md2tool ") + MD2TOOL_VERSION);
  app->require_subcommand(1);
  app->fallthrough();  // -v and -q are accepted before or after the subcommand
  app->add_flag("-v,--verbose", o.verbose, "Say more (repeatable)");
  app->add_flag("-q,--quiet", o.quiet, "Print errors only");
  app->add_option("--max-output", o.max_output, "Largest output file in bytes; a larger one is refused before writing")
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 40))
      ->capture_default_str();
  // This order is the order of `md2tool --help`.
  register_info(*app, o.info);
  register_render(*app, o.render);
  register_bake(*app, o.bake);
  register_convert(*app, o.convert);
  register_catalog(*app, o.catalog);
  register_sample(*app, o.sample);
  return app;
}

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, bool err_is_terminal) {
  AllOptions o;
  const std::unique_ptr<CLI::App> owned = make_app(o);
  CLI::App& app = *owned;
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
    report_code(err, "md2tool", CliCode::USAGE) << e.what() << '\n';
    err << "Run 'md2tool --help' or 'md2tool COMMAND --help' for usage.\n";
    return kExitUsage;
  }
  Context ctx{out, err, o.quiet ? -1 : o.verbose, o.max_output, nullptr, err_is_terminal};
  const auto parsed = [&app](const char* name) { return app.get_subcommand(name)->parsed(); };
  if (parsed("info")) return run_info(o.info, ctx);
  if (parsed("make-sample")) return run_sample(o.sample, ctx);
  if (parsed("convert")) return run_convert(o.convert, ctx);
  if (parsed("bake-frames")) return run_bake(o.bake, ctx);
  if (parsed("render-thumbnail")) return run_render(o.render, ctx);
  if (parsed("catalog")) return run_catalog(o.catalog, ctx);
  return kExitUsage;
}

}  // namespace md2tool
