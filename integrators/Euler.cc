// Explicit Euler: "semi_implicit" (symplectic: v from F, then x from the new v) and "forward"
// (x from the old v), spec section 4.
#include "engine/Registry.h"
#include "engine/ThreadPool.h"

namespace dysmal {

namespace {

// The arrays as __restrict parameters, so that GCC vectorises the loops.
void update(bool forward, double dt, std::size_t i0, std::size_t i1, double* __restrict x,
            double* __restrict y, double* __restrict vx, double* __restrict vy,
            const double* __restrict fx, const double* __restrict fy, const double* __restrict m) {
  if (forward) {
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
}

}  // namespace

class Euler : public Integrator {
 public:
  Euler(Params& p, const BuildContext&) {
    forward_ = p.choice("variant", "semi_implicit", {"semi_implicit", "forward"}) == "forward";
  }

  void step(StepContext& run) override {
    run.forces.compute_forces();
    auto& n = run.state.nodes;
    const double dt = run.dt;
    const bool forward = forward_;
    run.pool.for_blocks(n.size(), [&](std::size_t i0, std::size_t i1) {
      update(forward, dt, i0, i1, n.x.data(), n.y.data(), n.vx.data(), n.vy.data(), n.fx.data(),
             n.fy.data(), n.mass.data());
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
