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

// The ring's scratch arrays (index k; "p" is the value at k - 1 around the ring, "n" at k + 1).
struct RingScratch {
  RingScratch(double* s, int n)
      : ax(s),
        ay(s + n),
        la(s + 2 * n),
        lb(s + 3 * n),
        move(s + 4 * n),
        give(s + 5 * n),
        take(s + 6 * n),
        ke(s + 7 * n),
        px(s + 8 * n),
        py(px + (n + 2)),
        pvx(py + (n + 2)),
        pvy(pvx + (n + 2)),
        pw(pvy + (n + 2)) {}
  double* __restrict ax;  // x_k - x_{k-1}
  double* __restrict ay;
  double* __restrict la;    // |x_k - x_{k-1}|: segment k - 1's length
  double* __restrict lb;    // segment k's length
  double* __restrict move;  // node k's move along the outline
  double* __restrict give;  // node k's change to segment k's weight
  double* __restrict take;  // node k's change to segment k - 1's weight
  double* __restrict ke;    // node k's change of kinetic energy
  // Ring copies padded with one neighbour at each end (p*[k + 1] is node k), so that one loop
  // without wrap-around reads each node's neighbours, and writes the new places and velocities
  // into the ring itself.
  double* __restrict px;
  double* __restrict py;
  double* __restrict pvx;
  double* __restrict pvy;
  double* __restrict pw;
};

// Each node's move: towards the even spacing of the outline by `fraction` of its distance
// from it, at most max_step and a quarter of the segment it moves into. In three parts, so
// that a batch of rings can run the middle one, the serial prefix sums, interleaved: the
// segments, then the sums (the spacing and each node's offset from its even place), then the
// moves.
__attribute__((always_inline)) inline void segments(const RedistributeRing& r,
                                                    const RingScratch& w) {
  const int n = r.n;
  const double* __restrict x = r.x, * __restrict y = r.y;
  double* __restrict ax = w.ax, * __restrict ay = w.ay, * __restrict la = w.la, * __restrict lb = w.lb;
  // Segment k - 1 ends at node k: a_k = x_k - x_{k-1}; lb_k = la_{k+1}.
  ax[0] = x[0] - x[n - 1], ay[0] = y[0] - y[n - 1];
  for (int k = 1; k < n; ++k) ax[k] = x[k] - x[k - 1], ay[k] = y[k] - y[k - 1];
  for (int k = 0; k < n; ++k) la[k] = std::sqrt(ax[k] * ax[k] + ay[k] * ay[k]);
  for (int k = 0; k + 1 < n; ++k) lb[k] = la[k + 1];
  lb[n - 1] = la[0];
}

// The scalar prefix sums, in the order of the loop they replace, for M rings of n nodes each
// at once: each ring's sums are its own chain of additions, and the M chains are independent,
// so the processor overlaps them. Writes each ring's offsets into its move array and returns
// their means in mean[].
template <int M>
__attribute__((always_inline)) inline void offsets(int n, const RingScratch* const* w,
                                                   double* mean) {
  double perimeter[M], spacing[M], arc[M];
  for (int i = 0; i < M; ++i) perimeter[i] = 0, arc[i] = 0, mean[i] = 0;
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < M; ++i) perimeter[i] += w[i]->lb[k];
  for (int i = 0; i < M; ++i) spacing[i] = perimeter[i] / n;
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < M; ++i) {
      w[i]->move[k] = arc[i] - k * spacing[i];
      mean[i] += w[i]->move[k];
      arc[i] += w[i]->lb[k];
    }
  for (int i = 0; i < M; ++i) mean[i] /= n;
}

__attribute__((always_inline)) inline void moves(const RedistributeRing& r, const RingScratch& w,
                                                 double mean) {
  const int n = r.n;
  const double* __restrict la = w.la, * __restrict lb = w.lb;
  double* __restrict move = w.move;
  const double fraction = r.fraction, max_step = r.max_step;
  for (int k = 0; k < n; ++k) {
    const double d = fraction * (mean - move[k]);
    // At most a quarter of the segment the node moves into.
    const double limit = std::min(max_step, 0.25 * (d > 0 ? lb[k] : la[k]));
    move[k] = d < -limit ? -limit : (limit < d ? limit : d);
  }
}

__attribute__((always_inline)) inline void pad_copies(const RedistributeRing& r,
                                                      const RingScratch& w) {
  const int n = r.n;
  // (memcpy, one array at a time: GCC 12 copied the five in one loop element by element.)
  const std::size_t bytes = sizeof(double) * std::size_t(n);
  w.px[0] = r.x[n - 1], w.py[0] = r.y[n - 1], w.pvx[0] = r.vx[n - 1], w.pvy[0] = r.vy[n - 1];
  w.pw[0] = r.weight[n - 1];
  std::memcpy(w.px + 1, r.x, bytes), std::memcpy(w.py + 1, r.y, bytes);
  std::memcpy(w.pvx + 1, r.vx, bytes), std::memcpy(w.pvy + 1, r.vy, bytes);
  std::memcpy(w.pw + 1, r.weight, bytes);
  w.px[n + 1] = r.x[0], w.py[n + 1] = r.y[0], w.pvx[n + 1] = r.vx[0], w.pvy[n + 1] = r.vy[0];
  w.pw[n + 1] = r.weight[0];
}

