// The generated parts of the docs: `md2-gen-docs` prints docs/diagnostics.md to stdout;
// `md2-gen-docs --engine-rules FILE` rewrites the engine rule tables between FILE's
// <!-- engine-rules:begin --> and <!-- engine-rules:end --> markers (docs/md2-format.md).
#include <iostream>
#include <string_view>

#include "md2/md2.hpp"
#include "splice.hpp"

int main(int argc, char** argv) {
  if (argc == 3 && std::string_view(argv[1]) == "--engine-rules")
    return md2tool::splice_section(argv[2], "engine-rules", md2::engine_rules_markdown()) ? 0 : 1;
  std::cout << md2::diagnostics_markdown();
  return 0;
}
