#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "batch.hpp"
#include "inputs.hpp"
#include "options/shared.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>

namespace md2tool {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

struct Done {
  int status = kExitOk;
  std::string out, err;
  JobStats stats;
  bool ran = false;
};

// The first error line a job printed: what the closing list shows for it.
std::string first_error(const std::string& err) {
  std::istringstream lines(err);
  std::string line;
  while (std::getline(lines, line))
    if (is_error_line(line)) return line;
  return {};
}

std::string megabytes(uint64_t b) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MB", static_cast<double>(b) / 1e6);
  return buf;
}

int terminal_width() {
  winsize w{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 20) return w.ws_col;
  return 80;
}

// done/total, a bar, the rate, the time left and the file being worked on, on one line.
std::string progress_line(std::size_t done, std::size_t total, double seconds, const std::string& current) {
  const int width = terminal_width();
  constexpr int kBar = 24;
  const int filled = total ? static_cast<int>(kBar * done / total) : kBar;
  std::string bar = "[" + std::string(static_cast<std::size_t>(filled), '#') +
                    std::string(static_cast<std::size_t>(kBar - filled), '.') + "]";
  const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0.0;
  char tail[96];
  if (rate > 0) {
    const auto left = static_cast<long>(static_cast<double>(total - done) / rate + 0.5);
    std::snprintf(tail, sizeof tail, " %zu/%zu %.1f/s ETA %ld:%02ld ", done, total, rate, left / 60, left % 60);
  } else {
    std::snprintf(tail, sizeof tail, " %zu/%zu ", done, total);
  }
  std::string line = bar + tail;
  const auto room = static_cast<std::size_t>(std::max(0, width - 1 - static_cast<int>(line.size())));
  line += current.size() <= room ? current : (room > 3 ? "..." + current.substr(current.size() - (room - 3)) : "");
  return line;
}

// The closing object under --json, on one line. Its counts add up across runs (shards), and
// "exit" is the run's exit code, so a merge can tell how each shard ended.
std::string summary_json(std::size_t inputs, std::size_t ok, std::size_t warned, std::size_t failed,
                         std::size_t not_run, uint64_t bytes_in, uint64_t bytes_out, double seconds, int status,
                         const std::vector<std::pair<std::string, std::string>>& failures) {
  nlohmann::json f = nlohmann::json::array();
  for (const auto& [name, e] : failures)
    f.push_back({{"file", name}, {"error", e.empty() ? nlohmann::json(nullptr) : nlohmann::json(e)}});
  return nlohmann::json{{"summary",
                         {{"inputs", inputs},
                          {"ok", ok},
                          {"with_warnings", warned},
                          {"failed", failed},
                          {"not_run", not_run},
                          {"bytes_in", bytes_in},
                          {"bytes_out", bytes_out},
                          {"seconds", std::round(seconds * 1000) / 1000},
                          {"exit", status},
                          {"failures", f}}}}
      .dump();
}

}  // namespace

void add_batch_flags(CLI::App* c, BatchOptions& o, bool generic_json) {
  c->add_flag("-r,--recursive", o.recursive, "Folders: take every subfolder's models too");
  c->add_option(
       "-j,--jobs", o.jobs,
       "Threads (default: the number of cores): one input per thread; with fewer inputs than threads, a convert "
       "uses the rest for its own encoding. Output does not depend on it")
      ->check(CLI::Range(1u, 256u));
  CLI::Option* fail_fast =
      c->add_flag("--fail-fast", o.fail_fast, "Stop at the first failed input (default: keep going)");
  c->add_flag("--keep-going", o.keep_going, "Go on after a failed input and list the failures at the end (the default)")
      ->excludes(fail_fast);
  if (generic_json) c->add_flag("--json", o.json, "One JSON object per input, then a summary object, on stdout");
  CLI::Option* from =
      c->add_option("--files-from", o.files_from,
                    "Also take the inputs a list names, one a line (- : standard input), after the arguments")
          ->type_name("LIST");
  c->add_flag("-0,--null", o.null_separated, "--files-from's list is NUL-separated (find -print0)")->needs(from);
  // Only commands that mirror inputs below --out-dir have a use for the base of that mirror.
  if (c->get_option_no_throw("--out-dir"))
    c->add_option("--relative-to", o.relative_to,
                  "Outputs mirror each input's path below DIR, as for -r DIR (files named one by one too); "
                  "an input outside DIR is an error")
        ->type_name("DIR")
        ->check(CLI::ExistingDirectory);
  // A list can stand in for the arguments; collect_inputs refuses a command given neither.
  if (CLI::Option* files = c->get_option_no_throw("files")) files->required(false);
}

