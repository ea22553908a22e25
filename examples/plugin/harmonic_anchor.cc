// Example out-of-tree force plugin: ties every node to where it started with a spring and an
// optional dashpot, F = -k (x - x0) - c v per unit node mass. Build it as a shared library and
// list it in "plugins"; see docs/adding-a-force.md. The tests use it as an oscillator with a
// known exact solution.
#include <cmath>

#include "engine/Registry.h"

namespace {

class HarmonicAnchor : public dysmal::Force {
 public:
  HarmonicAnchor(dysmal::Params& p, const dysmal::BuildContext& ctx) {
    omega_ = p.real("omega", std::nullopt, dysmal::Bound::positive());  // 1/s
    damping_ = p.real("damping", 0.0, dysmal::Bound::non_negative());   // 1/s
    x0_ = ctx.state.nodes.x;
    y0_ = ctx.state.nodes.y;
  }
  void compute(dysmal::State& s) override {
    auto& n = s.nodes;
    const double k = omega_ * omega_;
    for (std::size_t i = 0; i < n.size(); ++i) {
      n.fx[i] -= n.mass[i] * (k * (n.x[i] - x0_[i]) + damping_ * n.vx[i]);
      n.fy[i] -= n.mass[i] * (k * (n.y[i] - y0_[i]) + damping_ * n.vy[i]);
    }
  }
  double max_frequency(const dysmal::State&) const override { return omega_; }

 private:
  double omega_, damping_;
  std::vector<double> x0_, y0_;
};

}  // namespace

DYSMAL_REGISTER_FORCE("harmonic_anchor", HarmonicAnchor,
                      "plugin example: spring omega^2*m*(x - x0) and dashpot damping*m*v")
