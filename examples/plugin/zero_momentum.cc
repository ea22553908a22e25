// Example post-step module (docs/adding-a-module.md): removes the foam's mean velocity, so that
// its total momentum stays zero (what LAMMPS's "fix momentum" does). A free scene pushed by a
// body force on one bubble then keeps its centre of mass at rest. Velocities only: positions
// do not move, so state.version is left alone.
#include "engine/Registry.h"

namespace {

class ZeroMomentum : public dysmal::PostStep {
 public:
  ZeroMomentum(dysmal::Params& p, const dysmal::BuildContext&) {
    every = p.integer("every", 1, dysmal::Bound::at_least(1));
  }
  void apply(dysmal::State& s, double dt) override {
    auto& n = s.nodes;
    double m = 0, px = 0, py = 0, kinetic_before = 0, kinetic_after = 0;
    for (std::size_t i = 0; i < n.size(); ++i) {
      m += n.mass[i], px += n.mass[i] * n.vx[i], py += n.mass[i] * n.vy[i];
      kinetic_before += 0.5 * n.mass[i] * (n.vx[i] * n.vx[i] + n.vy[i] * n.vy[i]);
    }
    const double ux = px / m, uy = py / m;
    for (std::size_t i = 0; i < n.size(); ++i) {
      n.vx[i] -= ux, n.vy[i] -= uy;
      kinetic_after += 0.5 * n.mass[i] * (n.vx[i] * n.vx[i] + n.vy[i] * n.vy[i]);
    }
    // The power budget (spec 6) counts what a post-step module does to the kinetic energy.
    power_ = (kinetic_after - kinetic_before) / (dt * double(every));
  }
  double power() const override { return power_; }

 private:
  double power_ = 0;
};

}  // namespace

DYSMAL_REGISTER_POST_STEP("zero_momentum", ZeroMomentum,
                          "plugin example: removes the mean velocity (total momentum zero)")