namespace {

// Two inputs that would write the same files: the later ones fail before anything runs.
std::vector<std::optional<std::string>> collisions(const InputList& list, const BatchSpec& spec) {
  std::vector<std::optional<std::string>> collision(list.inputs.size());
  if (!spec.writes) return collision;
  std::map<std::string, std::size_t> first;
  for (std::size_t i = 0; i < list.inputs.size(); ++i) {
    const auto [it, fresh] = first.emplace(list.inputs[i].rel.generic_string(), i);
    if (fresh) continue;
    std::ostringstream line;
    report_code(line, list.inputs[i].name, CliCode::OUTPUT_COLLISION)
        << "its output (" << list.inputs[i].rel.generic_string() << ".*) is also " << list.inputs[it->second].name
        << "'s; convert them in separate runs or folders\n";
    collision[i] = line.str();
  }
  return collision;
}

// The worker threads: each takes the next input and runs the job on streams of its own; the
// main thread takes the results in input order (take), so output does not depend on -j.
class Workers {
 public:
  using Job = std::function<int(const Input&, Context&)>;
  Workers(const InputList& list, const BatchOptions& o, const BatchSpec& spec, Context& ctx, const Job& job)
      : list_(list),
        o_(o),
        ctx_(ctx),
        job_(job),
        collision_(collisions(list, spec)),
        done_(list.inputs.size()),
        ready_(list.inputs.size(), 0) {}
  ~Workers() { join(); }

  // One worker is the caller's own thread: take() runs each input. A thread of its own would
  // also get a malloc arena of its own, which glibc grows a few pages per mprotect call (~240
  // calls for one convert of a 198-frame player, under a millisecond of its time here).
  // `job_threads`: what each job may use itself (Context::threads).
  void start(unsigned threads, unsigned job_threads) {
    left_ = threads;
    inline_ = threads == 1;
    job_threads_ = job_threads;
    if (!inline_)
      for (unsigned t = 0; t < threads; ++t) pool_.emplace_back([this] { work(); });
  }
  void join() {
    for (std::thread& t : pool_)
      if (t.joinable()) t.join();
  }
  // Input i's result, once ready; nothing when the batch stopped before it started. `idle`
  // runs (with the lock held) before the first input and while waiting, for the progress bar.
  std::optional<Done> take(std::size_t i, const std::function<void(std::unique_lock<std::mutex>&)>& idle) {
    if (inline_) return run_here(i, idle);
    std::unique_lock lock(mu_);
    if (i == 0) idle(lock);
    while (!ready_[i] && left_ > 0) {
      idle(lock);
      cv_.wait_for(lock, std::chrono::milliseconds(200));
    }
    if (!ready_[i]) return std::nullopt;
    return std::move(done_[i]);
  }
  std::size_t finished() const { return finished_.load(); }
  const std::string& current() const { return current_; }  // under the lock take() holds

