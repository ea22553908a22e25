// One bubble's outline redistribution (spec 4b; poststep/Redistribute.cc says what it does) as
// passes over the ring that the compiler vectorises, built for SSE2, AVX2 and AVX-512F and
// chosen by the engine's one dispatch (engine/Simd.h: DYSMAL_SIMD). Compiled
// with -ffp-contract=off like them, so every variant gives the bits of the scalar loop it
// replaced (tests/test_redistribute.cc checks them against it).
#pragma once

#include <cstddef>

namespace dysmal {

struct RedistributeRing {
  int n = 0;
  double *x, *y, *vx, *vy, *weight;  // the ring's nodes and segment weights, updated in place
  const double* mass;
  double fraction = 0;  // of each node's offset from its target, this application
  double max_step = 0;  // m, the largest move of one application
};

// The scratch one ring of n nodes needs, in doubles.
constexpr std::size_t ring_scratch(int n) {
  return 13 * std::size_t(n) + 10;
}

// Scratch of ring_scratch(n) doubles. Returns the kinetic energy the velocity interpolation put
// in (J).
double redistribute_ring(const RedistributeRing& r, double* scratch);

// kRingBatch rings at once, each with redistribute_ring's values (the same bits): ring i's
// scratch (ring_scratch(n_i) doubles) at scratch + i * stride, the energy it put in at added[i].
// Rings of one node count run their serial sums interleaved, which the processor overlaps; others
// run one at a time.
constexpr int kRingBatch = 4;
void redistribute_rings(const RedistributeRing* r, double* scratch, std::size_t stride,
                        double* added);

}  // namespace dysmal
