// The md2tool command line, callable in-process: main() only calls run().
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace md2tool {

// Documented exit codes (docs/cli.md).
enum Exit : int {
  kExitOk = 0,
  kExitUsage = 1,        // bad flags or arguments
  kExitBadInput = 2,     // an input could not be read or is not a valid MD2 (or failed --strict)
  kExitUnavailable = 3,  // a feature this build or machine lacks (e.g. no OpenGL)
  kExitCannotWrite = 4,  // an output could not be written
};

// args excludes the program name; err_is_terminal allows a batch's progress bar on err.
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, bool err_is_terminal = false);

}  // namespace md2tool
