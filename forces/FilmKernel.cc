// The film law's vectorised passes (FilmKernel.h), built per instruction set and chosen by
// the engine's one dispatch (engine/Simd.h). Compiled with -O3 -ffp-contract=off -fno-math-errno
// -fno-trapping-math (CMakeLists.txt): -O3 for GCC's full vectoriser (at -O2 it only vectorises
// loops that need no runtime checks or gathers); -fno-math-errno so that sqrt is the instruction,
// not a call kept for errno; -fno-trapping-math so that comparisons may be evaluated in every lane
// (GCC 12 would not if-convert the loop for SSE2 or AVX2 without it: "control flow in loop"). None
// of them changes a value: no reassociation, no fused operations, no approximations.
#include "forces/FilmKernel.h"

#include <cmath>

#include "engine/Simd.h"
#include "forces/laws/FilmLaw.h"  // the law: film_gap, film_inside, film_point, film_share_gradient

namespace dysmal {

namespace {

// Box::wrap_dx(d) - d: 0 within half a period; else d / L is within rounding of a whole number
// of periods (a candidate is closer than the list's reach, far below L / 2, in the node's
// image), so nearbyint(d * (1/L)) is nearbyint(d / L). nearbyint as (v + c) - c with
// c = 1.5 * 2^52: exact rounding to the nearest integer, ties to even, for |v| < 2^51 in the
// default rounding mode, with no branch and no SSE4.1 instruction.
__attribute__((always_inline)) inline double image_shift(double d, double length, double half,
                                                         double inv) {
  constexpr double kRound = 6755399441055744.0;
  const double v = d * inv, rounded = (v + kRound) - kRound;
  const bool within = (d >= -half) & (d <= half);
  const double r = within ? 0.0 : rounded;
  return (d - length * r) - d;
}

// True when the bounding box of the segment (xj, yj)-(xe, ye), moved by sh along x, is at least
// `reach` from the node (xi, yi) along x or y: then so is the segment.
__attribute__((always_inline)) inline bool box_beyond(double xi, double yi, double xj, double yj,
                                                      double xe, double ye, double sh,
                                                      double reach) {
  const double lo_x = std::min(xj, xe) + sh - xi, hi_x = xi - std::max(xj, xe) - sh;
  const double lo_y = std::min(yj, ye) - yi, hi_y = yi - std::max(yj, ye);
  return (lo_x >= reach) | (hi_x >= reach) | (lo_y >= reach) | (hi_y >= reach);
}

// The loop over candidates [k0, k1) of the gap and near passes: each candidate's node (xi, yi),
// segment (xj, yj)-(xe, ye) and the periodic image shift sh of the segment, handed to `use`
// with its index. Inlined, with `use`, into each instruction-set variant below.
template <class Use>
__attribute__((always_inline)) inline void each_candidate(const FilmGapInput& in, std::size_t k0,
                                                          std::size_t k1, Use&& use) {
  const double* __restrict x = in.x;
  const double* __restrict y = in.y;
  const int* __restrict node = in.node;
  const int* __restrict seg = in.segment;
  const int* __restrict end = in.end;
  const double length = in.length_x, half = 0.5 * length, inv = length > 0 ? 1 / length : 0.0;
  for (std::size_t k = k0; k < k1; ++k) {
    const int i = node[k], j = seg[k], j1 = end[k];
    const double xi = x[i], yi = y[i], xj = x[j], yj = y[j], xe = x[j1], ye = y[j1];
    use(k, xi, yi, xj, yj, xe, ye, image_shift(xj - xi, length, half, inv));
  }
}

__attribute__((always_inline)) inline void gaps_body(const FilmGapInput& in, std::size_t k0,
                                                     std::size_t k1, double* __restrict gap) {
  const double range = in.range;
  each_candidate(
      in, k0, k1,
      [=](std::size_t k, double xi, double yi, double xj, double yj, double xe, double ye,
          double sh) __attribute__((always_inline)) {
        const bool far = box_beyond(xi, yi, xj, yj, xe, ye, sh, range);
        // The law's gap (its normal, unused here, is left out by the compiler).
        gap[k] = far ? INFINITY : film_gap(xi, yi, xj + sh, yj, xe + sh, ye).gap;
      });
}

__attribute__((always_inline)) inline void near_body(const FilmGapInput& in, double reach,
                                                     std::size_t k0, std::size_t k1,
                                                     double* __restrict keep) {
  each_candidate(
      in, k0, k1,
      [=](std::size_t k, double xi, double yi, double xj, double yj, double xe, double ye,
          double sh) __attribute__((always_inline)) {
        keep[k] = box_beyond(xi, yi, xj, yj, xe, ye, sh, reach) ? 0.0 : 1.0;
      });
}

__attribute__((always_inline)) inline std::size_t moved_body(const double* __restrict x,
                                                             const double* __restrict y,
                                                             const double* __restrict rx,
                                                             const double* __restrict ry,
                                                             std::size_t n, double limit2) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - rx[i], dy = y[i] - ry[i];
    count += dx * dx + dy * dy > limit2;
  }
  return count;
}

