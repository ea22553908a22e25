// Does GCC 12 pair the loads of a node's x and y when they are interleaved? A three-node loop as
// the film kernel indexes its nodes, with x and y apart (sep) and interleaved (inter). Build:
//   g++ -O3 -ffp-contract=off -fno-math-errno -fno-trapping-math -S bench/round4/interleaved_loads.cc
// and count the instructions of each (docs/performance.md, "Where the film kernel's time goes").
#include <cmath>
#include <cstddef>
__attribute__((target("avx512f,avx512vl,avx512dq"))) void sep(std::size_t n, const double* __restrict x, const double* __restrict y, const int* __restrict node, const int* __restrict seg, const int* __restrict end, double* __restrict out) {
  for (std::size_t w = 0; w < n; ++w) {
    const int i = node[w], j = seg[w], k = end[w];
    const double dx = x[j] - x[i], dy = y[j] - y[i], ex = x[k] - x[i], ey = y[k] - y[i];
    out[w] = std::sqrt(dx * dx + dy * dy) + std::sqrt(ex * ex + ey * ey);
  }
}
__attribute__((target("avx512f,avx512vl,avx512dq"))) void inter(std::size_t n, const double* __restrict xy, const int* __restrict node, const int* __restrict seg, const int* __restrict end, double* __restrict out) {
  for (std::size_t w = 0; w < n; ++w) {
    const int i = node[w], j = seg[w], k = end[w];
    const double xi = xy[2 * i], yi = xy[2 * i + 1];
    const double dx = xy[2 * j] - xi, dy = xy[2 * j + 1] - yi, ex = xy[2 * k] - xi, ey = xy[2 * k + 1] - yi;
    out[w] = std::sqrt(dx * dx + dy * dy) + std::sqrt(ex * ex + ey * ey);
  }
}
