// Writes the docs' pictures (docs/images/images.txt) with md2tool itself: `make docs`.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/doc_images.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: md2-gen-doc-images SOURCE_DIR\n";
    return 1;
  }
  const std::filesystem::path src = argv[1], dir = src / "docs" / "images";
  std::ifstream in(dir / "images.txt");
  std::stringstream text;
  text << in.rdbuf();
  if (!in) {
    std::cerr << "md2-gen-doc-images: cannot read " << (dir / "images.txt").string() << '\n';
    return 1;
  }
  const auto list = md2tool::parse_doc_images(text.str());
  const int status = md2tool::make_doc_images(list, dir, src / ".." / "shared" / "corpus", std::cerr);
  if (status == 0) std::cout << "wrote " << list.size() << " pictures in docs/images\n";
  return status;
}
