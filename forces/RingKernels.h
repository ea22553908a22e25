// The surface tension's and gas pressure's ring loops, built per instruction set (SSE2, AVX2,
// AVX-512F) and chosen by the engine's one dispatch (engine/Simd.h). Compiled with the film
// kernel's flags (CMakeLists.txt), so every variant gives the same bits.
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

// One bubble's ring forces (compiled for SSE2 alone they were a sixth of a step:
// docs/performance.md): nodes 0 .. n-1
// of the ring at x, y; the forces are added to fx, fy; scratch holds 6 n doubles. Surface tension
// (spec Eq. 1): segment k pulls its nodes together with tension * l_k / l_av (kStretch; scaled by
// the segment's material weight, spec 4b), with plain `tension` (kConstant), or with the bounded
// stretch of spec 4c (kBounded). Where power is not null it receives the ring's non-conservative
// power sum F.v + tension dP/dt (W; vx, vy are read only then).
void ring_tension(int n, const double* x, const double* y, const double* vx, const double* vy,
                  const double* weight, double tension, const TensionLaw& law, double* fx,
                  double* fy, double* scratch, double* power);
// Gas pressure (spec Eq. 2): (gas_constant / (A dz) - p_out) l_k dz n_k on segment k, half to
// each end node; A is the ring's area (shoelace, from node 0).
void ring_pressure(int n, const double* x, const double* y, double gas_constant, double dz,
                   double p_out, double* fx, double* fy, double* scratch);

}  // namespace dysmal
