// The generated parts of the docs: `md2-gen-docs` prints docs/diagnostics.md to stdout;
// `md2-gen-docs --engine-rules FILE` rewrites the engine rule tables between FILE's
// <!-- engine-rules:begin --> and <!-- engine-rules:end --> markers (docs/md2-format.md).
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "md2/md2.hpp"

namespace {

constexpr std::string_view kBegin = "<!-- engine-rules:begin -->\n", kEnd = "<!-- engine-rules:end -->";

int splice_engine_rules(const char* file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::size_t a = s.find(kBegin), b = s.find(kEnd);
  if (!in || a == std::string::npos || b == std::string::npos || b < a) {
    std::cerr << file << ": no engine-rules markers\n";
    return 1;
  }
  s.replace(a + kBegin.size(), b - a - kBegin.size(), md2::engine_rules_markdown());
  std::ofstream(file, std::ios::binary) << s;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string_view(argv[1]) == "--engine-rules") return splice_engine_rules(argv[2]);
  std::cout << md2::diagnostics_markdown();
  return 0;
}
