#include <unistd.h>

#include <iostream>
#include <string>
#include <vector>

#include "base/io.hpp"
#include "base/malloc_policy.hpp"
#include "cli/cli.hpp"

int main(int argc, char** argv) {
  md2tool::tune_malloc();
  md2tool::install_interrupt_cleanup();
  std::vector<std::string> args(argv + 1, argv + argc);
  return md2tool::run(args, std::cout, std::cerr, isatty(STDERR_FILENO) == 1);
}