 private:
  Done run_one(std::size_t i) {
    Done d;
    d.ran = true;
    if (collision_[i]) {
      d.status = kExitUsage;
      d.err = *collision_[i];
      return d;
    }
    {
      std::lock_guard lock(mu_);
      current_ = list_.inputs[i].name;
    }
    std::ostringstream out, err;
    Context job_ctx{out, err, ctx_.verbosity, ctx_.max_output, &d.stats, false, job_threads_};
    d.status = job_(list_.inputs[i], job_ctx);
    d.out = std::move(out).str();
    d.err = std::move(err).str();
    return d;
  }
  std::optional<Done> run_here(std::size_t i, const std::function<void(std::unique_lock<std::mutex>&)>& idle) {
    if (stop_.load()) return std::nullopt;
    {
      std::unique_lock lock(mu_);
      current_ = list_.inputs[i].name;
      idle(lock);
    }
    Done d = run_one(i);
    stop_if_done(d);
    finished_.fetch_add(1);
    return d;
  }
  void stop_if_done(const Done& d) {
    if ((d.status == kExitUnavailable && !d.stats.unavailable_here) || (o_.fail_fast && d.status != kExitOk))
      stop_.store(true);
  }
  void work() {
    while (!stop_.load()) {
      const std::size_t i = next_.fetch_add(1);
      if (i >= list_.inputs.size()) break;
      Done d = run_one(i);
      stop_if_done(d);
      {
        std::lock_guard lock(mu_);
        done_[i] = std::move(d);
        ready_[i] = 1;
        finished_.fetch_add(1);
      }
      cv_.notify_all();
    }
    std::lock_guard lock(mu_);
    --left_;
    cv_.notify_all();
  }

  const InputList& list_;
  const BatchOptions& o_;
  Context& ctx_;
  const Job& job_;
  const std::vector<std::optional<std::string>> collision_;
  std::vector<Done> done_;
  std::vector<char> ready_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::atomic<std::size_t> next_{0}, finished_{0};
  std::atomic<bool> stop_{false};
  std::string current_;  // the latest input started, for the progress bar
  unsigned left_ = 0;    // workers still running
  unsigned job_threads_ = 1;
  bool inline_ = false;  // one worker: the caller's thread
  std::vector<std::thread> pool_;
};

// What the inputs came to, in input order.
struct Tally {
  int status = kExitOk;
  std::vector<std::pair<std::string, std::string>> failures;  // name, first error
  std::size_t ok = 0, warned = 0, not_run = 0;
  uint64_t bytes_in = 0, bytes_out = 0;

  void add(const std::string& name, const Done& d) {
    bytes_in += d.stats.bytes_in;
    bytes_out += d.stats.bytes_out;
    if (d.status == kExitOk) {
      ++ok;
      if (d.stats.warnings) ++warned;
      return;
    }
    failures.emplace_back(name, first_error(d.err));
    if (status == kExitOk) status = d.status;
  }
};

// The generic per-input object under --json.
std::string input_json(const std::string& name, const Done& d) {
  nlohmann::json j = {{"file", name},
                      {"ok", d.status == kExitOk},
                      {"exit", d.status},
                      {"outputs", d.stats.outputs},
                      {"bytes_in", d.stats.bytes_in},
                      {"bytes_out", d.stats.bytes_out},
                      {"warnings", d.stats.warnings}};
  const std::string e = first_error(d.err);
  j["error"] = e.empty() ? nlohmann::json(nullptr) : nlohmann::json(e);
  if (!d.stats.fit.empty()) {
    nlohmann::json fit = nlohmann::json::object();
    for (const auto& [key, value] : d.stats.fit)  // counts as integers, errors as fractions
      fit[key] = value == std::floor(value) && std::fabs(value) < 1e15 ? nlohmann::json(static_cast<int64_t>(value))
                                                                       : nlohmann::json(value);
    j["fit"] = fit;
  }
  return j.dump();
}

// The closing lines of a batch: the JSON summary, or the counts and the failures on stderr.
void report(const InputList& list, const BatchOptions& o, Context& ctx, Tally& t, double seconds) {
  std::sort(t.failures.begin(), t.failures.end());
  const std::size_t total = list.inputs.size() + list.failed.size();
  if (o.json && list.batch) {
    ctx.out << summary_json(total, t.ok, t.warned, t.failures.size(), t.not_run, t.bytes_in, t.bytes_out, seconds,
                            t.status, t.failures)
            << '\n';
    return;
  }
  if (!list.batch) return;
  if (ctx.verbosity >= 0) {
    ctx.err << "md2tool: " << total << " inputs: " << t.ok << " ok";
    if (t.warned) ctx.err << " (" << t.warned << " with warnings)";
    ctx.err << ", " << t.failures.size() << " failed";
    if (t.not_run) ctx.err << ", " << t.not_run << " not run (stopped)";
    char secs[32];
    std::snprintf(secs, sizeof secs, "%.2f s", seconds);
    ctx.err << "; " << megabytes(t.bytes_in) << " in, " << megabytes(t.bytes_out) << " out; " << secs << '\n';
  }
  if (t.failures.empty()) return;
  ctx.err << t.failures.size() << " of " << total << " files failed:\n";
  for (const auto& [name, e] : t.failures) {
    ctx.err << "  " << name;
    if (!e.empty()) ctx.err << (e.rfind(name, 0) == 0 ? e.substr(name.size()) : ": " + e);
    ctx.err << '\n';
  }
}

// No inputs at all: the list's own verdict, or, for an empty folder or archive (or an empty
// shard of a list), still a summary under --json, so every run's output merges the same way.
int run_empty(const InputList& list, const BatchOptions& o, Context& ctx) {
  if (list.status != kExitOk) return list.status;
  if (o.json && list.batch) ctx.out << summary_json(0, 0, 0, 0, 0, 0, 0, 0.0, kExitOk, {}) << '\n';
  if (ctx.verbosity >= 0) ctx.err << "md2tool: no models found in the inputs\n";
  return kExitOk;
}

}  // namespace

