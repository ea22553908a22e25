// The VM's second vCPU, measured: a fixed amount of independent arithmetic per thread (FMA-like
// chains on an array that stays in L1), on the given number of threads at once. Prints the
// wall seconds; one thread's time over two threads' time, times two, is the throughput the
// second vCPU adds (2.0: a whole core; 1.0: nothing). No shared data, no synchronisation but
// the join, so a shortfall belongs to the machine, not to the engine.
//   control THREADS
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 1;
  if (threads < 1 || threads > 64) return 2;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> team;
  std::vector<double> out(threads);
  for (int t = 0; t < threads; ++t)
    team.emplace_back([&out, t] {
      double a[64];
      for (int i = 0; i < 64; ++i) a[i] = 1.0 + i * 1e-9;
      for (long r = 0; r < 20000000L; ++r)
        for (int i = 0; i < 64; ++i) a[i] = a[i] * 0.999999999 + 1e-9;
      out[t] = a[7];
    });
  for (auto& t : team) t.join();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%.3f\n", s + 0 * out[0]);
  return 0;
}
