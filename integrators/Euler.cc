// Explicit Euler: "semi_implicit" (symplectic: v from F, then x from the new v) and "forward"
// (x from the old v), spec section 4.
#include "engine/Registry.h"
#include "engine/ThreadPool.h"

namespace dysmal {

class Euler : public Integrator {
 public:
  Euler(Params& p, const BuildContext&) {
    forward_ = p.choice("variant", "semi_implicit", {"semi_implicit", "forward"}) == "forward";
    read_dt(p);
  }

  void step(StepContext& run) override {
    run.forces.compute_forces();
    auto& n = run.state.nodes;
    run.pool.for_blocks(n.size(), [&](std::size_t i0, std::size_t i1) {
      double* x = n.x.data();
      double* y = n.y.data();
      double* vx = n.vx.data();
      double* vy = n.vy.data();
      const double* fx = n.fx.data();
      const double* fy = n.fy.data();
      const double* m = n.mass.data();
      if (forward_) {
        for (std::size_t i = i0; i < i1; ++i) {
          x[i] += dt * vx[i];
          y[i] += dt * vy[i];
          vx[i] += dt * fx[i] / m[i];
          vy[i] += dt * fy[i] / m[i];
        }
      } else {
        for (std::size_t i = i0; i < i1; ++i) {
          vx[i] += dt * fx[i] / m[i];
          vy[i] += dt * fy[i] / m[i];
          x[i] += dt * vx[i];
          y[i] += dt * vy[i];
        }
      }
    });
  }
  // Forward Euler amplifies every undamped oscillation, whatever dt (|1 + i omega dt| > 1).
  double stability_bound() const override { return forward_ ? 0.0 : 2.0; }

 private:
  bool forward_ = false;
};

DYSMAL_REGISTER_INTEGRATOR("euler", Euler,
                           "explicit Euler, variant semi_implicit (default) or forward")

}  // namespace dysmal
