// Velocity Verlet (spec section 4): half kick, drift, force evaluation, half kick.
// The contact forces depend on velocity, so the force evaluation needs a velocity at the new
// time before the second half kick exists: it is given the predicted v + dt*F_old/m (the first
// order extrapolation). The error this adds is O(dt^2) per unit time, so the scheme stays
// second order (tests/test_integrators.cc measures it).
#include "engine/Registry.h"

namespace dysmal {

class VelocityVerlet : public Integrator {
 public:
  VelocityVerlet(Params&, const BuildContext&) {}

  void start(StepContext& run) override {
    half_vx_.assign(run.state.node_count(), 0.0);
    half_vy_.assign(run.state.node_count(), 0.0);
    // F(x_0, v_0) for the first half kick, unless a checkpoint restored the forces of the
    // interrupted run (which saw the predicted velocity, so recomputing would not be exact).
    if (!run.forces.forces_valid()) run.forces.compute_forces();
    forces_version_ = run.state.version;
  }

  double stability_bound() const override { return 2.0; }  // symplectic

  void step(StepContext& run) override {
    auto& n = run.state.nodes;
    const std::size_t count = n.size();
    if (half_vx_.size() != count) start(run);
    // A post-step module moved nodes since the last evaluation: the forces held are not those
    // of the current positions, and the first half kick needs them.
    if (run.state.version != forces_version_) run.forces.compute_forces();
    const double dt = run.dt, h = 0.5 * dt;
    for (std::size_t i = 0; i < count; ++i) {
      const double ax = n.fx[i] / n.mass[i], ay = n.fy[i] / n.mass[i];
      half_vx_[i] = n.vx[i] + h * ax;
      half_vy_[i] = n.vy[i] + h * ay;
      n.x[i] += dt * half_vx_[i];
      n.y[i] += dt * half_vy_[i];
      n.vx[i] = half_vx_[i] + h * ax;  // predicted velocity for the force evaluation
      n.vy[i] = half_vy_[i] + h * ay;
    }
    run.forces.compute_forces();
    forces_version_ = run.state.version;
    for (std::size_t i = 0; i < count; ++i) {
      n.vx[i] = half_vx_[i] + h * n.fx[i] / n.mass[i];
      n.vy[i] = half_vy_[i] + h * n.fy[i] / n.mass[i];
    }
  }

 private:
  std::vector<double> half_vx_, half_vy_;
  std::uint64_t forces_version_ = 0;
};

DYSMAL_REGISTER_INTEGRATOR("velocity_verlet", VelocityVerlet,
                           "velocity Verlet; velocity-dependent forces see v + dt*F_old/m")

}  // namespace dysmal
