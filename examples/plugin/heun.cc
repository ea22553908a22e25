// Example integrator (docs/adding-a-module.md): Heun's method, the explicit trapezoidal rule
// (second-order Runge-Kutta). An Euler predictor to the end of the step, the forces there, then
// the mean of the two slopes for positions and velocities:
//   x* = x + dt v,  v* = v + dt F(x, v)/m
//   x' = x + dt/2 (v + v*),  v' = v + dt/2 (F(x, v) + F(x*, v*))/m
// Two force evaluations per step, second order. It is not symplectic: on an undamped oscillator
// every step multiplies the energy by exactly 1 + (omega dt)^4 / 4, so no omega*dt is stable and
// stability_bound() says 0 ("dt": "auto" is then refused; a fixed dt runs, with the loader's
// warning). After a step the forces held are those of the predictor (x*, v*), and so are the
// contact powers the budget reads: an example of the scheme, not a study's integrator. Its test:
// tests/test_integrators.cc.
#include <vector>

#include "engine/Registry.h"

namespace {

class Heun : public dysmal::Integrator {
 public:
  Heun(dysmal::Params&, const dysmal::BuildContext&) {}

  void step(dysmal::StepContext& run) override {
    auto& n = run.state.nodes;
    const std::size_t count = n.size();
    const double dt = run.dt, h = 0.5 * dt;
    // F(x, v): the forces of this step's start (a post-step module may have moved nodes since the
    // last evaluation, so they are computed here, not carried over)
    run.forces.compute_forces();
    x0_.assign(n.x.begin(), n.x.end()), y0_.assign(n.y.begin(), n.y.end());
    vx0_.assign(n.vx.begin(), n.vx.end()), vy0_.assign(n.vy.begin(), n.vy.end());
    ax0_.resize(count), ay0_.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      ax0_[i] = n.fx[i] / n.mass[i], ay0_[i] = n.fy[i] / n.mass[i];
      n.x[i] += dt * n.vx[i], n.y[i] += dt * n.vy[i];  // the predictor x*, v*
      n.vx[i] += dt * ax0_[i], n.vy[i] += dt * ay0_[i];
    }
    run.forces.compute_forces();  // F(x*, v*)
    for (std::size_t i = 0; i < count; ++i) {
      n.x[i] = x0_[i] + h * (vx0_[i] + n.vx[i]);
      n.y[i] = y0_[i] + h * (vy0_[i] + n.vy[i]);
      n.vx[i] = vx0_[i] + h * (ax0_[i] + n.fx[i] / n.mass[i]);
      n.vy[i] = vy0_[i] + h * (ay0_[i] + n.fy[i] / n.mass[i]);
    }
  }
  // Unstable on every undamped oscillator (see above): no bound on omega*dt.
  double stability_bound() const override { return 0.0; }

 private:
  std::vector<double> x0_, y0_, vx0_, vy0_, ax0_, ay0_;
};

}  // namespace

DYSMAL_REGISTER_INTEGRATOR("heun", Heun,
                           "plugin example: Heun's method (explicit trapezoidal, RK2), two force "
                           "evaluations per step")
