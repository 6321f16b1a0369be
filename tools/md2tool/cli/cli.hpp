// The md2tool command line, callable in-process: main() only calls run().
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "base/cli_codes.hpp"
#include "base/io.hpp"
#include "commands/commands.hpp"
#include "options/bake.hpp"
#include "options/catalog.hpp"
#include "options/convert.hpp"
#include "options/info.hpp"
#include "options/render.hpp"
#include "options/sample.hpp"

namespace CLI {
class App;
}

namespace md2tool {

// Every value the command line sets: the global flags and each command's options struct.
struct AllOptions {
  int verbose = 0;
  bool quiet = false;
  uint64_t max_output = kDefaultMaxOutput;
  InfoOptions info;
  SampleOptions sample;
  ConvertOptions convert;
  BakeOptions bake;
  RenderCmdOptions render;
  CatalogOptions catalog;
};

// The CLI11 App that run() parses, bound to `o` (which must outlive it). The man pages and the
// shell completions are generated from it too (clidocs.hpp), so they list what run() accepts.
std::unique_ptr<CLI::App> make_app(AllOptions& o);

// args excludes the program name; err_is_terminal allows a batch's progress bar on err.
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, bool err_is_terminal = false);

}  // namespace md2tool
