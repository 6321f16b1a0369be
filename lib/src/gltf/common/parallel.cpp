// Helper threads that wait for work spinning, then sleeping (parallel.hpp).
#include "parallel.hpp"

#include <chrono>
#include <system_error>

namespace md2::gltf {

namespace {

// How long a helper spins for the next job before it sleeps. Briefly: the frames' runs and the
// views' compression come within a fraction of a millisecond of each other, and a spinning
// helper takes its CPU from other work (when measured, a convert resolved its skin on a
// thread of its own meanwhile; now another helper's side job). Measured on the 2-CPU VM, a
// 198-frame player with meshopt: 20 ms of spinning 22.3 ms a convert, 0.2 ms 20.7 ms, none
// 20.8 ms (in-process medians of 15).
constexpr auto kSpin = std::chrono::microseconds(200);

}  // namespace

Helpers::Helpers(unsigned count) {
  try {
    for (unsigned i = 0; i < count; ++i) threads_.emplace_back([this] { serve(); });
  } catch (const std::system_error&) {  // no more threads to be had: fewer helpers
  }
}

Helpers::~Helpers() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
    posted_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

std::size_t Helpers::work(Job& job) {
  std::size_t ran = 0;
  for (std::size_t i; (i = job.next.fetch_add(1)) < job.count; ++ran) {
    try {
      (*job.fn)(i);
    } catch (...) {
      std::lock_guard lock(mu_);
      if (!job.error) job.error = std::current_exception();
    }
  }
  return ran;
}

void Helpers::serve() {
  uint64_t seen = 0;
  for (;;) {
    const auto until = std::chrono::steady_clock::now() + kSpin;
    while (posted_.load(std::memory_order_acquire) == seen && std::chrono::steady_clock::now() < until)
      std::this_thread::yield();
    std::unique_lock lock(mu_);
    wake_.wait(lock, [&] { return stop_ || posted_.load() != seen; });
    if (stop_) return;
    seen = posted_.load();
    while (Job* job = claimable()) {  // a side job and a for_each job may both be waiting
      ++job->users;
      lock.unlock();
      const std::size_t ran = work(*job);
      lock.lock();
      job->done += ran;
      --job->users;
      finished_.notify_all();
    }
  }
}

Helpers::Job* Helpers::claimable() {
  if (side_fn_ && side_.next.load() < side_.count) return &side_;
  if (job_ && job_->next.load() < job_->count) return job_;
  return nullptr;
}

void Helpers::start_side(std::function<void()> fn) {
  {
    std::lock_guard lock(mu_);
    side_fn_ = [f = std::move(fn)](std::size_t) { f(); };
    side_.count = 1;
    side_.fn = &side_fn_;
    side_.next = 0;
    side_.done = 0;
    side_.error = nullptr;
    posted_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_one();
}

void Helpers::join_side() {
  if (!side_fn_) return;
  const std::size_t ran = work(side_);  // claims it if no helper has
  std::unique_lock lock(mu_);
  side_.done += ran;
  finished_.wait(lock, [&] { return side_.done == side_.count && side_.users == 0; });
  side_fn_ = nullptr;
  if (side_.error) std::rethrow_exception(side_.error);
}

void Helpers::for_each(std::size_t count, const std::function<void(std::size_t)>& fn) {
  if (threads_.empty() || count < 2) {
    for (std::size_t i = 0; i < count; ++i) fn(i);
    return;
  }
  Job job;
  job.count = count;
  job.fn = &fn;
  {  // posted under the lock: a helper between its wait's test and its sleep sees it
    std::lock_guard lock(mu_);
    job_ = &job;
    posted_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  const std::size_t ran = work(job);
  std::unique_lock lock(mu_);
  job.done += ran;
  job_ = nullptr;  // no helper takes it up from here on
  finished_.wait(lock, [&] { return job.done == job.count && job.users == 0; });
  if (job.error) std::rethrow_exception(job.error);
}

}  // namespace md2::gltf
