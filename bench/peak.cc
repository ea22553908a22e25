// Benchmark (not a test): what one core of this machine does at most, for setting the film
// kernel's counted flops against (docs/performance.md, "The limit"). Independent chains of
// double-precision vector operations in AVX-512 (8 lanes): multiply-add (fused, 2 flops a
// lane), add and multiply without fusing (as the kernel is compiled: -ffp-contract=off),
// division and square root. Prints each as operations (lanes) per nanosecond on one thread.
//   dysmal-peak [seconds per measurement (0.3)]
// Built only where the compiler targets x86-64; on a processor without AVX-512F it says so.
#include <chrono>
#include <cstdio>
#include <cstdlib>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
// GCC 12's avx512fintrin.h gives a false -Wmaybe-uninitialized for _mm512_sqrt_pd.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>

namespace {

using Clock = std::chrono::steady_clock;

// 12 independent chains, so that latency is hidden and throughput shows.
constexpr int kChains = 12;
enum class Op { fma, add, mul, div, sqrt };

template <Op op>
__attribute__((target("avx512f"))) double lanes_per_ns(double seconds) {
  __m512d acc[kChains];
  for (int c = 0; c < kChains; ++c) acc[c] = _mm512_set1_pd(1.0 + 1e-3 * c);
  const __m512d a = _mm512_set1_pd(0.999999), b = _mm512_set1_pd(1e-9);
  long long iterations = 0;
  const auto t0 = Clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    for (int r = 0; r < 1000; ++r)
      for (int c = 0; c < kChains; ++c) {
        if constexpr (op == Op::fma) acc[c] = _mm512_fmadd_pd(acc[c], a, b);
        if constexpr (op == Op::add) acc[c] = _mm512_add_pd(acc[c], b);
        if constexpr (op == Op::mul) acc[c] = _mm512_mul_pd(acc[c], a);
        if constexpr (op == Op::div) acc[c] = _mm512_div_pd(a, acc[c]);  // stays near 1
        if constexpr (op == Op::sqrt) acc[c] = _mm512_sqrt_pd(acc[c]);   // stays near 1
      }
    iterations += 1000;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  alignas(64) double lanes[8];
  double sink = 0;
  for (int c = 0; c < kChains; ++c) {
    _mm512_store_pd(lanes, acc[c]);
    for (double v : lanes) sink += v;
  }
  if (sink == 12345.678) std::printf("%g\n", sink);  // keeps the chains alive
  return iterations * kChains * 8 / (elapsed * 1e9);
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 0.3;
  if (!__builtin_cpu_supports("avx512f")) {
    std::printf("dysmal-peak: this processor has no AVX-512F; nothing measured\n");
    return 0;
  }
  const double fma = lanes_per_ns<Op::fma>(seconds), add = lanes_per_ns<Op::add>(seconds),
               mul = lanes_per_ns<Op::mul>(seconds), div = lanes_per_ns<Op::div>(seconds),
               sqrt = lanes_per_ns<Op::sqrt>(seconds);
  std::printf("one core, double precision, AVX-512 (lanes per ns):\n");
  std::printf("  fused multiply-add %.2f (%.1f Gflop/s)\n", fma, 2 * fma);
  std::printf("  add %.2f, multiply %.2f (unfused: about %.1f Gflop/s)\n", add, mul,
              0.5 * (add + mul));
  std::printf("  divide %.3f, square root %.3f\n", div, sqrt);
  return 0;
}
#else
int main() {
  std::printf("dysmal-peak: x86-64 only; nothing measured\n");
  return 0;
}
#endif
