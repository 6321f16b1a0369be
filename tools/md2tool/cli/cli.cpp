#include "cli.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <ostream>

#include <CLI/CLI.hpp>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "commands/commands.hpp"

namespace md2tool {
namespace fs = std::filesystem;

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
