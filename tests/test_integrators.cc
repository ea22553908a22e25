// Integrators against exact solutions: a damped harmonic oscillator (the example plugin force),
// convergence orders, forward Euler's exact energy growth, and self-convergence of a freely
// oscillating bubble.
#include <doctest/doctest.h>

#include <cmath>

#include "engine/Geometry.h"
#include "tests/Helpers.h"

using namespace dysmal;

namespace {

// One bubble moving rigidly (all nodes start with the same velocity) tied by the plugin's
// spring and dashpot: every node is the oscillator x'' = -omega^2 x - c x'. Rigid motion keeps
// the segment lengths and so the masses fixed.
json oscillator(const std::string& integrator, const std::string& variant, double dt, double omega,
                double damping, long long steps) {
  json c = testing::single_bubble(12);
  c["plugins"] = {DYSMAL_PLUGIN_PATH};
  if (integrator == "heun") c["plugins"].push_back(DYSMAL_HEUN_PATH);  // the guide's example scheme
  c["scene"]["bubbles"][0]["velocity"] = {1e-3, 0.0};
  c["forces"] = {{{"type", "harmonic_anchor"}, {"omega", omega}, {"damping", damping}}};
  c["integrator"] = {{"type", integrator}, {"dt", dt}};
  if (!variant.empty()) c["integrator"]["variant"] = variant;
  c["run"] = {{"steps", steps}};
  return c;
}

// Exact displacement of x'' = -w^2 x - c x', x(0) = 0, x'(0) = v0.
double exact_displacement(double t, double v0, double w, double c) {
  const double wd = std::sqrt(w * w - 0.25 * c * c);
  return v0 / wd * std::exp(-0.5 * c * t) * std::sin(wd * t);
}

double oscillator_error(const std::string& integrator, const std::string& variant, double dt) {
  const double omega = 1e4, damping = 2e3, t_end = 1e-3;
  const long long steps = std::llround(t_end / dt);
  auto lp = testing::load(oscillator(integrator, variant, dt, omega, damping, steps));
  const double x0 = lp.sim->state.nodes.x[0];
  lp.sim->start();
  lp.sim->run_steps(steps);
  return std::abs(lp.sim->state.nodes.x[0] - x0 - exact_displacement(t_end, 1e-3, omega, damping));
}

double observed_order(const std::string& integrator, const std::string& variant) {
  const double e1 = oscillator_error(integrator, variant, 4e-6);
  const double e2 = oscillator_error(integrator, variant, 2e-6);
  const double e3 = oscillator_error(integrator, variant, 1e-6);
  MESSAGE(integrator << " " << variant << ": errors " << e1 << " " << e2 << " " << e3);
  return 0.5 * (std::log2(e1 / e2) + std::log2(e2 / e3));
}

// The undamped oscillator's energy (per unit mass) after `steps` over its start.
double energy_ratio(const std::string& integrator, const std::string& variant, double dt,
                    double omega, long long steps) {
  auto lp = testing::load(oscillator(integrator, variant, dt, omega, 0, steps));
  const double x0 = lp.sim->state.nodes.x[0], y0 = lp.sim->state.nodes.y[0];
  auto energy = [&](const State& s) {
    const double dx = s.nodes.x[0] - x0, dy = s.nodes.y[0] - y0;
    return 0.5 * (omega * omega * (dx * dx + dy * dy) + s.nodes.vx[0] * s.nodes.vx[0] +
                  s.nodes.vy[0] * s.nodes.vy[0]);
  };
  const double e0 = energy(lp.sim->state);
  lp.sim->start();
  lp.sim->run_steps(steps);
  return energy(lp.sim->state) / e0;
}

}  // namespace

TEST_CASE("the example plugin loads and its force acts") {
  auto lp = testing::load(oscillator("euler", "", 1e-6, 1e4, 0, 10));
  REQUIRE(lp.sim->forces.size() == 1);
  CHECK(lp.sim->forces[0]->type == "harmonic_anchor");
  lp.sim->start();
  lp.sim->run_steps(10);
  CHECK(lp.sim->state.nodes.fx[0] < 0);  // displaced in +x, pulled back
}

