// Mass-proportional drag -rate * m * v on every node: not part of the DySMaL model, a tool for
// relaxing scenes (foam generation, tests) to rest. Never listed in the shear pipelines.
#include "engine/Registry.h"

namespace dysmal {

class NodeDamping : public Force {
 public:
  NodeDamping(Params& p, const BuildContext&) {
    rate_ = p.real("rate", std::nullopt, Bound::non_negative());
  }
  void compute(State& s) override {
    auto& n = s.nodes;
    double power = 0;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const double c = rate_ * n.mass[i];
      n.fx[i] -= c * n.vx[i];
      n.fy[i] -= c * n.vy[i];
      power += c * (n.vx[i] * n.vx[i] + n.vy[i] * n.vy[i]);
    }
    power_ = power;
  }
  double dissipated_power() const override { return power_; }
  // Explicit schemes need rate*dt < 2 for a pure drag.
  double max_frequency(const State&) const override { return rate_; }

 private:
  double rate_;
  double power_ = 0;
};

DYSMAL_REGISTER_FORCE("node_damping", NodeDamping,
                      "relaxation aid: drag -rate*m*v on every node (1/s), not a model force")

}  // namespace dysmal
