// A fixed team of worker threads that runs one task on every thread and waits for all of them.
// Deterministic by construction: the task decides what thread t does from t alone.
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
  // Runs task(t) for t = 0 .. size()-1 at once (t = 0 on the calling thread) and returns when
  // all are done. Not re-entrant. The task is referred to, never copied: no allocation per call
  // (a std::function holding a lambda with large captures would allocate every step).
  template <class F>
  void run(F&& task) {
    using T = std::remove_reference_t<F>;
    run_task(Task{const_cast<void*>(static_cast<const void*>(&task)),
                  [](void* o, int t) { (*static_cast<T*>(o))(t); }});
  }
  // Splits [0, n) into size() contiguous blocks; block t is [begin, end).
  static std::pair<std::size_t, std::size_t> block(std::size_t n, int t, int parts);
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
  void work(int id);
  int threads_;
  std::vector<std::thread> workers_;
  Task task_{nullptr, nullptr};
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> remaining_{0};
  std::atomic<bool> stop_{false};
  // Polls before blocking, adapted to how waits went (ThreadPool.cc); the workers share one.
  std::atomic<int> spin_limit_{200000}, worker_spin_limit_{200000};
  std::mutex mutex_;
  std::condition_variable wake_, done_;
};

}  // namespace dysmal
