#include "io.hpp"

#include <csignal>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <system_error>

namespace md2tool {

namespace fs = std::filesystem;

namespace {
// The temporary file being written, for the signal handler: a fixed buffer and a flag, since
// a handler may only touch such state (and call unlink, which is async-signal-safe).
char g_tmp_path[4096];
volatile std::sig_atomic_t g_tmp_active = 0;

extern "C" void remove_tmp_and_die(int sig) {
  if (g_tmp_active) unlink(g_tmp_path);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

struct TmpGuard {
  explicit TmpGuard(const fs::path& p) {
    const std::string s = p.string();
    if (s.size() < sizeof g_tmp_path) {
      std::memcpy(g_tmp_path, s.c_str(), s.size() + 1);
      g_tmp_active = 1;
    }
  }
  ~TmpGuard() { g_tmp_active = 0; }
};
}  // namespace

void install_interrupt_cleanup() {
  std::signal(SIGINT, remove_tmp_and_die);
  std::signal(SIGTERM, remove_tmp_and_die);
}

ReadResult read_file(const fs::path& path, uint64_t max_bytes) {
  ReadResult r;
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    r.error = "cannot open: no such file";
    return r;
  }
  if (!fs::is_regular_file(status)) {
    r.error = "cannot open: not a regular file";
    return r;
  }
  const uint64_t size = fs::file_size(path, ec);
  if (ec) {
    r.error = "cannot read size: " + ec.message();
    return r;
  }
  if (size > max_bytes) {
    r.error = "file is " + std::to_string(size) + " bytes, over the " + std::to_string(max_bytes) + "-byte input limit";
    return r;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    r.error = std::string("cannot open: ") + std::strerror(errno);
    return r;
  }
  r.bytes.resize(size);
  in.read(reinterpret_cast<char*>(r.bytes.data()), static_cast<std::streamsize>(size));
  if (static_cast<uint64_t>(in.gcount()) != size) {
    r.bytes.clear();
    r.error = "read failed";
  }
  return r;
}

std::string write_file_atomic(const fs::path& path, std::span<const std::byte> bytes, uint64_t max_bytes) {
  const std::span<const std::byte> one[] = {bytes};
  return write_file_atomic(path, one, max_bytes);
}

std::string write_file_atomic(const fs::path& path, std::span<const std::span<const std::byte>> pieces, uint64_t max_bytes) {
  uint64_t total = 0;
  for (const auto& piece : pieces) total += piece.size();
  if (total > max_bytes)
    return "output would be " + std::to_string(total) + " bytes, over the --max-output cap of " + std::to_string(max_bytes);
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::random_device rd;
  const fs::path tmp = dir / (".md2tool-" + path.filename().string() + "." + std::to_string(rd()) + ".tmp");
  const TmpGuard guard(tmp);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return "cannot create " + tmp.string() + ": " + std::strerror(errno);
    for (const auto& bytes : pieces)
      out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignored;
      fs::remove(tmp, ignored);
      return "cannot write " + tmp.string();
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    return "cannot rename into " + path.string() + ": " + ec.message();
  }
  return {};
}

}  // namespace md2tool
