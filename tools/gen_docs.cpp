// Prints the generated part of the docs (docs/diagnostics.md) to stdout.
#include <iostream>

#include "md2/md2.hpp"

int main() {
  std::cout << md2::diagnostics_markdown();
  return 0;
}
