// Running the md2tool binary as a separate process (for what must not happen in-process: a
// different environment, LD_DEBUG, a module that must not be loaded yet).
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace md2test {

struct Shell {
  int code;
  std::string out;  // stdout and stderr
};

inline Shell sh(const std::string& cmd) {
  Shell r{-1, {}};
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

inline std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

}  // namespace md2test
