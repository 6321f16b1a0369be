// Writes the man pages (docs/man/*.1) and the shell completions (completions/*) generated from
// md2tool's command line below the folder given (`make docs` gives the source tree).
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "clidocs.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: md2-gen-cli-docs SOURCE_DIR\n";
    return 1;
  }
  try {
    for (const md2tool::GeneratedFile& f : md2tool::cli_docs()) {
      const std::filesystem::path path = std::filesystem::path(argv[1]) / f.path;
      std::filesystem::create_directories(path.parent_path());
      std::ofstream out(path, std::ios::binary);
      out << f.text;
      if (!out.flush()) {
        std::cerr << "md2-gen-cli-docs: cannot write " << path.string() << '\n';
        return 4;
      }
      std::cout << "wrote " << f.path << '\n';
    }
  } catch (const std::exception& e) {  // a stale example or table entry (clidocs.hpp)
    std::cerr << "md2-gen-cli-docs: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
