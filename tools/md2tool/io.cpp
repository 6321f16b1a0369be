#include "io.hpp"

#include <csignal>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <system_error>

namespace md2tool {

namespace fs = std::filesystem;

namespace {
// The temporary files being written (one per worker thread), for the signal handler: fixed
// buffers and lock-free flags, since a handler may only touch such state (and call unlink,
// which is async-signal-safe). A slot is 0 free, 1 being filled, 2 active.
constexpr int kSlots = 64;
char g_tmp_path[kSlots][4096];
std::atomic<int> g_tmp_state[kSlots];
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void remove_tmp_and_die(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_tmp_state[i].load() == 2) unlink(g_tmp_path[i]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

struct TmpGuard {
  explicit TmpGuard(const fs::path& p) {
    const std::string s = p.string();
    if (s.size() >= sizeof g_tmp_path[0]) return;
    for (int i = 0; i < kSlots; ++i) {
      int free = 0;
      if (!g_tmp_state[i].compare_exchange_strong(free, 1)) continue;
      std::memcpy(g_tmp_path[i], s.c_str(), s.size() + 1);
      g_tmp_state[i].store(2);
      slot_ = i;
      return;
    }
  }
  ~TmpGuard() {
    if (slot_ >= 0) g_tmp_state[slot_].store(0);
  }
  TmpGuard(const TmpGuard&) = delete;
  TmpGuard& operator=(const TmpGuard&) = delete;

 private:
  int slot_ = -1;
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

ReadResult read_range(const fs::path& path, uint64_t offset, uint64_t length, uint64_t max_bytes) {
  ReadResult r;
  if (length > max_bytes) {
    r.error =
        "entry is " + std::to_string(length) + " bytes, over the " + std::to_string(max_bytes) + "-byte input limit";
    return r;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    r.error = std::string("cannot open: ") + std::strerror(errno);
    return r;
  }
  in.seekg(static_cast<std::streamoff>(offset));
  r.bytes.resize(length);
  in.read(reinterpret_cast<char*>(r.bytes.data()), static_cast<std::streamsize>(length));
  if (!in || static_cast<uint64_t>(in.gcount()) != length) {
    r.bytes.clear();
    r.error = "read failed: the file is shorter than its directory says (did it change?)";
  }
  return r;
}

std::string write_file_atomic(const fs::path& path, std::span<const std::byte> bytes, uint64_t max_bytes) {
  const std::span<const std::byte> one[] = {bytes};
  return write_file_atomic(path, one, max_bytes);
}

std::string write_file_atomic(const fs::path& path, std::span<const std::span<const std::byte>> pieces,
                              uint64_t max_bytes) {
  uint64_t total = 0;
  for (const auto& piece : pieces) total += piece.size();
  if (total > max_bytes)
    return "output would be " + std::to_string(total) + " bytes, over the --max-output cap of " +
           std::to_string(max_bytes);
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
  // Fault injection for the interrupt test: the signal arrives with the whole temporary file
  // written and not yet renamed, the worst moment (docs/security.md).
  if (const char* sig = std::getenv("MD2TOOL_TEST_SIGNAL_BEFORE_RENAME"); sig && *sig) std::raise(std::atoi(sig));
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
