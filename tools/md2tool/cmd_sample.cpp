// md2tool make-sample: writes the project's own sample model and its PCX skin.
#include <filesystem>
#include <ostream>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "commands.hpp"
#include "io.hpp"

namespace md2tool {

CLI::App* register_sample(CLI::App& app, SampleOptions& o) {
  CLI::App* c = app.add_subcommand("make-sample", "Write the built-in sample model (sample.md2 + skin.pcx)");
  c->add_option("-o,--out-dir", o.out_dir, "Folder to write into (created if missing)")->capture_default_str();
  return c;
}

int run_sample(const SampleOptions& o, Context& ctx) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) {
    ctx.err << o.out_dir << ": error[IO_WRITE]: cannot create folder: " << ec.message() << '\n';
    return kExitCannotWrite;
  }
  const md2::Sample s = md2::make_sample();
  const fs::path model_path = fs::path(o.out_dir) / "sample.md2";
  // The model names its skin the Quake way (models/sample/skin.pcx); the file sits beside it.
  const fs::path skin_path = fs::path(o.out_dir) / "skin.pcx";
  for (const auto& [path, bytes] : {std::pair{model_path, md2::encode(s.model)}, std::pair{skin_path, md2::encode_pcx(s.skin)}}) {
    if (std::string e = write_file_atomic(path, bytes, ctx.max_output); !e.empty()) {
      ctx.err << path.string() << ": error[IO_WRITE]: " << e << '\n';
      return kExitCannotWrite;
    }
    if (ctx.verbosity >= 0) ctx.out << "wrote " << path.string() << " (" << bytes.size() << " bytes)\n";
  }
  return kExitOk;
}

}  // namespace md2tool
