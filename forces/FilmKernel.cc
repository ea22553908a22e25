// The film law's vectorised candidate pass and the dispatch of every vectorised kernel: see
// FilmKernel.h. Compiled with -O3 -ffp-contract=off -fno-math-errno -fno-trapping-math
// (CMakeLists.txt): -O3 for GCC's full vectoriser (at -O2 it only vectorises loops that need no
// runtime checks or gathers); -fno-math-errno so that sqrt is the instruction, not a call kept for
// errno; -fno-trapping-math so that comparisons may be evaluated in every lane (GCC 12 would not
// if-convert the loop for SSE2 or AVX2 without it: "control flow in loop"). None of them
// changes a value: no reassociation, no fused operations, no approximations.
#include "forces/FilmKernel.h"

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "forces/RingKernels.h"
#include "forces/laws/FilmLaw.h"  // kFilmTinyLength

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

// The loop, inlined into each instruction-set variant below.
__attribute__((always_inline)) inline void gaps_body(const FilmGapInput& in, std::size_t k0,
                                                     std::size_t k1, double* __restrict gap) {
  const double* __restrict x = in.x;
  const double* __restrict y = in.y;
  const int* __restrict node = in.node;
  const int* __restrict seg = in.segment;
  const int* __restrict end = in.end;
  const double length = in.length_x, half = 0.5 * length, inv = length > 0 ? 1 / length : 0.0;
  const double range = in.range;
  for (std::size_t k = k0; k < k1; ++k) {
    const int i = node[k], j = seg[k], j1 = end[k];
    const double xi = x[i], yi = y[i], xj = x[j], yj = y[j], xe = x[j1], ye = y[j1];
    const double sh = image_shift(xj - xi, length, half, inv);
    const bool far = box_beyond(xi, yi, xj, yj, xe, ye, sh, range);
    // node_segment_gap(xi, s0, s1) with s0 = (xj + sh, yj), s1 = (xe + sh, ye).
    const double s0x = xj + sh, s1x = xe + sh;
    const double dx = s1x - s0x, dy = ye - yj, dd = dx * dx + dy * dy;
    double t = ((xi - s0x) * dx + (yi - yj) * dy) / (dd > 0 ? dd : 1.0);
    t = dd > 0 ? t : 0.0;
    t = t < 0 ? 0.0 : (t > 1 ? 1.0 : t);
    const double rx = xi - (s0x + t * dx), ry = yi - (yj + t * dy);
    const double g = std::sqrt(rx * rx + ry * ry);
    gap[k] = far ? INFINITY : g;
  }
}

