// Worker team: spin briefly for the next task (steps come every few hundred microseconds), then
// sleep on a condition variable so idle runs cost nothing.
#include "engine/ThreadPool.h"

#include <chrono>

namespace dysmal {

namespace {
constexpr int kSpins = 200000;
}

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
  for (int i = 0; i < kSpins && remaining_.load(std::memory_order_acquire) != 0; ++i) {
  }
  if (remaining_.load(std::memory_order_acquire) != 0) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return remaining_.load(std::memory_order_acquire) == 0; });
  }
  task_ = Task{nullptr, nullptr};
}

void ThreadPool::work(int id) {
  std::uint64_t seen = 0;
  for (;;) {
    std::uint64_t g = generation_.load(std::memory_order_acquire);
    for (int i = 0; i < kSpins && g == seen; ++i) g = generation_.load(std::memory_order_acquire);
    if (g == seen) {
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
