// The docs' pictures (docs/images/images.txt), written with md2tool's own commands so that they
// stay true: `make docs` writes them into docs/images/, the tests into a temporary folder to
// compare with the committed ones.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace md2tool {

struct DocImage {
  std::string file;               // in docs/images/, or {sample}/NAME: a step's file, not a picture
  std::vector<std::string> args;  // md2tool's, with {sample} and {corpus} in them
  bool needs_corpus = false;
  static constexpr std::string_view kStep = "{sample}/";  // a step's file: written into the sample folder
  bool intermediate() const { return file.starts_with(kStep); }
};

std::vector<DocImage> parse_doc_images(const std::string& text);

// Writes every picture of `list` into out_dir (the sample into out_dir/.sample, removed after);
// those that need the corpus are skipped, with a line on `log`, when corpus_dir is absent.
// Returns 0, or the exit code of the first command that failed.
int make_doc_images(const std::vector<DocImage>& list, const std::filesystem::path& out_dir,
                    const std::filesystem::path& corpus_dir, std::ostream& log);

}  // namespace md2tool