__attribute__((always_inline)) inline void near_body(const FilmGapInput& in, double reach,
                                                     std::size_t k0, std::size_t k1,
                                                     double* __restrict keep) {
  const double* __restrict x = in.x;
  const double* __restrict y = in.y;
  const int* __restrict node = in.node;
  const int* __restrict seg = in.segment;
  const int* __restrict end = in.end;
  const double length = in.length_x, half = 0.5 * length, inv = length > 0 ? 1 / length : 0.0;
  for (std::size_t k = k0; k < k1; ++k) {
    const int i = node[k], j = seg[k], j1 = end[k];
    const double xi = x[i], yi = y[i], xj = x[j], yj = y[j], xe = x[j1], ye = y[j1];
    const double sh = image_shift(xj - xi, length, half, inv);
    const bool far = box_beyond(xi, yi, xj, yj, xe, ye, sh, reach);
    keep[k] = far ? 0.0 : 1.0;
  }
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

constexpr double kTinyLength = kFilmTinyLength;

// Every operation in the order FilmLaw.h does it (node_segment_gap, inside_outline,
// node_share, film_force with sides = 1/2, add_share_gradient), so the values are the same
// bits; tests/test_film_kernel.cc checks that against FilmLaw.h.
// kTangential: viscous_mode "tangential", a template parameter because GCC 12 does not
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
  const double depth = in.depth, k_e = in.k_e, d_e = in.d_e, d_int = in.d_int, mu = in.viscosity,
               l_floor = in.l_floor;
  for (std::size_t w = w0; w < w1; ++w) {
    const int i = node[w], j = seg[w], j1 = end[w];
    const int ip = prev[i], in_ = next[i], jp = prev[j], jn = next[j1];
    const double xi = x[i], yi = y[i];
    const double sh = image_shift(x[j] - xi, length, half, inv);
    // node_segment_gap
    const double s0x = x[j] + sh, s0y = y[j], s1x = x[j1] + sh, s1y = y[j1];
    const double dx = s1x - s0x, dy = s1y - s0y, dd = dx * dx + dy * dy;
    double t = ((xi - s0x) * dx + (yi - s0y) * dy) / (dd > 0 ? dd : 1.0);
    t = dd > 0 ? t : 0.0;
    t = t < 0 ? 0.0 : (t > 1 ? 1.0 : t);
    const double rx = xi - (s0x + t * dx), ry = yi - (s0y + t * dy);
    const double gap = std::sqrt(rx * rx + ry * ry);
    const double inv_gap = 1 / (gap > 0 ? gap : 1.0);
    const double nx = gap > 0 ? rx * inv_gap : 0.0, ny = gap > 0 ? ry * inv_gap : 0.0;
    // inside_outline: u the segment's outward normal; m the adjacent segment's at the nearer
    // end (sp-s0 at the start, s1-sn at the end), u itself in the interior; ref the end (s0
    // in the interior). Both neighbours are loaded whatever t is: a load under a condition
    // keeps GCC from vectorising.
    const double ux = s1y - s0y, uy = -(s1x - s0x);
    const bool at_start = t <= 0, at_end = t >= 1;  // t is in [0, 1]: not both
    const double spx = x[jp] + sh, spy = y[jp], snx = x[jn] + sh, sny = y[jn];
    const double psx = s0y - spy, psy = -(s0x - spx), pex = sny - s1y, pey = -(snx - s1x);
    const double mx = at_start ? psx : (at_end ? pex : ux),
                 my = at_start ? psy : (at_end ? pey : uy);
    const double refx = at_end ? s1x : s0x, refy = at_end ? s1y : s0y;
    const double ddx = xi - refx, ddy = yi - refy;
    const double lu = std::sqrt(ux * ux + uy * uy), lm = std::sqrt(mx * mx + my * my);
    const double du = ddx * ux + ddy * uy, dm = ddx * mx + ddy * my;
    const double side = du * std::max(lm, kTinyLength) + dm * std::max(lu, kTinyLength);
    o_in[w] = side <= 0 ? 1.0 : 0.0;
    // node_share
    const double ax = xi - x[ip], ay = yi - y[ip], la = std::sqrt(ax * ax + ay * ay);
    const double bx = x[in_] - xi, by = y[in_] - yi, lb = std::sqrt(bx * bx + by * by);
    const double share = 0.5 * (la + lb);
    // film_force(gap, share, sides = 0.5, v_i, v_q)
    const double vqx = (1 - t) * vx[j] + t * vx[j1], vqy = (1 - t) * vy[j] + t * vy[j1];
    const double scale = 0.5 * share * depth;
    const bool elastic = gap < d_e, viscous = gap < d_int;
    const double q = 1 - gap / d_e;
    const double push = scale * k_e * q;
    double fx = 0, fy = 0;
    fx += elastic ? push * nx : 0.0;
    fy += elastic ? push * ny : 0.0;
    o_e[w] = elastic ? 0.5 * scale * k_e * d_e * q * q : 0.0;
    const double dU_dw = elastic ? 0.5 * 0.5 * depth * k_e * d_e * q * q : 0.0;
    double dvx = vx[i] - vqx, dvy = vy[i] - vqy;
    const double along = -dvx * ny + dvy * nx;
    if constexpr (kTangential) dvx = -ny * along, dvy = nx * along;
    const double c = scale * mu / (gap > l_floor ? gap : l_floor);
    fx -= viscous ? c * dvx : 0.0;
    fy -= viscous ? c * dvy : 0.0;
    o_d[w] = viscous ? c * (dvx * dvx + dvy * dvy) : 0.0;
    o_0x[w] = -(1 - t) * fx, o_0y[w] = -(1 - t) * fy;
    o_1x[w] = -t * fx, o_1y[w] = -t * fy;
    // add_share_gradient(a, la, b, lb, dU_dw) onto (0, on_node = f, 0)
    const bool shares = dU_dw != 0;
    const double cg = 0.5 * dU_dw;
    const double ia = la > 0 ? 1 / (la > 0 ? la : 1.0) : 0.0,
                 ib = lb > 0 ? 1 / (lb > 0 ? lb : 1.0) : 0.0;
    const double tax = ax * ia, tay = ay * ia, tbx = bx * ib, tby = by * ib;
    double px = 0, py = 0, qx = 0, qy = 0;
    px += shares ? cg * tax : 0.0;
    py += shares ? cg * tay : 0.0;
    fx -= shares ? cg * (tax - tbx) : 0.0;
    fy -= shares ? cg * (tay - tby) : 0.0;
    qx -= shares ? cg * tbx : 0.0;
    qy -= shares ? cg * tby : 0.0;
    o_nx[w] = fx, o_ny[w] = fy, o_px[w] = px, o_py[w] = py, o_qx[w] = qx, o_qy[w] = qy;
    o_g[w] = gap;
  }
}

