// The redistribution passes per instruction set: see RedistributeKernel.h. Flags as for
// forces/FilmKernel.cc (CMakeLists.txt). Each value is computed by the operations, in the
// order, of the scalar loop this replaced (kept as tests/ReferenceRedistribute.h), so the bits
// are the same; only the kinetic-energy sum, a diagnostic, is summed in another order.
#include "poststep/RedistributeKernel.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/Simd.h"

namespace dysmal {

namespace {

// Far below any length of a foam (1e-150 m), far above the smallest double: the product of
// two is still a normal number.
constexpr double kTiny = 1e-150;

__attribute__((always_inline)) inline double ring_body(const RedistributeRing& r,
                                                       double* __restrict scratch) {
  const int n = r.n;
  double* __restrict x = r.x;
  double* __restrict y = r.y;
  double* __restrict vx = r.vx;
  double* __restrict vy = r.vy;
  double* __restrict weight = r.weight;
  const double* __restrict mass = r.mass;
  // Arrays over the ring, index k; "p" is the value at k - 1 (ring), "n" at k + 1.
  double* __restrict ax = scratch;  // x_k - x_{k-1}
  double* __restrict ay = scratch + n;
  double* __restrict la = scratch + 2 * n;  // |x_k - x_{k-1}|: segment k - 1's length
  double* __restrict lb = scratch + 3 * n;  // segment k's length
  double* __restrict move = scratch + 4 * n;
  double* __restrict nx = scratch + 5 * n;
  double* __restrict ny = scratch + 6 * n;
  double* __restrict nvx = scratch + 7 * n;
  double* __restrict nvy = scratch + 8 * n;
  double* __restrict give = scratch + 9 * n;   // node k's change to segment k's weight
  double* __restrict take = scratch + 10 * n;  // node k's change to segment k - 1's weight
  double* __restrict ke = scratch + 11 * n;
  // Segment k - 1 ends at node k: a_k = x_k - x_{k-1}; lb_k = la_{k+1}.
  ax[0] = x[0] - x[n - 1], ay[0] = y[0] - y[n - 1];
  for (int k = 1; k < n; ++k) ax[k] = x[k] - x[k - 1], ay[k] = y[k] - y[k - 1];
  for (int k = 0; k < n; ++k) la[k] = std::sqrt(ax[k] * ax[k] + ay[k] * ay[k]);
  for (int k = 0; k + 1 < n; ++k) lb[k] = la[k + 1];
  lb[n - 1] = la[0];
  // The scalar prefix sums, in the order of the loop they replace.
  double perimeter = 0;
  for (int k = 0; k < n; ++k) perimeter += lb[k];
  const double spacing = perimeter / n;
  double arc = 0, mean = 0;
  for (int k = 0; k < n; ++k) {
    move[k] = arc - k * spacing;
    mean += move[k];
    arc += lb[k];
  }
  mean /= n;
  const double fraction = r.fraction, max_step = r.max_step;
  for (int k = 0; k < n; ++k) {
    const double d = fraction * (mean - move[k]);
    // At most a quarter of the segment the node moves into.
    const double limit = std::min(max_step, 0.25 * (d > 0 ? lb[k] : la[k]));
    move[k] = d < -limit ? -limit : (limit < d ? limit : d);
  }
  // Ring copies padded with one neighbour at each end (p*[k + 1] is node k), so that one loop
  // without wrap-around reads each node's neighbours.
  double* __restrict px = scratch + 12 * n;
  double* __restrict py = px + (n + 2);
  double* __restrict pvx = py + (n + 2);
  double* __restrict pvy = pvx + (n + 2);
  double* __restrict pw = pvy + (n + 2);
  // (memcpy, one array at a time: GCC 12 copied the five in one loop element by element.)
  const std::size_t bytes = sizeof(double) * std::size_t(n);
  px[0] = x[n - 1], py[0] = y[n - 1], pvx[0] = vx[n - 1], pvy[0] = vy[n - 1], pw[0] = weight[n - 1];
  std::memcpy(px + 1, x, bytes), std::memcpy(py + 1, y, bytes);
  std::memcpy(pvx + 1, vx, bytes), std::memcpy(pvy + 1, vy, bytes);
  std::memcpy(pw + 1, weight, bytes);
  px[n + 1] = x[0], py[n + 1] = y[0], pvx[n + 1] = vx[0], pvy[n + 1] = vy[0], pw[n + 1] = weight[0];
  // New place on the circle through the neighbours (tangent ~ a/|a| |b| + b/|b| |a|, curvature
  // 2 (a x b) / (|a| |b| |a + b|), moved by arc length d to second order), velocity interpolated
  // along the segment the node moves into.
  // No branch: a node that stays (d = 0) gets exactly its old place and velocity from the same
  // formulas (x + 0 t - 0 = x for finite t), so the lengths in the denominators are kept at
  // least kTiny (a collapsed segment only ever holds its nodes still: its limit is 0); the
  // scalar loop skipped such nodes, and gave the same values wherever it gave finite ones.
  // (max, not a select: GCC 12 would not if-convert this loop with the selects; and ivdep:
  // with this many arrays it gives up proving them apart, though every one is __restrict.)
#pragma GCC ivdep
  for (int k = 0; k < n; ++k) {
    const double d = move[k];
    const double xk = px[k + 1], yk = py[k + 1];
    const double axk = ax[k], ayk = ay[k], bx = px[k + 2] - xk, by = py[k + 2] - yk;
    const double l_a = std::max(la[k], kTiny), l_b = std::max(lb[k], kTiny);
    double tx = axk / l_a * l_b + bx / l_b * l_a, ty = ayk / l_a * l_b + by / l_b * l_a;
    const double tl = std::max(std::sqrt(tx * tx + ty * ty), kTiny);
    tx /= tl, ty /= tl;
    const double sx = axk + bx, sy = ayk + by;
    const double ls = std::max(std::sqrt(sx * sx + sy * sy), kTiny);
    const double kappa = 2 * (axk * by - ayk * bx) / (l_a * l_b * ls);
    nx[k] = xk + d * tx - 0.5 * d * d * kappa * ty;
    ny[k] = yk + d * ty + 0.5 * d * d * kappa * tx;
    const bool fwd = d > 0;
    const double f = std::abs(d) / (fwd ? l_b : l_a);
    const double vxk = pvx[k + 1], vyk = pvy[k + 1];
    // Both neighbours loaded, then chosen: a load under a condition keeps GCC from vectorising.
    const double vx_next = pvx[k + 2], vx_prev = pvx[k], vy_next = pvy[k + 2], vy_prev = pvy[k];
    const double wx = fwd ? vx_next : vx_prev, wy = fwd ? vy_next : vy_prev;
    const double ux = vxk + f * (wx - vxk), uy = vyk + f * (wy - vyk);
    nvx[k] = ux, nvy[k] = uy;
    ke[k] = 0.5 * mass[k] * (ux * ux + uy * uy - vxk * vxk - vyk * vyk);
    // Material hand-over from the old weights: forward by d passes over d / l_b of segment k,
    // which goes to segment k - 1; backward, -d / l_a of segment k - 1 goes to segment k.
    const double ahead = pw[k + 1] * d / l_b, behind = pw[k] * -d / l_a;
    const double amount = fwd ? ahead : behind;
    give[k] = fwd ? -amount : (d < 0 ? amount : 0.0);
    take[k] = fwd ? amount : (d < 0 ? -amount : 0.0);
  }
  // Segment k's weight: node k's change, then node k + 1's (for segment n - 1, node 0's first:
  // the order in which the scalar loop over nodes applied them).
  for (int k = 0; k + 1 < n; ++k) weight[k] = (weight[k] + give[k]) + take[k + 1];
  weight[n - 1] = (weight[n - 1] + take[0]) + give[n - 1];
  std::memcpy(x, nx, bytes), std::memcpy(y, ny, bytes);
  std::memcpy(vx, nvx, bytes), std::memcpy(vy, nvy, bytes);
  double added = 0;
  for (int k = 0; k < n; ++k) added += ke[k];
  return added;
}

double ring_sse2(const RedistributeRing& r, double* scratch) {
  return ring_body(r, scratch);
}
using RingFn = double (*)(const RedistributeRing&, double*);

#ifdef DYSMAL_X86_VARIANTS
DYSMAL_TARGET_AVX2 double ring_avx2(const RedistributeRing& r, double* scratch) {
  return ring_body(r, scratch);
}
DYSMAL_TARGET_AVX512 double ring_avx512(const RedistributeRing& r, double* scratch) {
  return ring_body(r, scratch);
}
constexpr simd::Variants<RingFn> kRing{ring_sse2, ring_avx2, ring_avx512};
#else
constexpr simd::Variants<RingFn> kRing{ring_sse2, ring_sse2, ring_sse2};
#endif

}  // namespace

double redistribute_ring(const RedistributeRing& r, double* scratch) {
  return simd::pick(kRing)(r, scratch);
}

}  // namespace dysmal
