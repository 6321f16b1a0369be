// The generators' one way to rewrite a generated part of a hand-written page: the text between
// FILE's `<!-- NAME:begin -->` line and its `<!-- NAME:end -->` marker is replaced.
#pragma once

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace md2tool {

inline bool splice_section(const char* file, const std::string& name, const std::string& text) {
  const std::string begin = "<!-- " + name + ":begin -->\n", end = "<!-- " + name + ":end -->";
  std::ifstream in(file, std::ios::binary);
  std::stringstream page;
  page << in.rdbuf();
  std::string s = page.str();
  const std::size_t a = s.find(begin), b = s.find(end);
  if (!in || a == std::string::npos || b == std::string::npos || b < a) {
    std::cerr << file << ": no " << name << " markers\n";
    return false;
  }
  s.replace(a + begin.size(), b - a - begin.size(), text);
  std::ofstream out(file, std::ios::binary);
  out << s;
  if (!out.flush()) std::cerr << file << ": cannot write it\n";
  return static_cast<bool>(out);
}

}  // namespace md2tool
