#include "doc_images.hpp"

#include <algorithm>

#include <sstream>

#include "cli.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

int run_quiet(const std::vector<std::string>& args, std::ostream& log) {
  std::ostringstream out, err;
  const int code = run(args, out, err);
  if (code != 0) log << "md2tool";
  if (code != 0)
    for (const std::string& a : args) log << ' ' << a;
  if (code != 0) log << ": exit " << code << '\n' << err.str();
  return code;
}

}  // namespace

// A line needs the corpus when it names it, or a step's file that a line needing it wrote.
std::vector<DocImage> parse_doc_images(const std::string& text) {
  std::vector<DocImage> list;
  std::vector<std::string> from_corpus;  // steps' files made from the corpus
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    DocImage d;
    words >> d.file;
    for (std::string w; words >> w;) {
      d.needs_corpus = d.needs_corpus || w.find("{corpus}") != std::string::npos ||
                       std::find(from_corpus.begin(), from_corpus.end(), w) != from_corpus.end();
      d.args.push_back(w);
    }
    if (d.needs_corpus && d.intermediate()) from_corpus.push_back(d.file);
    if (!d.args.empty()) list.push_back(std::move(d));
  }
  return list;
}

int make_doc_images(const std::vector<DocImage>& list, const fs::path& out_dir, const fs::path& corpus_dir,
                    std::ostream& log) {
  const fs::path sample = out_dir / ".sample";
  fs::create_directories(out_dir);
  int status = run_quiet({"make-sample", "-q", "--player", "-o", sample.string()}, log);
  if (status == 0) status = run_quiet({"make-sample", "-q", "-o", sample.string()}, log);
  for (const DocImage& d : list) {
    if (status != 0) break;
    if (d.needs_corpus && !fs::is_directory(corpus_dir)) {
      log << d.file << ": skipped, no corpus at " << corpus_dir.string() << '\n';
      continue;
    }
    std::vector<std::string> args = {"-q"};
    for (const std::string& a : d.args)
      args.push_back(replace_all(replace_all(a, "{sample}", sample.string()), "{corpus}", corpus_dir.string()));
    const fs::path out = d.intermediate() ? sample / d.file.substr(DocImage::kStep.size()) : out_dir / d.file;
    args.insert(args.end(), {"-o", out.string()});
    status = run_quiet(args, log);
  }
  std::error_code ec;
  fs::remove_all(sample, ec);
  return status;
}

}  // namespace md2tool
