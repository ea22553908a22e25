// The ring loops of tension and pressure per instruction set: see RingKernels.h. Flags as for
// forces/FilmKernel.cc (CMakeLists.txt), which says why each.
#include "forces/RingKernels.h"

#include <cmath>

#include "engine/Simd.h"
#include "forces/RingSums.h"

namespace dysmal {

namespace {

// One ring's surface tension and gas pressure (the loops of forces/RingSums.h, in the order
// SurfaceTension.cc and IdealGasPressure.cc had them).
__attribute__((always_inline)) inline void tension_body(
    int n, const double* __restrict x, const double* __restrict y, const double* __restrict vx,
    const double* __restrict vy, const double* __restrict weight, double tension,
    const TensionLaw& law, double* fx, double* fy, double* scratch, double* power) {
  double* dx = scratch;
  double* dy = scratch + n;
  double* l = scratch + 2 * n;
  double* gx = scratch + 3 * n;
  double* gy = scratch + 4 * n;
  ring_differences(n, x, y, dx, dy);
  for (int k = 0; k < n; ++k) l[k] = std::sqrt(dx[k] * dx[k] + dy[k] * dy[k]);
  const double perimeter = lane_sum(n, l);
  // |F_k| = tension * l_k / l_av, along t_k = d_k / l_k, so F_k = tension * d_k / l_av. In
  // material terms (spec 4b) l_k / l_av is the stretch (l_k / P) / dm_k with dm_k the segment's
  // material fraction, w_k / N: F_k = tension * d_k * N / (P w_k).
  const double scale = tension * n / perimeter;
  if (law.kind == TensionLaw::kStretch) {
    for (int k = 0; k < n; ++k) {
      const double s_k = scale / weight[k];
      gx[k] = s_k * dx[k], gy[k] = s_k * dy[k];
    }
  } else if (law.kind == TensionLaw::kConstant) {
    for (int k = 0; k < n; ++k) {
      const double s_k = tension / l[k];
      gx[k] = s_k * dx[k], gy[k] = s_k * dy[k];
    }
  } else if (law.kind == TensionLaw::kBoundedMaterial) {
    // The geometric stretch l_k N / P as in Eq. 1, times a bounded material factor m(1 / w_k),
    // m(x) = 1 + u / (1 + (u / a)^4)^(1/4), u = x - 1: equals the stretch law where w_k = 1, and
    // keeps its stiffness against bunched nodes, while material piled on a segment lowers its
    // tension by at most the floor.
    const double below = law.below, above = law.above;
    const double inv_below2 = 1 / (below * below), inv_above2 = 1 / (above * above);
    for (int k = 0; k < n; ++k) {
      const double u = 1 / weight[k] - 1;
      const double c = u < 0 ? inv_below2 : inv_above2;
      const double z = u * u * c;
      const double m = 1 + u / std::sqrt(std::sqrt(1 + z * z));
      const double s_k = scale * m;
      gx[k] = s_k * dx[k], gy[k] = s_k * dy[k];
    }
  } else {
    // Spec 4c, the bounded stretch: T_k = tension * g(s_k), s_k = l_k N / (P w_k), with
    // g(s) = 1 + u / (1 + (u / a)^4)^(1/4), u = s - 1, a = below (u < 0) or above (u >= 0):
    // g rises through 1 with slope 1, equals s to O(u^5), and stays within (1 - below, 1 + above).
    const double below = law.below, above = law.above;
    const double inv_below2 = 1 / (below * below), inv_above2 = 1 / (above * above);
    for (int k = 0; k < n; ++k) {
      const double u = scale / weight[k] * l[k] / tension - 1;
      const double c = u < 0 ? inv_below2 : inv_above2;
      const double z = u * u * c;
      const double g = 1 + u / std::sqrt(std::sqrt(1 + z * z));
      const double s_k = l[k] > 0 ? tension * g / (l[k] > 0 ? l[k] : 1.0) : 0.0;
      gx[k] = s_k * dx[k], gy[k] = s_k * dy[k];
    }
  }
  if (power) {
    // The tension's non-conservative power (spec 6): sum F.v + tension dP/dt
    // = sum_k (tension - T_k) dl_k/dt, dl_k/dt = d_k . (v_k+1 - v_k) / l_k; T_k d_k / l_k = g_k.
    // Each segment's term in one vectorised loop (the last, which wraps round, on its own),
    // then their sum in segment order: the values and the order of the one loop they replace.
    double p = 0;
    if (law.kind != TensionLaw::kConstant) {
      double* __restrict term = scratch + 5 * n;
      const auto power_term = [&](int k, int j) __attribute__((always_inline)) {
        const double dvx = vx[j] - vx[k], dvy = vy[j] - vy[k];
        const double inv_l = l[k] > 0 ? 1 / (l[k] > 0 ? l[k] : 1.0) : 0.0;
        return tension * inv_l * (dx[k] * dvx + dy[k] * dvy) - (gx[k] * dvx + gy[k] * dvy);
      };
      for (int k = 0; k + 1 < n; ++k) term[k] = power_term(k, k + 1);
      term[n - 1] = power_term(n - 1, 0);
      for (int k = 0; k < n; ++k) p += term[k];
    }
    *power = p;
  }
  add_ring_pairs<true>(n, fx, gx);
  add_ring_pairs<true>(n, fy, gy);
}

// The shoelace terms (x_k - x0)(y_k+1 - y0) - (x_k+1 - x0)(y_k - y0), ring closed.
__attribute__((always_inline)) inline void area_terms(int n, const double* __restrict x,
                                                      const double* __restrict y, double x0,
                                                      double y0, double* __restrict term) {
  for (int k = 0; k + 1 < n; ++k)
    term[k] = (x[k] - x0) * (y[k + 1] - y0) - (x[k + 1] - x0) * (y[k] - y0);
  term[n - 1] = (x[n - 1] - x0) * (y[0] - y0) - (x[0] - x0) * (y[n - 1] - y0);
}

__attribute__((always_inline)) inline void pressure_body(int n, const double* __restrict x,
                                                         const double* __restrict y,
                                                         double gas_constant, double dz,
                                                         double p_out, double* fx, double* fy,
                                                         double* scratch) {
  double* dx = scratch;
  double* dy = scratch + n;
  double* term = scratch + 2 * n;
  double* gx = scratch + 3 * n;
  double* gy = scratch + 4 * n;
  area_terms(n, x, y, x[0], y[0], term);
  const double area = 0.5 * lane_sum(n, term);
  const double dp = gas_constant / (area * dz) - p_out;
  // l_k n_k = (dy, -dx); half of dp*dz*l_k*n_k to each end node.
  const double half = 0.5 * dp * dz;
  ring_differences(n, x, y, dx, dy);
  for (int k = 0; k < n; ++k) gx[k] = half * dy[k], gy[k] = -half * dx[k];
  add_ring_pairs<false>(n, fx, gx);
  add_ring_pairs<false>(n, fy, gy);
}

using TensionFn = void (*)(int, const double*, const double*, const double*, const double*,
                           const double*, double, const TensionLaw&, double*, double*, double*,
                           double*);
using PressureFn = void (*)(int, const double*, const double*, double, double, double, double*,
                            double*, double*);

// The readable kernels (DYSMAL_SIMD=reference): Eq. 1 and Eq. 2 as the textbook loops, one
// segment at a time with in-order sums. They differ from the kernels above in rounding only
// (tests/test_vector_passes.cc bounds it); scratch is not used.
double bounded(double u, double a) {  // 1 + u / (1 + (u / a)^4)^(1/4), spec 4c
  return 1 + u / std::pow(1 + std::pow(u / a, 4), 0.25);
}

DYSMAL_SCALAR void tension_reference(int n, const double* x, const double* y, const double* vx,
                                     const double* vy, const double* w, double tension,
                                     const TensionLaw& law, double* fx, double* fy, double*,
                                     double* power) {
  double perimeter = 0;
  for (int k = 0; k < n; ++k) {
    const int j = (k + 1) % n;
    perimeter += std::sqrt((x[j] - x[k]) * (x[j] - x[k]) + (y[j] - y[k]) * (y[j] - y[k]));
  }
  double p = 0;
  for (int k = 0; k < n; ++k) {
    const int j = (k + 1) % n;
    const double dx = x[j] - x[k], dy = y[j] - y[k], l = std::sqrt(dx * dx + dy * dy);
    if (!(l > 0)) continue;                             // a segment of no length pulls nowhere
    const double stretch = l * n / (perimeter * w[k]);  // l_k / l_av in material terms
    double g = stretch;                                 // T_k / tension
    if (law.kind == TensionLaw::kConstant) g = 1;
    if (law.kind == TensionLaw::kBounded)
      g = bounded(stretch - 1, stretch < 1 ? law.below : law.above);
    if (law.kind == TensionLaw::kBoundedMaterial)
      g = l * n / perimeter * bounded(1 / w[k] - 1, 1 / w[k] < 1 ? law.below : law.above);
    const double t_k = tension * g;
    fx[k] += t_k * dx / l, fy[k] += t_k * dy / l;
    fx[j] -= t_k * dx / l, fy[j] -= t_k * dy / l;
    // The non-conservative power (spec 6): (tension - T_k) dl_k/dt.
    if (power) p += (tension - t_k) * (dx * (vx[j] - vx[k]) + dy * (vy[j] - vy[k])) / l;
  }
  if (power) *power = p;
}

DYSMAL_SCALAR void pressure_reference(int n, const double* x, const double* y, double gas_constant,
                                      double dz, double p_out, double* fx, double* fy, double*) {
  double twice_area = 0;  // the shoelace sum from node 0
  for (int k = 0; k < n; ++k) {
    const int j = (k + 1) % n;
    twice_area += (x[k] - x[0]) * (y[j] - y[0]) - (x[j] - x[0]) * (y[k] - y[0]);
  }
  const double dp = gas_constant / (0.5 * twice_area * dz) - p_out;
  for (int k = 0; k < n; ++k) {
    const int j = (k + 1) % n;
    // dp dz l_k n_k, n_k the outward normal: l_k n_k = (dy, -dx); half to each end node.
    const double gx = 0.5 * dp * dz * (y[j] - y[k]), gy = -0.5 * dp * dz * (x[j] - x[k]);
    fx[k] += gx, fy[k] += gy, fx[j] += gx, fy[j] += gy;
  }
}

#define TENSION_PARAMS                                                                           \
  (int n, const double* x, const double* y, const double* vx, const double* vy, const double* w, \
   double t, const TensionLaw& law, double* fx, double* fy, double* scratch, double* power)
#define PRESSURE_PARAMS                                                                            \
  (int n, const double* x, const double* y, double g, double dz, double p, double* fx, double* fy, \
   double* scratch)
DYSMAL_VECTOR_BUILDS(TensionFn, kTension, tension, tension_body, tension_reference, void,
                     TENSION_PARAMS, (n, x, y, vx, vy, w, t, law, fx, fy, scratch, power));
DYSMAL_VECTOR_BUILDS(PressureFn, kPressure, pressure, pressure_body, pressure_reference, void,
                     PRESSURE_PARAMS, (n, x, y, g, dz, p, fx, fy, scratch));
#undef TENSION_PARAMS
#undef PRESSURE_PARAMS

}  // namespace

void ring_tension(int n, const double* x, const double* y, const double* vx, const double* vy,
                  const double* weight, double tension, const TensionLaw& law, double* fx,
                  double* fy, double* scratch, double* power) {
  simd::pick(kTension)(n, x, y, vx, vy, weight, tension, law, fx, fy, scratch, power);
}

void ring_pressure(int n, const double* x, const double* y, double gas_constant, double dz,
                   double p_out, double* fx, double* fy, double* scratch) {
  simd::pick(kPressure)(n, x, y, gas_constant, dz, p_out, fx, fy, scratch);
}

}  // namespace dysmal
