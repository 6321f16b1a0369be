// Writes the man pages (docs/man/*.1) and the shell completions (completions/*) generated from
// md2tool's command line below the folder given (`make docs` gives the source tree), and the
// table of the command line's own codes into docs/cli.md (between its cli-codes markers).
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "base/cli_codes.hpp"
#include "cli/clidocs.hpp"
#include "splice.hpp"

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
  const std::string cli_md = (std::filesystem::path(argv[1]) / "docs" / "cli.md").string();
  if (!md2tool::splice_section(cli_md.c_str(), "cli-codes", md2tool::cli_codes_markdown())) return 1;
  std::cout << "wrote the codes in docs/cli.md\n";
  return 0;
}