// New place on the circle through the neighbours (tangent ~ a/|a| |b| + b/|b| |a|, curvature
// 2 (a x b) / (|a| |b| |a + b|), moved by arc length d to second order), velocity interpolated
// along the segment the node moves into, and the material handed over.
// No branch: a node that stays (d = 0) gets exactly its old place and velocity from the same
// formulas (x + 0 t - 0 = x for finite t), so the lengths in the denominators are kept at
// least kTiny (a collapsed segment only ever holds its nodes still: its limit is 0); the
// scalar loop skipped such nodes, and gave the same values wherever it gave finite ones.
// (max, not a select: GCC 12 would not if-convert this loop with the selects; and ivdep:
// with this many arrays it gives up proving them apart, though every one is __restrict.)
__attribute__((always_inline)) inline void move_nodes(const RedistributeRing& r,
                                                      const RingScratch& w) {
  const int n = r.n;
  // Read: the masses, the segments and moves of plan_moves, the padded copies.
  const double* __restrict mass = r.mass, * __restrict ax = w.ax, * __restrict ay = w.ay, * __restrict la = w.la, * __restrict lb = w.lb, * __restrict move = w.move;
  const double* __restrict px = w.px, * __restrict py = w.py, * __restrict pvx = w.pvx, * __restrict pvy = w.pvy, * __restrict pw = w.pw;
  // Written: the new places and velocities, the weights' changes, the kinetic energy's.
  double* __restrict nx = r.x, * __restrict ny = r.y, * __restrict nvx = r.vx, * __restrict nvy = r.vy;
  double* __restrict give = w.give, * __restrict take = w.take, * __restrict ke = w.ke;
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
}

// After the moves: the new places and velocities (written into the ring: move_nodes reads
// only the padded copies), the weights handed over.
__attribute__((always_inline)) inline void apply_moves(const RedistributeRing& r,
                                                       const RingScratch& w) {
  const int n = r.n;
  pad_copies(r, w);
  move_nodes(r, w);
  // Segment k's weight: node k's change, then node k + 1's (for segment n - 1, node 0's first:
  // the order in which the scalar loop over nodes applied them).
  double* __restrict weight = r.weight;
  for (int k = 0; k + 1 < n; ++k) weight[k] = (weight[k] + w.give[k]) + w.take[k + 1];
  weight[n - 1] = (weight[n - 1] + w.take[0]) + w.give[n - 1];
}

__attribute__((always_inline)) inline double ring_body(const RedistributeRing& r,
                                                       double* __restrict scratch) {
  const int n = r.n;
  const RingScratch w(scratch, n);
  const RingScratch* ws[1] = {&w};
  double mean[1];
  segments(r, w);
  offsets<1>(n, ws, mean);
  moves(r, w, mean[0]);
  apply_moves(r, w);
  double added = 0;
  for (int k = 0; k < n; ++k) added += w.ke[k];
  return added;
}

// kRingBatch rings of one node count at once (ring_body's values for each, the serial sums of
// the rings interleaved): ring i's scratch at scratch + i * stride, its kinetic energy in added[i].
__attribute__((always_inline)) inline void rings_body(const RedistributeRing* r,
                                                      double* __restrict scratch,
                                                      std::size_t stride, double* added) {
  static_assert(kRingBatch == 4, "the scratch views below are written out for four rings");
  const int n = r[0].n;
  const RingScratch w[kRingBatch] = {
      {scratch, n}, {scratch + stride, n}, {scratch + 2 * stride, n}, {scratch + 3 * stride, n}};
  const RingScratch* ws[kRingBatch] = {&w[0], &w[1], &w[2], &w[3]};
  double mean[kRingBatch];
  for (int i = 0; i < kRingBatch; ++i) segments(r[i], w[i]);
  offsets<kRingBatch>(n, ws, mean);
  for (int i = 0; i < kRingBatch; ++i) moves(r[i], w[i], mean[i]), apply_moves(r[i], w[i]);
  double sum[kRingBatch];
  for (int i = 0; i < kRingBatch; ++i) sum[i] = 0;
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < kRingBatch; ++i) sum[i] += w[i].ke[k];
  for (int i = 0; i < kRingBatch; ++i) added[i] = sum[i];
}

using RingFn = double (*)(const RedistributeRing&, double*);
using RingsFn = void (*)(const RedistributeRing*, double*, std::size_t, double*);
// The readable build (DYSMAL_SIMD=reference) is the same body, one node at a time.
DYSMAL_SCALAR_BUILD(ring, ring_body, double, (const RedistributeRing& r, double* scratch),
                    (r, scratch))
DYSMAL_VECTOR_BUILDS(RingFn, kRing, ring, ring_body, ring_reference, double,
                     (const RedistributeRing& r, double* scratch), (r, scratch));
DYSMAL_SCALAR_BUILD(rings, rings_body, void,
                    (const RedistributeRing* r, double* scratch, std::size_t stride, double* added),
                    (r, scratch, stride, added))
DYSMAL_VECTOR_BUILDS(RingsFn, kRings, rings, rings_body, rings_reference, void,
                     (const RedistributeRing* r, double* scratch, std::size_t stride,
                      double* added),
                     (r, scratch, stride, added));

}  // namespace

double redistribute_ring(const RedistributeRing& r, double* scratch) {
  return simd::pick(kRing)(r, scratch);
}

void redistribute_rings(const RedistributeRing* r, double* scratch, std::size_t stride,
                        double* added) {
  for (int i = 1; i < kRingBatch; ++i)
    if (r[i].n != r[0].n) {  // rings of other sizes: one at a time
      for (int j = 0; j < kRingBatch; ++j) added[j] = redistribute_ring(r[j], scratch + j * stride);
      return;
    }
  simd::pick(kRings)(r, scratch, stride, added);
}

}  // namespace dysmal
