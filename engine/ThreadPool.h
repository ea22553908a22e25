// A fixed team of worker threads that runs one task for every part t = 0 .. size()-1 and waits
// for all of them. Deterministic by construction: the task decides what part t does from t
// alone, whichever thread runs it. The pool measures whether running all the parts on the
// calling thread alone ("solo") is faster, as it is on a machine whose cores are busy with
// other work, and does so until the next check (ThreadPool.cc).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <type_traits>
#include <mutex>
#include <thread>
#include <vector>

namespace dysmal {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return threads_; }
  // Runs task(t) for t = 0 .. size()-1 (at once, t = 0 on the calling thread, or all of them
  // on the calling thread in solo mode) and returns when all are done. Not re-entrant. The task is
  // referred to, never copied: no allocation per call (a std::function holding a lambda with large
  // captures would allocate every step).
  template <class F>
  void run(F&& task) {
    using T = std::remove_reference_t<F>;
    run_task(Task{const_cast<void*>(static_cast<const void*>(&task)),
                  [](void* o, int t) { (*static_cast<T*>(o))(t); }});
  }
  // Splits [0, n) into size() contiguous blocks; block t is [begin, end).
  static std::pair<std::size_t, std::size_t> block(std::size_t n, int t, int parts);
  // How the calls went: in parallel or solo by the pool's choice.
  struct Stats {
    long long parallel_calls = 0, solo_calls = 0;
  };
  Stats stats() const { return stats_; }
  // false: always run in parallel (no solo windows); the default is on.
  void set_adaptive(bool on) { adaptive_ = on; }
  // Runs f(begin, end) on each thread's block of [0, n).
  template <class F>
  void for_blocks(std::size_t n, F&& f) {
    run([&](int t) {
      const auto [begin, end] = block(n, t, threads_);
      f(begin, end);
    });
  }

 private:
  struct Task {
    void* object;
    void (*call)(void*, int);
    void operator()(int t) const { call(object, t); }
  };
  void run_task(Task task);
  void run_parallel(Task task);
  void work(int id);
  void end_window();
  int threads_;
  std::vector<std::thread> workers_;
  Task task_{nullptr, nullptr};
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> remaining_{0};
  std::atomic<bool> stop_{false}, workers_sleep_{false};
  // Polls before blocking, adapted to how waits went (ThreadPool.cc); the workers share one.
  std::atomic<int> spin_limit_{200000}, worker_spin_limit_{200000};
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  // Adaptive choice between parallel and solo (caller only; ThreadPool.cc).
  bool adaptive_ = true, solo_ = false, last_choice_solo_ = false;
  int window_calls_ = 0, probe_window_ = 0, exploit_windows_ = 64, exploited_ = 0;
  double window_start_ = -1, parallel_time_ = 0, solo_time_ = 0;
  Stats stats_;
};

}  // namespace dysmal