// The arrays as __restrict parameters: GCC does not take __restrict on pointers loaded from a
// struct as proof that they do not alias, and without it would not vectorise ("possible alias
// involving gather/scatter").
__attribute__((always_inline)) inline void contacts_body(const FilmForceInput& in, std::size_t w0,
                                                         std::size_t w1, const FilmForceOutput& o) {
  if (in.tangential)
    contacts_loop<true>(w0, w1, in, in.x, in.y, in.vx, in.vy, in.node, in.segment, in.end, in.prev,
                        in.next, o.node_x, o.node_y, o.prev_x, o.prev_y, o.next_x, o.next_y, o.s0_x,
                        o.s0_y, o.s1_x, o.s1_y, o.energy, o.dissipated, o.gap, o.inside);
  else
    contacts_loop<false>(w0, w1, in, in.x, in.y, in.vx, in.vy, in.node, in.segment, in.end, in.prev,
                         in.next, o.node_x, o.node_y, o.prev_x, o.prev_y, o.next_x, o.next_y,
                         o.s0_x, o.s0_y, o.s1_x, o.s1_y, o.energy, o.dissipated, o.gap, o.inside);
}

using Kernel = void (*)(const FilmGapInput&, std::size_t, std::size_t, double*);
using NearKernel = void (*)(const FilmGapInput&, double, std::size_t, std::size_t, double*);
using MovedKernel = std::size_t (*)(const double*, const double*, const double*, const double*,
                                    std::size_t, double);
using ContactKernel = void (*)(const FilmForceInput&, std::size_t, std::size_t,
                               const FilmForceOutput&);

