// Does GCC 12 pair the loads of a node's x and y when they are interleaved? A three-node loop as
// the film kernel indexes its nodes, with x and y apart (sep) and interleaved (inter). Build:
//   g++ -O3 -ffp-contract=off -fno-math-errno -fno-trapping-math -S THIS_FILE
// and count the instructions of each (docs/performance.md, "Where the film kernel's time goes").
#include <cmath>
#include <cstddef>
__attribute__((target("avx512f,avx512vl,avx512dq"))) void sep(
    std::size_t n, const double* __restrict x, const double* __restrict y,
    const int* __restrict node, const int* __restrict seg, const int* __restrict end,
    double* __restrict out) {
  for (std::size_t w = 0; w < n; ++w) {
    const int i = node[w], j = seg[w], k = end[w];
    const double dx = x[j] - x[i], dy = y[j] - y[i], ex = x[k] - x[i], ey = y[k] - y[i];
    out[w] = std::sqrt(dx * dx + dy * dy) + std::sqrt(ex * ex + ey * ey);
  }
}
__attribute__((target("avx512f,avx512vl,avx512dq"))) void inter(
    std::size_t n, const double* __restrict xy, const int* __restrict node,
    const int* __restrict seg, const int* __restrict end, double* __restrict out) {
  for (std::size_t w = 0; w < n; ++w) {
    const int i = node[w], j = seg[w], k = end[w];
    const double xi = xy[2 * i], yi = xy[2 * i + 1];
    const double dx = xy[2 * j] - xi, dy = xy[2 * j + 1] - yi, ex = xy[2 * k] - xi,
                 ey = xy[2 * k + 1] - yi;
    out[w] = std::sqrt(dx * dx + dy * dy) + std::sqrt(ex * ex + ey * ey);
  }
}

#ifdef TIMED
// The same loop with the interleaved loads written by hand (AVX-512): per 8 contacts and per index
// array, eight two-value loads put together into two vectors and separated into x and y by two
// permutes. Timed against sep and inter by
//   g++ -O3 -ffp-contract=off -fno-math-errno -fno-trapping-math -DTIMED -o /tmp/il THIS_FILE
// then /tmp/il, with THIS_FILE bench/round4/interleaved_loads.cc (the README's benchmark list)
// (run it on a quiet machine: nothing else running).
#include <immintrin.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

__attribute__((target("avx512f,avx512vl,avx512dq"), always_inline)) inline void pairs(
    const double* xy, __m256i idx, __m512d& x, __m512d& y) {
  alignas(32) int i[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(i), idx);
  const __m256d a = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(xy + 2 * i[0])),
                                         _mm_loadu_pd(xy + 2 * i[1]), 1);
  const __m256d b = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(xy + 2 * i[2])),
                                         _mm_loadu_pd(xy + 2 * i[3]), 1);
  const __m256d c = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(xy + 2 * i[4])),
                                         _mm_loadu_pd(xy + 2 * i[5]), 1);
  const __m256d d = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(xy + 2 * i[6])),
                                         _mm_loadu_pd(xy + 2 * i[7]), 1);
  const __m512d lo =
      _mm512_insertf64x4(_mm512_castpd256_pd512(a), b, 1);  // x0 y0 x1 y1 x2 y2 x3 y3
  const __m512d hi = _mm512_insertf64x4(_mm512_castpd256_pd512(c), d, 1);
  x = _mm512_permutex2var_pd(lo, _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14), hi);
  y = _mm512_permutex2var_pd(lo, _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15), hi);
}

__attribute__((target("avx512f,avx512vl,avx512dq"))) void hand(
    std::size_t n, const double* __restrict xy, const int* __restrict node,
    const int* __restrict seg, const int* __restrict end, double* __restrict out) {
  std::size_t w = 0;
  for (; w + 8 <= n; w += 8) {
    __m512d xi, yi, xj, yj, xk, yk;
    pairs(xy, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(node + w)), xi, yi);
    pairs(xy, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(seg + w)), xj, yj);
    pairs(xy, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(end + w)), xk, yk);
    const __m512d dx = _mm512_sub_pd(xj, xi), dy = _mm512_sub_pd(yj, yi),
                  ex = _mm512_sub_pd(xk, xi), ey = _mm512_sub_pd(yk, yi);
    const __m512d l1 = _mm512_sqrt_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)));
    const __m512d l2 = _mm512_sqrt_pd(_mm512_add_pd(_mm512_mul_pd(ex, ex), _mm512_mul_pd(ey, ey)));
    _mm512_storeu_pd(out + w, _mm512_add_pd(l1, l2));
  }
  for (; w < n; ++w) {
    const int i = node[w], j = seg[w], k = end[w];
    const double xi = xy[2 * i], yi = xy[2 * i + 1];
    const double dx = xy[2 * j] - xi, dy = xy[2 * j + 1] - yi, ex = xy[2 * k] - xi,
                 ey = xy[2 * k + 1] - yi;
    out[w] = std::sqrt(dx * dx + dy * dy) + std::sqrt(ex * ex + ey * ey);
  }
}

int main() {
  // 9600 nodes (the study's foam) and 12,000 contacts whose segments are a node's neighbours in
  // memory (j, j + 1) and whose nodes are anywhere, as a foam's films are.
  const int nodes = 9600, contacts = 12000, reps = 2000;
  std::mt19937 rng(1);
  std::vector<double> x(nodes), y(nodes), xy(2 * nodes), o1(contacts), o2(contacts), o3(contacts);
  for (int i = 0; i < nodes; ++i)
    x[i] = xy[2 * i] = std::uniform_real_distribution<>(0, 1)(rng),
    y[i] = xy[2 * i + 1] = std::uniform_real_distribution<>(0, 1)(rng);
  std::vector<int> node(contacts), seg(contacts), end(contacts);
  for (int w = 0; w < contacts; ++w)
    node[w] = rng() % nodes, seg[w] = rng() % (nodes - 1), end[w] = seg[w] + 1;
  auto time = [&](auto&& f) {
    double best = 1e30;
    for (int round = 0; round < 5; ++round) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int r = 0; r < reps; ++r) f();
      best = std::min(best,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return 1e9 * best / (double(reps) * contacts);  // ns per contact, the best of five rounds
  };
  const double t_sep = time(
      [&] { sep(contacts, x.data(), y.data(), node.data(), seg.data(), end.data(), o1.data()); });
  const double t_inter =
      time([&] { inter(contacts, xy.data(), node.data(), seg.data(), end.data(), o2.data()); });
  const double t_hand =
      time([&] { hand(contacts, xy.data(), node.data(), seg.data(), end.data(), o3.data()); });
  int same = 0;
  for (int w = 0; w < contacts; ++w) same += o1[w] == o2[w] && o1[w] == o3[w];
  std::printf(
      "ns per contact (best of 5 x %d): apart %.3f, interleaved %.3f, interleaved by hand %.3f; "
      "the same bits in %d of %d\n",
      reps, t_sep, t_inter, t_hand, same, contacts);
}
#endif
