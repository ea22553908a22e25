// Gas pressure (spec Eq. 2): (p_in - p_out) l_k dz n_k on segment k, half to each node, with
// the isothermal ideal gas p_in = w / (A dz).
#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/Registry.h"
#include "engine/ThreadPool.h"
#include "forces/RingKernels.h"
#include "forces/RingSums.h"

namespace dysmal {

class IdealGasPressure : public Force, public RingForce {
 public:
  // p_out comes from materials.p_out, which also sets the gas constants.
  IdealGasPressure(Params&, const BuildContext& ctx)
      : pool_(ctx.pool), p_out_(ctx.state.materials.p_out) {}

  void compute(State& s) override {
    RingForce* self = this;
    evaluate_rings(&self, 1, s, pool_, false);
  }

  void begin_rings(const State& s, int parts) override { scratch_.prepare(s, parts, 5); }

  // The vectorised ring (forces/RingKernels.cc): the area by the shoelace from node 0 in eight
  // lanes, dp = w / (A dz) - p_out, half of dp dz l_k n_k to each end node.
  void add_ring(State& s, int b, int part) override {
    const int first = s.bubbles.first[b], n = s.bubbles.count[b];
    ring_pressure(n, s.nodes.x.data() + first, s.nodes.y.data() + first, s.bubbles.gas_constant[b],
                  s.box.depth, p_out_, s.nodes.fx.data() + first, s.nodes.fy.data() + first,
                  scratch_.array(part, 0));
  }

  // The force is exactly -grad of p_out*V - w*ln(V), V = A dz (isothermal gas free energy);
  // the constant is chosen so that each bubble's term is zero at p_in = p_out.
  double potential_energy(const State& s) const override {
    double e = 0;
    for (std::size_t b = 0; b < s.bubble_count(); ++b) {
      const double v = bubble_volume(s, b);
      const double w = s.bubbles.gas_constant[b];
      e += p_out_ * v - w * std::log(p_out_ * v / w) - w;
    }
    return e;
  }

  // Breathing mode: radial stiffness 2 p_in l dz / R per node on mass rho d_e l dz, taken at
  // the nominal state (p_in = p_out + sigma/R) so that it stays meaningful on a broken state.
  double max_frequency(const State& s) const override {
    double w2 = 0;
    for (std::size_t b = 0; b < s.bubble_count(); ++b) {
      const double r = s.bubbles.nominal_radius[b];
      const double p_in = p_out_ + s.materials.surface_tension / r;
      w2 = std::max(w2, 2 * p_in / (s.materials.density * s.materials.mass_thickness * r));
    }
    return std::sqrt(w2);
  }

 private:
  static double bubble_volume(const State& s, std::size_t b) {
    const int first = s.bubbles.first[b], n = s.bubbles.count[b];
    double a2 = 0;
    for (int k = 0; k < n; ++k) {
      const int i = first + k, j = first + (k + 1) % n;
      a2 += s.nodes.x[i] * s.nodes.y[j] - s.nodes.x[j] * s.nodes.y[i];
    }
    return 0.5 * a2 * s.box.depth;
  }
  ThreadPool* pool_;
  double p_out_;
  RingScratch scratch_;  // per thread: dx, dy, term, gx, gy of one ring
};

DYSMAL_REGISTER_FORCE("ideal_gas_pressure", IdealGasPressure,
                      "Eq. 2: (p_in - p_out) l_k dz n_k with p_in V = w")

}  // namespace dysmal
