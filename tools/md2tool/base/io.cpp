#include "io.hpp"

#include <csignal>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <system_error>
#include <utility>
#include <vector>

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

namespace {

// An open file descriptor, closed when it goes.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// Opens `path` for reading, without blocking on a FIFO (its fstat then says it is not a
// regular file, which every read here refuses); fills `st`. An error message, or empty.
std::string open_regular(const fs::path& path, Fd& f, struct stat& st) {
  f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (f.fd < 0)
    return errno == ENOENT ? "cannot open: no such file" : std::string("cannot open: ") + std::strerror(errno);
  if (::fstat(f.fd, &st) != 0) return std::string("cannot read size: ") + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return "cannot open: not a regular file";
  return {};
}

// `length` bytes from `offset` into r.bytes, grown unwritten (md2::Bytes) and faulted in with
// one call before the kernel copies into it; false on a short read.
bool read_at(int fd, uint64_t offset, uint64_t length, ReadResult& r) {
  r.bytes.resize(length);
  prefault_pages(r.bytes.data(), r.bytes.size());
  std::size_t done = 0;
  while (done < length) {
    const ssize_t n = ::pread(fd, r.bytes.data() + done, length - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  if (done == length) return true;
  r.bytes.clear();
  return false;
}

// Every piece, in order, in as few writev calls as the kernel takes (one for a .glb's four
// pieces): short writes go on from where they stopped.
bool write_all(int fd, std::span<const std::span<const std::byte>> pieces) {
  std::vector<iovec> iov;
  for (const std::span<const std::byte> p : pieces)
    if (!p.empty()) iov.push_back({const_cast<std::byte*>(p.data()), p.size()});
  for (std::size_t i = 0; i < iov.size();) {
    const ssize_t n = ::writev(fd, iov.data() + i, static_cast<int>(std::min<std::size_t>(iov.size() - i, IOV_MAX)));
    if (n < 0 && errno == EINTR) continue;
    if (n == 0) errno = EIO;  // no progress, and no error said
    if (n <= 0) return false;
    auto left = static_cast<std::size_t>(n);
    for (; i < iov.size() && left >= iov[i].iov_len; ++i) left -= iov[i].iov_len;
    if (left) iov[i].iov_base = static_cast<std::byte*>(iov[i].iov_base) + left, iov[i].iov_len -= left;
  }
  return true;
}

}  // namespace

void prefault_pages(void* p, std::size_t n) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  const auto page = static_cast<uintptr_t>(sysconf(_SC_PAGESIZE));
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + page - 1) & ~(page - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + n) & ~(page - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#else
  (void)p;
  (void)n;
#endif
}

ReadResult read_file(const fs::path& path, uint64_t max_bytes) {
  ReadResult r;
  Fd f;
  struct stat st {};
  if (r.error = open_regular(path, f, st); !r.error.empty()) return r;
  const auto size = static_cast<uint64_t>(st.st_size);
  if (size > max_bytes) {
    r.error = "file is " + std::to_string(size) + " bytes, over the " + std::to_string(max_bytes) + "-byte input limit";
    return r;
  }
  if (!read_at(f.fd, 0, size, r)) r.error = "read failed";
  return r;
}

ReadResult read_range(const fs::path& path, uint64_t offset, uint64_t length, uint64_t max_bytes) {
  ReadResult r;
  if (length > max_bytes) {
    r.error =
        "entry is " + std::to_string(length) + " bytes, over the " + std::to_string(max_bytes) + "-byte input limit";
    return r;
  }
  Fd f;
  struct stat st {};
  if (r.error = open_regular(path, f, st); !r.error.empty()) return r;
  if (!read_at(f.fd, offset, length, r))
    r.error = "read failed: the file is shorter than its directory says (did it change?)";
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
    Fd out;
    out.fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (out.fd < 0) return "cannot create " + tmp.string() + ": " + std::strerror(errno);
    const bool written = write_all(out.fd, pieces);
    int err = errno;
    const bool closed = ::close(std::exchange(out.fd, -1)) == 0;
    if (written && !closed) err = errno;
    if (!written || !closed) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      return "cannot write " + tmp.string() + ": " + std::strerror(err);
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
