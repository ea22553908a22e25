// Worker team: spin briefly for the next task (steps come every few hundred microseconds), then
// sleep on a condition variable so idle runs cost nothing; the spin adapts to a busy machine.
#include "engine/ThreadPool.h"

#include <algorithm>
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

void ThreadPool::run_parallel(Task task) {
  task_ = task;
  remaining_.store(threads_ - 1, std::memory_order_release);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    generation_.fetch_add(1, std::memory_order_acq_rel);
  }
  wake_.notify_all();
  task(0);
  auto all_done = [this] { return remaining_.load(std::memory_order_acquire) == 0; };
  const bool spun = spin_until(all_done, spin_limit_.load(std::memory_order_relaxed));
  adapt(spin_limit_, spun);
  if (!spun) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, all_done);
  }
}

// The adaptive choice. A window is kWindowCalls calls, timed from its kSettleCalls-th call on
// (the serial work between calls is the same in both modes). A probe is kProbePairs pairs of
// windows, one in parallel and one solo, alternating (one window on this virtual machine, beside a
// busy process, varies by +-25 %: measured). Parallel wins only when its windows took kParallelGain
// times less than the solo ones (on an idle machine it takes 1.5-1.8 times less; beside a busy
// process it sometimes wins a probe narrowly and then loses for the whole run that follows;
// with the second core partly taken by the host, 2026-12-15, parallel ran 1.13 times faster
// while a 1.1 threshold and windows timed from their first call chose solo throughout).
// The winner runs for exploit_windows_ windows, which doubles (up to kMaxExploit) while the
// probes choose the same and falls back to kMinExploit when they change; a parallel run is cut
// short by a window slower than the probe's solo windows were (so a busy process that
// arrives is noticed within a window). The probes' losing windows cost 2 in 2 * 2 + 64 windows
// at first and 2 in 2 * 2 + 256 once settled (beside a busy process, with 3 pairs and 16
// windows at first, the probes' parallel windows made 9 % of a 10,000-step run's sections and
// cost it 5 %: measured on the standard scene).
namespace {
constexpr int kWindowCalls = 1024, kSettleCalls = 64, kProbePairs = 2, kMinExploit = 64,
              kMaxExploit = 256;
constexpr double kParallelGain = 1.05;
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

void ThreadPool::end_window() {
  const double elapsed = now_s() - window_start_;
  window_calls_ = 0;
  if (probe_window_ < 2 * kProbePairs) {  // probing: even windows parallel, odd ones solo
    (solo_ ? solo_time_ : parallel_time_) += elapsed;
    if (++probe_window_ < 2 * kProbePairs) {
      solo_ = probe_window_ % 2 == 1;
    } else {
      const bool was_solo = last_choice_solo_;
      solo_ = last_choice_solo_ = kParallelGain * parallel_time_ > solo_time_;
      exploit_windows_ =
          solo_ == was_solo ? std::min(kMaxExploit, 2 * exploit_windows_) : kMinExploit;
      exploited_ = 0;
    }
  } else if (++exploited_ >= exploit_windows_ || (!solo_ && elapsed * kProbePairs > solo_time_)) {
    probe_window_ = 0, solo_ = false, solo_time_ = parallel_time_ = 0;
  }
  // Solo: the workers stop spinning and sleep until the next parallel call wakes them, so that
  // they take no time from the caller or from other processes.
  workers_sleep_.store(solo_, std::memory_order_relaxed);
}

void ThreadPool::run_task(Task task) {
  if (threads_ == 1) {
    task(0);
    return;
  }
  if (adaptive_) {
    // The clock starts kSettleCalls calls into each window: the first calls after a switch
    // wake the workers or warm the other core's caches, which is no measure of either mode.
    if (++window_calls_ > kWindowCalls) end_window(), window_calls_ = 1;
    if (window_calls_ == kSettleCalls + 1) window_start_ = now_s();
  }
  if (adaptive_ && solo_) {
    ++stats_.solo_calls;
    for (int t = 0; t < threads_; ++t) task(t);
  } else {
    ++stats_.parallel_calls;
    run_parallel(task);
  }
}

void ThreadPool::work(int id) {
  std::uint64_t seen = 0;
  for (;;) {
    std::uint64_t g = seen;
    bool told_to_sleep = false;
    const bool spun = spin_until(
                          [&] {
                            if ((g = generation_.load(std::memory_order_acquire)) != seen)
                              return true;
                            return told_to_sleep = workers_sleep_.load(std::memory_order_relaxed);
                          },
                          worker_spin_limit_.load(std::memory_order_relaxed)) &&
                      g != seen;
    if (!told_to_sleep) adapt(worker_spin_limit_, spun);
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
