#include <sstream>

#include "cli.hpp"
#include "helpers.hpp"

namespace md2test {

CliResult run_cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = md2tool::run(args, out, err);
  return {code, out.str(), err.str()};
}

}  // namespace md2test
