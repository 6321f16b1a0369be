#include <cstdlib>
#include <sstream>

#include "cli/cli.hpp"
#include "helpers.hpp"

namespace md2test {
namespace {

// In-process commands find the OpenImageIO module of this build (the test binary is not beside it).
[[maybe_unused]] const bool module_set = [] { return setenv("MD2TOOL_IMAGEIO", MD2TOOL_MODULE, 0) == 0; }();

}  // namespace

CliResult run_cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = md2tool::run(args, out, err);
  return {code, out.str(), err.str()};
}

}  // namespace md2test
