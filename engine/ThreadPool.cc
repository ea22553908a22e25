// Worker team: spin briefly for the next task (steps come every few hundred microseconds), then
// sleep on a condition variable so idle runs cost nothing; the spin adapts to a busy machine.
#include "engine/ThreadPool.h"

#include <chrono>

namespace dysmal {

namespace {
// Spinning: up to kSpins polls, with a pause in each and a yield every kYieldEvery polls, so
// that on a machine where another process holds a core the thread being waited for can run
// (a pure spin burnt whole time slices: a tiny 2-thread run beside a 2-thread job took 60
// times its 1-thread time). After a wait that had to block, the next waits spin less
// (halved, down to kMinSpins); successful spins let it grow back.
constexpr int kSpins = 200000, kMinSpins = 256, kYieldEvery = 128;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Polls ready() up to `limit` times; true if it became true.
template <class F>
bool spin_until(F&& ready, int limit) {
  for (int i = 0; i < limit; ++i) {
    if (ready()) return true;
    cpu_relax();
    if ((i + 1) % kYieldEvery == 0) std::this_thread::yield();
  }
  return ready();
}

void adapt(std::atomic<int>& limit, bool spun) {
  const int l = limit.load(std::memory_order_relaxed);
  limit.store(spun ? std::min(kSpins, l + l / 8 + 1) : std::max(kMinSpins, l / 2),
              std::memory_order_relaxed);
}
}  // namespace

ThreadPool::ThreadPool(int threads) : threads_(threads < 1 ? 1 : threads) {
  for (int t = 1; t < threads_; ++t) workers_.emplace_back([this, t] { work(t); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    generation_.fetch_add(1);
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

std::pair<std::size_t, std::size_t> ThreadPool::block(std::size_t n, int t, int parts) {
  const std::size_t base = n / parts, extra = n % parts;
  const std::size_t ut = static_cast<std::size_t>(t);
  const std::size_t begin = ut * base + std::min(ut, extra);
  return {begin, begin + base + (ut < extra ? 1 : 0)};
}

void ThreadPool::run_task(Task task) {
  if (threads_ == 1) {
    task(0);
    return;
  }
  task_ = task;
  remaining_.store(threads_ - 1, std::memory_order_release);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    generation_.fetch_add(1, std::memory_order_acq_rel);
  }
  wake_.notify_all();
  task(0);
  const bool spun =
      spin_until([this] { return remaining_.load(std::memory_order_acquire) == 0; },
                 spin_limit_.load(std::memory_order_relaxed));
  adapt(spin_limit_, spun);
  if (!spun) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return remaining_.load(std::memory_order_acquire) == 0; });
  }
  task_ = Task{nullptr, nullptr};
}

void ThreadPool::work(int id) {
  std::uint64_t seen = 0;
  for (;;) {
    std::uint64_t g = seen;
    const bool spun = spin_until(
        [&] { return (g = generation_.load(std::memory_order_acquire)) != seen; },
        worker_spin_limit_.load(std::memory_order_relaxed));
    adapt(worker_spin_limit_, spun);
    if (!spun) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return generation_.load(std::memory_order_acquire) != seen; });
      g = generation_.load(std::memory_order_acquire);
    }
    seen = g;
    if (stop_.load()) return;
    task_(id);
    if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      std::lock_guard<std::mutex> lock(mutex_);
      done_.notify_one();
    }
  }
}

}  // namespace dysmal
