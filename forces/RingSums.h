// Loops over one bubble's ring (nodes first .. first + n - 1, segment k from node k to node
// k + 1, the last back to the first) written so that GCC vectorises them while every value
// keeps the bits of the plain loop "for k: f[k] += g[k]; f[k + 1] +=/-= g[k]".
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/State.h"

namespace dysmal {

// d[k] = x[k + 1] - x[k] and the same for y, k in [0, n), x[n] read as x[0].
inline void ring_differences(int n, const double* __restrict x, const double* __restrict y,
                             double* __restrict dx, double* __restrict dy) {
  for (int k = 0; k + 1 < n; ++k) dx[k] = x[k + 1] - x[k], dy[k] = y[k + 1] - y[k];
  dx[n - 1] = x[0] - x[n - 1], dy[n - 1] = y[0] - y[n - 1];
}

// For k = 0 .. n-1 in order: f[k] += g[k], then f[k + 1] += g[k] (kSubtract: -= g[k]), with
// f[n] meaning f[0]. Node k >= 1 gets (f + g[k-1]) + g[k] and node 0 (f + g[0]) + g[n-1]:
// the same operations in the same order, but no dependence from one k to the next.
template <bool kSubtract>
inline void add_ring_pairs(int n, double* __restrict f, const double* __restrict g) {
  const double first = f[0] + g[0];
  for (int k = 1; k < n; ++k) f[k] = (kSubtract ? f[k] - g[k - 1] : f[k] + g[k - 1]) + g[k];
  f[0] = kSubtract ? first - g[n - 1] : first + g[n - 1];
}

// The sum of v[0 .. n): eight running sums (lane j takes v[j], v[j + 8], ...), then added as
// ((s0 + s4) + (s1 + s5)) + ((s2 + s6) + (s3 + s7)). A fixed order, so the same bits on every
// run and thread count, with a dependence chain of n / 8 additions instead of n: the plain
// "for k: sum += v[k]" was a third of the tension's time (docs/performance.md). It differs from the
// plain sum in the last bits only (relative 1e-16 per term).
inline double lane_sum(int n, const double* __restrict v) {
  double s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int k = 0;
  for (; k + 8 <= n; k += 8)
    for (int j = 0; j < 8; ++j) s[j] += v[k + j];
  for (int j = 0; k + j < n; ++j) s[j] += v[k + j];
  return ((s[0] + s[4]) + (s[1] + s[5])) + ((s[2] + s[6]) + (s[3] + s[7]));
}

// Per-thread scratch: `arrays` arrays as long as the state's longest ring, for each thread.
class RingScratch {
 public:
  void prepare(const State& s, int threads, int arrays) {
    longest_ = 0;
    for (std::size_t b = 0; b < s.bubble_count(); ++b)
      longest_ = std::max(longest_, static_cast<std::size_t>(s.bubbles.count[b]));
    data_.resize(threads);
    for (auto& v : data_) v.resize(arrays * longest_);
  }
  double* array(int thread, int k) { return data_[thread].data() + k * longest_; }

 private:
  std::size_t longest_ = 0;
  std::vector<std::vector<double>> data_;
};

}  // namespace dysmal