TEST_CASE("convergence order on the damped oscillator: semi-implicit Euler 1 and velocity Verlet 2") {
  // omega*dt <= 0.04, so the asymptotic regime holds; the measured orders are 1.00 and 2.00 to
  // about 0.01 (printed), and 0.1 leaves room for the pre-asymptotic terms.
  CHECK(observed_order("euler", "semi_implicit") == doctest::Approx(1.0).epsilon(0.1));
  CHECK(observed_order("velocity_verlet", "") == doctest::Approx(2.0).epsilon(0.05));
  CHECK(observed_order("euler", "forward") == doctest::Approx(1.0).epsilon(0.1));
}

TEST_CASE("forward Euler grows an undamped oscillation by exactly (1 + (omega dt)^2) per step") {
  const double omega = 1e4, dt = 1e-5;  // omega dt = 0.1
  const long long steps = 500;
  for (const std::string variant : {"forward", "semi_implicit"}) {
    const double ratio = energy_ratio("euler", variant, dt, omega, steps);
    if (variant == "forward") {
      // The update matrix [[1, dt], [-w^2 dt, 1]] has determinant 1 + w^2 dt^2 and scales the
      // energy norm by exactly that factor each step.
      CHECK(ratio == doctest::Approx(std::pow(1 + omega * omega * dt * dt, steps)).epsilon(1e-9));
      CHECK(ratio > 100);
    } else {
      // Semi-implicit Euler conserves a modified energy: the plain one stays within omega*dt.
      CHECK(std::abs(ratio - 1) < omega * dt);
    }
  }
}

TEST_CASE(
    "the guide's example integrator (Heun, a plugin): second order, and the exact energy growth of "
    "RK2") {
  // The damped oscillator as above: measured 2.00 (printed).
  CHECK(observed_order("heun", "") == doctest::Approx(2.0).epsilon(0.05));
  // Undamped: each step is (1 - q/2) I + omega dt J in the energy norm, q = (omega dt)^2, so the
  // energy grows by exactly 1 + q^2 / 4 per step, at any dt: no stable omega*dt.
  const double omega = 1e4, dt = 3e-5, q = omega * omega * dt * dt;  // omega dt = 0.3
  const long long steps = 500;
  CHECK(energy_ratio("heun", "", dt, omega, steps) ==
        doctest::Approx(std::pow(1 + 0.25 * q * q, steps)).epsilon(1e-9));
  // Its stability bound is 0, so "auto" has no step to choose and says so.
  json c = oscillator("heun", "", dt, omega, 0, steps);
  c["integrator"]["dt"] = "auto";
  CHECK(testing::load_error(c).find("stability limit") != std::string::npos);
}

TEST_CASE("a freely oscillating bubble converges at first order (semi-implicit) and second (Verlet)") {
  // Small shape oscillation of a 20-node bubble (aspect 1.05), no damping, compared at t = 0.1 ms
  // across dt, dt/2, dt/4; the ratio of successive differences is 2^order. Semi-implicit Euler's
  // error is a bounded O(dt) offset plus an O(dt^2) phase drift that grows with time, so over
  // long runs its apparent order creeps up (1.2 at 0.4 ms); at 0.1 ms it measures 1.07.
  auto final_positions = [](const std::string& integrator, double dt) {
    json c = testing::single_bubble(20, 1e-3, 1.05);
    c["integrator"] = {{"type", integrator}, {"dt", dt}};
    auto lp = testing::load(c);
    lp.sim->start();
    lp.sim->run_steps(std::llround(1e-4 / dt));
    return lp.sim->state.nodes;
  };
  auto distance = [](const NodeArrays& a, const NodeArrays& b) {
    double d = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::hypot(a.x[i] - b.x[i], a.y[i] - b.y[i]));
    return d;
  };
  for (const std::string integrator : {"euler", "velocity_verlet"}) {
    const auto a = final_positions(integrator, 4e-7), b = final_positions(integrator, 2e-7),
               c = final_positions(integrator, 1e-7);
    const double order = std::log2(distance(a, b) / distance(b, c));
    MESSAGE(integrator << ": self-convergence order " << order);
    CHECK(order == doctest::Approx(integrator == "euler" ? 1.0 : 2.0).epsilon(0.1));
  }
}
