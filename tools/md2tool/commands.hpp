// The subcommands. Each has an options struct that owns its defaults (the flags and --help
// read the same values), a register function that declares its flags, and a run function.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "md2/md2.hpp"

namespace CLI {
class App;
}

namespace md2tool {

struct Context {
  std::ostream& out;
  std::ostream& err;
  int verbosity = 0;  // -q: -1, -v: 1
};

// ---- shared helpers (common.cpp)
// file:@offset: severity[CODE]: message, one line each.
void print_diagnostics(std::ostream& os, const std::string& file, const std::vector<md2::Diagnostic>& diags);
const char* clip_mode_name(md2::ClipMode m);
// The --clips values: auto, stem, q2player, none.
std::vector<std::string> clip_mode_names();
md2::ClipMode parse_clip_mode(const std::string& name);  // name is one of clip_mode_names()

// ---- md2tool info
struct InfoOptions {
  std::vector<std::string> files;
  bool json = false;
  bool strict = false;
  bool frames = false;
  std::string clips = "auto";
};
CLI::App* register_info(CLI::App& app, InfoOptions& o);
int run_info(const InfoOptions& o, Context& ctx);

// ---- md2tool make-sample
struct SampleOptions {
  std::string out_dir = "sample";
};
CLI::App* register_sample(CLI::App& app, SampleOptions& o);
int run_sample(const SampleOptions& o, Context& ctx);

}  // namespace md2tool