// The film law's own operations (forces/laws/FilmLaw.h: film_gap, film_inside, film_point,
// film_share_gradient, the functions the readable law calls too), so a change of the law is
// one edit there; tests/test_film_kernel.cc checks that every instruction set gives the law's
// bits. kTangential: viscous_mode "tangential", a template parameter because GCC 12 does not
// vectorise a select on a loop-invariant bool ("relevant stmt not supported").
template <bool kTangential>
__attribute__((always_inline)) inline void contacts_loop(
    std::size_t w0, std::size_t w1, const FilmForceInput& in, const double* __restrict x,
    const double* __restrict y, const double* __restrict vx, const double* __restrict vy,
    const int* __restrict node, const int* __restrict seg, const int* __restrict end,
    const int* __restrict prev, const int* __restrict next, double* __restrict o_nx,
    double* __restrict o_ny, double* __restrict o_px, double* __restrict o_py,
    double* __restrict o_qx, double* __restrict o_qy, double* __restrict o_0x,
    double* __restrict o_0y, double* __restrict o_1x, double* __restrict o_1y,
    double* __restrict o_e, double* __restrict o_d, double* __restrict o_g,
    double* __restrict o_in) {
  const double length = in.length_x, half = 0.5 * length, inv = length > 0 ? 1 / length : 0.0;
  const ContactParams p = in.law;  // loop-invariant
  for (std::size_t w = w0; w < w1; ++w) {
    const int i = node[w], j = seg[w], j1 = end[w];
    const int ip = prev[i], in_ = next[i], jp = prev[j], jn = next[j1];
    const double xi = x[i], yi = y[i];
    const double sh = image_shift(x[j] - xi, length, half, inv);
    const double s0x = x[j] + sh, s0y = y[j], s1x = x[j1] + sh, s1y = y[j1];
    const NodeGap g = film_gap(xi, yi, s0x, s0y, s1x, s1y);
    // Both of the segment's neighbours are loaded whatever t is: a load under a condition keeps
    // GCC from vectorising.
    const double spx = x[jp] + sh, spy = y[jp], snx = x[jn] + sh, sny = y[jn];
    o_in[w] = film_inside(xi, yi, g.t, spx, spy, s0x, s0y, s1x, s1y, snx, sny) ? 1.0 : 0.0;
    // node_share
    const double ax = xi - x[ip], ay = yi - y[ip], la = std::sqrt(ax * ax + ay * ay);
    const double bx = x[in_] - xi, by = y[in_] - yi, lb = std::sqrt(bx * bx + by * by);
    const double share = 0.5 * (la + lb);
    // film_force(gap, share, sides = 1/2, v_i, v_q)
    const double t = g.t;
    const double vqx = (1 - t) * vx[j] + t * vx[j1], vqy = (1 - t) * vy[j] + t * vy[j1];
    const FilmPoint f =
        film_point<kTangential>(g.gap, g.nx, g.ny, share, 0.5, vx[i] - vqx, vy[i] - vqy, p);
    double fx = f.fx, fy = f.fy;
    o_e[w] = f.energy;
    o_d[w] = f.dissipated;
    o_0x[w] = -(1 - t) * fx, o_0y[w] = -(1 - t) * fy;
    o_1x[w] = -t * fx, o_1y[w] = -t * fy;
    // add_share_gradient(a, la, b, lb, dU_dw) onto (0, on_node = f, 0)
    double px = 0, py = 0, qx = 0, qy = 0;
    film_share_gradient(ax, ay, la, bx, by, lb, f.share_gradient, px, py, fx, fy, qx, qy);
    o_nx[w] = fx, o_ny[w] = fy, o_px[w] = px, o_py[w] = py, o_qx[w] = qx, o_qy[w] = qy;
    o_g[w] = g.gap;
  }
}

