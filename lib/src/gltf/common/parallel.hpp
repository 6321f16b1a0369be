// Helper threads for the glTF writer, started when a scene's writing begins rather than when
// work is ready: on a virtual machine a thread started at the moment its work is ready can
// wait milliseconds for its virtual CPU to wake, which is as long as the work itself (a
// 198-frame player's quantised targets take ~5 ms). Work is shared by claiming: the calling
// thread takes items too, so a helper that is late, busy or absent only means the caller does
// more of them, and no item waits for a thread to wake.
// Internal to the glTF part.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace md2::gltf {

class Helpers {
 public:
  // `count` threads besides the caller's (0: none; every for_each runs on the caller alone).
  explicit Helpers(unsigned count);
  ~Helpers();
  Helpers(const Helpers&) = delete;
  Helpers& operator=(const Helpers&) = delete;

  // fn(0) ... fn(count - 1), each once, on this thread and any helper that is free; returns
  // when all are done. Items must be independent. An exception from an item reaches the
  // caller: with helpers after every other item has run (the first thrown, in time), on the
  // caller alone at once.
  void for_each(std::size_t count, const std::function<void(std::size_t)>& fn);
  // fn on a helper from now on, beside whatever this thread does next (for_each calls among
  // it: the other helpers take their items); join_side() returns once it has run, running it
  // here if no helper has taken it up yet (always, without helpers), and passes its exception
  // on. One side job at a time; `fn` must outlive the join.
  void start_side(std::function<void()> fn);
  void join_side();
  bool any() const { return !threads_.empty(); }
  unsigned size() const { return static_cast<unsigned>(threads_.size()); }

 private:
  struct Job {
    std::size_t count = 0;
    const std::function<void(std::size_t)>* fn = nullptr;
    std::atomic<std::size_t> next{0};
    std::size_t done = 0;  // under mu_
    unsigned users = 0;    // helpers working on it, under mu_
    std::exception_ptr error;
  };
  void serve();
  std::size_t work(Job& job);  // claims items until none is left: how many it ran
  Job* claimable();            // under mu_: the side job or the for_each job, while items are left

  std::mutex mu_;
  std::condition_variable wake_, finished_;
  Job* job_ = nullptr;  // under mu_
  Job side_;            // start_side's, while side_fn_ is set
  std::function<void(std::size_t)> side_fn_;
  std::atomic<uint64_t> posted_{0};  // for_each calls so far: what a spinning helper watches
  bool stop_ = false;                // under mu_
  std::vector<std::thread> threads_;
};

}  // namespace md2::gltf
