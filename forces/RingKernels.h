// The surface tension's and gas pressure's ring loops built per instruction set (SSE2, AVX2,
// AVX-512F), for the dispatch in forces/FilmKernel.cc, which hands them out as ring_tension and
// ring_pressure (FilmKernel.h). Compiled with the film kernel's flags (CMakeLists.txt), so every
// variant gives the same bits.
#pragma once

namespace dysmal {

struct RingKernels {
  void (*tension)(int n, const double* x, const double* y, const double* weight, double tension,
                  bool equalize, double* fx, double* fy, double* scratch);
  void (*pressure)(int n, const double* x, const double* y, double gas_constant, double dz,
                   double p_out, double* fx, double* fy, double* scratch);
};

// The variants for "avx512f" or "avx2" (where this build has them), else SSE2; the caller
// checks that the processor has the instruction set.
RingKernels ring_kernels_for(const char* isa);

}  // namespace dysmal