void gaps_sse2(const FilmGapInput& in, std::size_t k0, std::size_t k1, double* gap) {
  gaps_body(in, k0, k1, gap);
}
void near_sse2(const FilmGapInput& in, double reach, std::size_t k0, std::size_t k1, double* keep) {
  near_body(in, reach, k0, k1, keep);
}
std::size_t moved_sse2(const double* x, const double* y, const double* rx, const double* ry,
                       std::size_t n, double limit2) {
  return moved_body(x, y, rx, ry, n, limit2);
}
void contacts_sse2(const FilmForceInput& in, std::size_t w0, std::size_t w1,
                   const FilmForceOutput& out) {
  contacts_body(in, w0, w1, out);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define DYSMAL_X86_VARIANTS 1
__attribute__((target("avx2"))) void gaps_avx2(const FilmGapInput& in, std::size_t k0,
                                               std::size_t k1, double* gap) {
  gaps_body(in, k0, k1, gap);
}
__attribute__((target("avx512f"))) void gaps_avx512(const FilmGapInput& in, std::size_t k0,
                                                    std::size_t k1, double* gap) {
  gaps_body(in, k0, k1, gap);
}
__attribute__((target("avx2"))) void near_avx2(const FilmGapInput& in, double reach, std::size_t k0,
                                               std::size_t k1, double* keep) {
  near_body(in, reach, k0, k1, keep);
}
__attribute__((target("avx512f"))) void near_avx512(const FilmGapInput& in, double reach,
                                                    std::size_t k0, std::size_t k1, double* keep) {
  near_body(in, reach, k0, k1, keep);
}
__attribute__((target("avx2"))) std::size_t moved_avx2(const double* x, const double* y,
                                                       const double* rx, const double* ry,
                                                       std::size_t n, double limit2) {
  return moved_body(x, y, rx, ry, n, limit2);
}
__attribute__((target("avx512f"))) std::size_t moved_avx512(const double* x, const double* y,
                                                            const double* rx, const double* ry,
                                                            std::size_t n, double limit2) {
  return moved_body(x, y, rx, ry, n, limit2);
}
__attribute__((target("avx2"))) void contacts_avx2(const FilmForceInput& in, std::size_t w0,
                                                   std::size_t w1, const FilmForceOutput& out) {
  contacts_body(in, w0, w1, out);
}
__attribute__((target("avx512f"))) void contacts_avx512(const FilmForceInput& in, std::size_t w0,
                                                        std::size_t w1,
                                                        const FilmForceOutput& out) {
  contacts_body(in, w0, w1, out);
}
#endif

struct Choice {
  Kernel kernel;
  ContactKernel contacts;
  NearKernel near;
  MovedKernel moved;
  RingKernels rings;  // forces/RingKernels.cc
  const char* isa;
};

bool supported(const char* isa) {
  if (std::strcmp(isa, "sse2") == 0) return true;
#ifdef DYSMAL_X86_VARIANTS
  if (std::strcmp(isa, "avx2") == 0) return __builtin_cpu_supports("avx2");
  if (std::strcmp(isa, "avx512") == 0 || std::strcmp(isa, "avx512f") == 0)
    return __builtin_cpu_supports("avx512f");
#endif
  return false;
}

Choice make(const char* isa) {
#ifdef DYSMAL_X86_VARIANTS
  if (std::strcmp(isa, "avx512") == 0 || std::strcmp(isa, "avx512f") == 0)
    return {gaps_avx512, contacts_avx512, near_avx512, moved_avx512, ring_kernels_for("avx512f"),
            "avx512f"};
  if (std::strcmp(isa, "avx2") == 0)
    return {gaps_avx2, contacts_avx2, near_avx2, moved_avx2, ring_kernels_for("avx2"), "avx2"};
#endif
  (void)isa;
  return {gaps_sse2, contacts_sse2, near_sse2, moved_sse2, ring_kernels_for("sse2"), "sse2"};
}

Choice initial() {
  if (const char* want = std::getenv("DYSMAL_SIMD"); want && *want && supported(want))
    return make(want);
  // An unknown or unsupported DYSMAL_SIMD falls back to the best the processor has (the
  // benchmark prints which one ran).
  if (supported("avx512")) return make("avx512");
  if (supported("avx2")) return make("avx2");
  return make("sse2");
}

Choice& choice() {
  static Choice c = initial();
  return c;
}

}  // namespace

void film_candidate_gaps(const FilmGapInput& in, std::size_t k0, std::size_t k1, double* gap) {
  choice().kernel(in, k0, k1, gap);
}

void film_contact_forces(const FilmForceInput& in, std::size_t w0, std::size_t w1,
                         const FilmForceOutput& out) {
  choice().contacts(in, w0, w1, out);
}

void film_candidate_near(const FilmGapInput& in, double reach, std::size_t k0, std::size_t k1,
                         double* keep) {
  choice().near(in, reach, k0, k1, keep);
}

std::size_t count_moved(const double* x, const double* y, const double* ref_x, const double* ref_y,
                        std::size_t n, double limit2) {
  return choice().moved(x, y, ref_x, ref_y, n, limit2);
}

void ring_tension(int n, const double* x, const double* y, const double* vx, const double* vy,
                  const double* weight, double tension, const TensionLaw& law, double* fx,
                  double* fy, double* scratch, double* power) {
  choice().rings.tension(n, x, y, vx, vy, weight, tension, law, fx, fy, scratch, power);
}

void ring_pressure(int n, const double* x, const double* y, double gas_constant, double dz,
                   double p_out, double* fx, double* fy, double* scratch) {
  choice().rings.pressure(n, x, y, gas_constant, dz, p_out, fx, fy, scratch);
}

const char* film_kernel_isa() {
  return choice().isa;
}

bool set_film_kernel_isa(const char* isa) {
  if (!supported(isa)) return false;
  choice() = make(isa);
  return true;
}

}  // namespace dysmal
