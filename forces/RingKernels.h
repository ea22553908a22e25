// The surface tension's and gas pressure's ring loops built per instruction set (SSE2, AVX2,
// AVX-512F), for the dispatch in forces/FilmKernel.cc, which hands them out as ring_tension and
// ring_pressure (FilmKernel.h). Compiled with the film kernel's flags (CMakeLists.txt), so every
// variant gives the same bits.
#pragma once

namespace dysmal {

// Which form of Eq. 1 the tension ring computes (forces/SurfaceTension.cc, spec 4b and 4c).
struct TensionLaw {
  enum Kind { kStretch, kConstant, kBounded, kBoundedMaterial };
  Kind kind = kStretch;
  // kBounded: T / (sigma dz) stays within (1 - below, 1 + above); kBoundedMaterial: the
  // material factor of T does.
  double below = 0.2, above = 2.0;
};

struct RingKernels {
  void (*tension)(int n, const double* x, const double* y, const double* vx, const double* vy,
                  const double* weight, double tension, const TensionLaw& law, double* fx,
                  double* fy, double* scratch, double* power);
  void (*pressure)(int n, const double* x, const double* y, double gas_constant, double dz,
                   double p_out, double* fx, double* fy, double* scratch);
};

// The variants for "avx512f" or "avx2" (where this build has them), else SSE2; the caller
// checks that the processor has the instruction set.
RingKernels ring_kernels_for(const char* isa);

}  // namespace dysmal
