// Energy conservation with the films' elastic law: a glancing collision of two bubbles with no
// viscosity, plain tension (equalize off, the exact gradient of sigma dz P) and the ideal gas,
// so that every force has a potential, and masses from initial lengths. With elastic_law "gradient" the total
// kinetic + surface + gas + film energy is conserved up to the integrator's error; with Eq. 4
// it is not (docs/model.md, "Energy growth").
#include <doctest/doctest.h>

#include <cmath>

#include "engine/Geometry.h"
#include "tests/Helpers.h"

using namespace dysmal;

namespace {
json glancing(const std::string& law, double dt, const std::string& mass = "initial") {
  const double r = 1e-3, gap = 8e-6;
  return {{"materials", {{"viscosity", 0.0}, {"mass", mass}}},
          {"scene", {{"bubbles", {{{"center", {-r - gap / 2, -0.4 * r}}, {"radius", r}, {"nodes", 40}, {"velocity", {0.3, 0.0}}},
                                  {{"center", {r + gap / 2, 0.4 * r}}, {"radius", r}, {"nodes", 40}, {"angle", 0.05},
                                   {"velocity", {-0.3, 0.0}}}}}}},
          {"forces", {{{"type", "surface_tension"}, {"equalize", false}}, {{"type", "ideal_gas_pressure"}},
                      {{"type", "segment_contact"}, {"elastic_law", law}}}},
          {"integrator", {{"type", "euler"}, {"dt", dt}}},
          {"run", {{"steps", 1}}},
          {"output", {{"dir", ""}}}};
}

double total_energy(const Simulation& sim) {
  double e = kinetic_energy(sim.state);
  for (const auto& f : sim.forces) e += f->potential_energy(sim.state);
  return e;
}

// Largest |E(t) - E(0)| over 1.5 ms (the collision; plain tension lets the nodes bunch and a
// bubble folds after 2.6 ms), in units of the initial kinetic energy.
double worst_drift(const std::string& law, double dt, const std::string& mass = "initial") {
  auto lp = testing::load(glancing(law, dt, mass));
  Simulation& sim = *lp.sim;
  sim.start();
  const double e0 = total_energy(sim), k0 = kinetic_energy(sim.state);
  double worst = 0;
  const long long steps = std::llround(1.5e-3 / dt), every = steps / 300;
  for (long long n = 0; n < steps; n += every) {
    sim.run_steps(every);
    worst = std::max(worst, std::abs(total_energy(sim) - e0));
  }
  CHECK(sim.quantity_total("bubble_pairs") >= 0);
  return worst / k0;
}
}  // namespace

TEST_CASE("a glancing collision without viscosity conserves energy with the gradient law and not with Eq. 4") {
  // Semi-implicit Euler conserves a modified energy within O(dt) of the true one, so the
  // gradient law's drift must shrink with dt (measured: 1.4e-2 and 6.7e-3 of the initial
  // kinetic energy at 0.2 and 0.1 us, order 1.07; bound 1e-2); Eq. 4's does not (measured 0.17
  // and 0.20). Masses from initial lengths: with "current" the kinetic energy changes with the
  // segment lengths at fixed velocities and the drift stays at 5-7 % even with the gradient law.
  const double g1 = worst_drift("gradient", 2e-7), g2 = worst_drift("gradient", 1e-7);
  const double e1 = worst_drift("eq4", 2e-7), e2 = worst_drift("eq4", 1e-7);
  MESSAGE("energy drift / initial kinetic energy: gradient ", g1, " ", g2, ", eq4 ", e1, " ", e2);
  CHECK(g2 < 0.7 * g1);
  CHECK(g2 < 1e-2);
  CHECK(e2 > 10 * g2);
  CHECK(e2 > 0.7 * e1);
}

TEST_CASE("a glancing collision without viscosity conserves energy with the film law to first order in dt") {
  // The film law is the gradient of its film energy by construction (tests/test_film_law.cc), so
  // the drift is the integrator's: it must halve with dt. Measured (initial masses): 1.35e-2 and
  // 6.7e-3 of the initial kinetic energy at 0.2 and 0.1 us (at 0.1 us the same as the gradient
  // law: the bubbles' own ringing sets the worst moment); bound 1e-2 at 0.1 us and a ratio
  // below 0.7. Current masses: 0.10 at 0.1 us. With masses from current lengths the kinetic energy also changes at fixed
  // velocities: the measured drift is reported, and it is why shear pipelines choose initial
  // masses (docs/model.md, "Masses").
  const double f1 = worst_drift("film", 2e-7), f2 = worst_drift("film", 1e-7);
  const double c2 = worst_drift("film", 1e-7, "current");
  MESSAGE("energy drift / initial kinetic energy: film ", f1, " ", f2, "; film with current masses ", c2);
  CHECK(f2 < 0.7 * f1);
  CHECK(f2 < 1e-2);
}
