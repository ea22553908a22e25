// Surface tension (spec Eq. 1): segment k pulls its nodes together with sigma*dz*l_k/l_av.
#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/Registry.h"
#include "engine/ThreadPool.h"
#include "forces/FilmKernel.h"
#include "forces/RingSums.h"

namespace dysmal {

class SurfaceTension : public Force {
 public:
  // sigma comes from materials.surface_tension, which also sets the gas constants.
  // "equalize": false drops the spec's l_k/l_av factor (plain tension sigma*dz along every
  // segment, the gradient of sigma*dz*P): a diagnostic, not the model.
  SurfaceTension(Params& p, const BuildContext& ctx)
      : pool_(ctx.pool), sigma_(ctx.state.materials.surface_tension), equalize_(p.flag("equalize", true)) {}

  void compute(State& s) override {
    const double tension = sigma_ * s.box.depth;
    const int threads = pool_->size();
    scratch_.prepare(s, threads, 5);
    pool_->run([&](int t) {
      const auto [b0, b1] = ThreadPool::block(s.bubble_count(), t, threads);
      double* scratch = scratch_.array(t, 0);
      for (std::size_t b = b0; b < b1; ++b) {
        const int first = s.bubbles.first[b], n = s.bubbles.count[b];
        // The vectorised ring (forces/RingKernels.cc): d_k, l_k, the perimeter P in eight
        // lanes, F_k = tension * d_k * N / (P w_k) (equalize) or tension * d_k / l_k.
        ring_tension(n, s.nodes.x.data() + first, s.nodes.y.data() + first,
                     s.nodes.segment_weight.data() + first, tension, equalize_,
                     s.nodes.fx.data() + first, s.nodes.fy.data() + first, scratch);
      }
    });
  }

  // sigma*dz*(P + sum l_k^2 / (l_av w_k)) / 2: equals sigma*dz*P for equal segments, and its rate of
  // change matches the force's power up to terms of second order in the segment-length spread
  // times the rate of change of l_av (docs/model.md).
  double potential_energy(const State& s) const override {
    double e = 0;
    for (std::size_t b = 0; b < s.bubble_count(); ++b) {
      const int first = s.bubbles.first[b], n = s.bubbles.count[b];
      double p = 0, sq = 0;
      for (int k = 0; k < n; ++k) {
        const int i = first + k, j = first + (k + 1) % n;
        const double l = length(s.nodes.x[j] - s.nodes.x[i], s.nodes.y[j] - s.nodes.y[i]);
        p += l;
        sq += l * l / s.nodes.segment_weight[i];
      }
      e += equalize_ ? 0.5 * (p + sq * n / p) : p;
    }
    return sigma_ * s.box.depth * e;
  }

  // Chain of springs of stiffness sigma*dz/l_av on node masses rho*d_e*l_av*dz: highest mode
  // omega = 2 sqrt(sigma / (rho d_e)) / l_av.
  double max_frequency(const State& s) const override {
    double l_min = INFINITY;
    for (std::size_t b = 0; b < s.bubble_count(); ++b) {
      const double pi = std::acos(-1.0);
      l_min = std::min(l_min, 2 * pi * s.bubbles.nominal_radius[b] / s.bubbles.count[b]);
    }
    return 2 * std::sqrt(sigma_ / (s.materials.density * s.materials.mass_thickness)) / l_min;
  }

 private:
  ThreadPool* pool_;
  double sigma_;
  bool equalize_;
  RingScratch scratch_;  // per thread: dx, dy, l, gx, gy of one ring
};

DYSMAL_REGISTER_FORCE("surface_tension", SurfaceTension,
                      "Eq. 1: tension sigma*dz*l_k/l_av along every segment")

}  // namespace dysmal