int run_batch(const InputList& list, const BatchOptions& o, const BatchSpec& spec, Context& ctx,
              const std::function<int(const Input&, Context&)>& job) {
  const auto start = Clock::now();
  const std::size_t n = list.inputs.size();
  if (n == 0 && list.failed.empty()) return run_empty(list, o, ctx);
  Workers workers(list, o, spec, ctx, job);
  unsigned threads = o.jobs ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  // -j is the threads in all: fewer inputs than threads leave the rest to each job (one
  // convert encodes its frames on them).
  const auto running = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(n, 1)));
  workers.start(running, std::max(1u, threads / running));

  const bool bar = ctx.progress && ctx.verbosity >= 0 && n > 1;
  bool bar_shown = false;
  const auto draw_bar = [&](std::unique_lock<std::mutex>& lock) {
    if (!bar) return;
    const double secs = std::chrono::duration<double>(Clock::now() - start).count();
    const std::string line = progress_line(workers.finished(), n, secs, workers.current());
    lock.unlock();
    ctx.err << '\r' << line << "\033[K" << std::flush;
    bar_shown = true;
    lock.lock();
  };
  const auto clear_bar = [&] {
    if (bar_shown) ctx.err << "\r\033[K" << std::flush;
    bar_shown = false;
  };

  Tally tally;
  tally.status = list.status;
  for (const std::string& f : list.failed) tally.failures.emplace_back(f, std::string());
  bool unavailable = false;
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<Done> d = workers.take(i, draw_bar);
    if (!d) {  // stopped before it started
      ++tally.not_run;
      continue;
    }
    clear_bar();
    ctx.out << d->out;
    ctx.err << d->err;
    tally.add(list.inputs[i].name, *d);
    unavailable |= d->status == kExitUnavailable;
    // A command with JSON of its own prints nothing for an input that failed before its report
    // (bake-frames): the generic object stands in, so every input has its line to merge.
    if ((o.json && spec.generic_json) || (o.json && d->status != kExitOk && d->out.empty()))
      ctx.out << input_json(list.inputs[i].name, *d) << '\n';
  }
  workers.join();
  clear_bar();
  if (unavailable) tally.status = kExitUnavailable;  // no OpenGL is the batch's verdict, whatever failed before
  report(list, o, ctx, tally, std::chrono::duration<double>(Clock::now() - start).count());
  return tally.status;
}

}  // namespace md2tool