// The arrays as __restrict parameters: GCC does not take __restrict on pointers loaded from a
// struct as proof that they do not alias, and without it would not vectorise ("possible alias
// involving gather/scatter").
__attribute__((always_inline)) inline void contacts_body(const FilmForceInput& in, std::size_t w0,
                                                         std::size_t w1, const FilmForceOutput& o) {
  if (in.law.tangential)
    contacts_loop<true>(w0, w1, in, in.x, in.y, in.vx, in.vy, in.node, in.segment, in.end, in.prev,
                        in.next, o.node_x, o.node_y, o.prev_x, o.prev_y, o.next_x, o.next_y, o.s0_x,
                        o.s0_y, o.s1_x, o.s1_y, o.energy, o.dissipated, o.gap, o.inside);
  else
    contacts_loop<false>(w0, w1, in, in.x, in.y, in.vx, in.vy, in.node, in.segment, in.end, in.prev,
                         in.next, o.node_x, o.node_y, o.prev_x, o.prev_y, o.next_x, o.next_y,
                         o.s0_x, o.s0_y, o.s1_x, o.s1_y, o.energy, o.dissipated, o.gap, o.inside);
}

using GapsFn = void (*)(const FilmGapInput&, std::size_t, std::size_t, double*);
using NearFn = void (*)(const FilmGapInput&, double, std::size_t, std::size_t, double*);
using MovedFn = std::size_t (*)(const double*, const double*, const double*, const double*,
                                std::size_t, double);
using ContactsFn = void (*)(const FilmForceInput&, std::size_t, std::size_t,
                            const FilmForceOutput&);

// Each pass's builds; the readable ones (DYSMAL_SIMD=reference) are the same bodies, one
// candidate at a time.
#define GAP_PARAMS (const FilmGapInput& in, std::size_t k0, std::size_t k1, double* gap)
#define NEAR_PARAMS \
  (const FilmGapInput& in, double reach, std::size_t k0, std::size_t k1, double* keep)
#define MOVED_PARAMS                                                                    \
  (const double* x, const double* y, const double* rx, const double* ry, std::size_t n, \
   double limit2)
#define CONTACT_PARAMS \
  (const FilmForceInput& in, std::size_t w0, std::size_t w1, const FilmForceOutput& out)
DYSMAL_SCALAR_BUILD(gaps, gaps_body, void, GAP_PARAMS, (in, k0, k1, gap))
DYSMAL_SCALAR_BUILD(near, near_body, void, NEAR_PARAMS, (in, reach, k0, k1, keep))
DYSMAL_SCALAR_BUILD(moved, moved_body, std::size_t, MOVED_PARAMS, (x, y, rx, ry, n, limit2))
DYSMAL_SCALAR_BUILD(contacts, contacts_body, void, CONTACT_PARAMS, (in, w0, w1, out))
DYSMAL_VECTOR_BUILDS(GapsFn, kGaps, gaps, gaps_body, gaps_reference, void, GAP_PARAMS,
                     (in, k0, k1, gap));
DYSMAL_VECTOR_BUILDS(NearFn, kNear, near, near_body, near_reference, void, NEAR_PARAMS,
                     (in, reach, k0, k1, keep));
DYSMAL_VECTOR_BUILDS(MovedFn, kMoved, moved, moved_body, moved_reference, std::size_t, MOVED_PARAMS,
                     (x, y, rx, ry, n, limit2));
DYSMAL_VECTOR_BUILDS(ContactsFn, kContacts, contacts, contacts_body, contacts_reference, void,
                     CONTACT_PARAMS, (in, w0, w1, out));
#undef GAP_PARAMS
#undef NEAR_PARAMS
#undef MOVED_PARAMS
#undef CONTACT_PARAMS

}  // namespace

void film_candidate_gaps(const FilmGapInput& in, std::size_t k0, std::size_t k1, double* gap) {
  simd::pick(kGaps)(in, k0, k1, gap);
}

void film_contact_forces(const FilmForceInput& in, std::size_t w0, std::size_t w1,
                         const FilmForceOutput& out) {
  simd::pick(kContacts)(in, w0, w1, out);
}

void film_candidate_near(const FilmGapInput& in, double reach, std::size_t k0, std::size_t k1,
                         double* keep) {
  simd::pick(kNear)(in, reach, k0, k1, keep);
}

std::size_t count_moved(const double* x, const double* y, const double* ref_x, const double* ref_y,
                        std::size_t n, double limit2) {
  return simd::pick(kMoved)(x, y, ref_x, ref_y, n, limit2);
}

}  // namespace dysmal
