// Spec 6's power budget (version 2.1) step by step: on a short sheared run with outline
// redistribution, the energy the walls put in, less what the films dissipate, plus what the
// tension's non-conservative forces and the post-step module put in, equals the change of the
// stored energy (kinetic + surface + gas + film) at every step of a window, to the time-step
// error, which halves with dt.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "engine/FoamRelaxation.h"
#include "engine/Geometry.h"
#include "observables/BudgetWarnings.h"
#include "tests/Helpers.h"

using namespace dysmal;

namespace {

json sheared_foam(double dt) {
  return {
      {"scene",
       {{"box", testing::tiny_box()},
        {"foam", {{"count", 12}, {"packing_fraction", 0.85}, {"nodes", 24}, {"seed", 3}}}}},
      {"forces", testing::foam_forces()},
      {"post_step",
       {{{"type", "redistribute"}, {"rate", 1e5}, {"max_step", 5e-6 * dt / 1e-6}, {"every", 1}}}},
      {"integrator", {{"type", "euler"}, {"dt", dt}}},
      {"budget", {{"every", 1}}},
      {"run", {{"steps", 1}}},
      {"output", {{"dir", ""}}}};
}

// Relaxes the foam into contact and sets the walls moving at `rate` (1/s) across the 6-mm gap.
void relax_and_shear(Simulation& sim, double rate) {
  FoamRelaxation relax;
  relax.ramp = 0.01, relax.settle = 0.05;
  relax_foam(sim, relax);
  const double u = rate * 6e-3;
  sim.state.walls[0].velocity_x = -u / 2, sim.state.walls[1].velocity_x = u / 2;
}

struct Window {
  double worst = 0;  // largest |residual| over the window's steps (J)
  double without_nc = 0, without_post = 0, without_films = 0;  // the same, one channel left out
  double scale = 0;  // the channels' energies over the window, in magnitude (J)
  double walls = 0;  // the walls' work over the window (J)
};

// Shears the relaxed foam at 150 1/s for 2 ms, then records the budget's residual at every step
// of the next 2 ms.
Window residuals(double dt) {
  LoadedPipeline lp = testing::load(sheared_foam(dt));
  Simulation& sim = *lp.sim;
  relax_and_shear(sim, 150);
  const long long warm = std::llround(2e-3 / dt), steps = std::llround(2e-3 / dt);
  sim.run_steps(warm);
  const EnergyLedger l0 = sim.state.ledger;
  const double e0 = sim.stored_energy();
  Window w;
  for (long long i = 0; i < steps; ++i) {
    sim.run_steps(1);
    const EnergyLedger& l = sim.state.ledger;
    const double walls = l.walls - l0.walls, films = l.films - l0.films,
                 nc = l.nonconservative - l0.nonconservative,
                 post = (l.post_kinetic - l0.post_kinetic) + (l.post_stored - l0.post_stored);
    const double residual = walls - films + nc + post - (sim.stored_energy() - e0);
    w.worst = std::max(w.worst, std::abs(residual));
    w.without_nc = std::max(w.without_nc, std::abs(residual - nc));
    w.without_post = std::max(w.without_post, std::abs(residual - post));
    w.without_films = std::max(w.without_films, std::abs(residual + films));
    w.scale = std::abs(walls) + std::abs(films) + std::abs(nc) + std::abs(post);
    w.walls = walls;
  }
  return w;
}

}  // namespace

TEST_CASE("power budget: the named channels match the stored energy's change at every step") {
  const Window coarse = residuals(1e-6), fine = residuals(5e-7);
  MESSAGE("walls' work over the window " << coarse.walls << " J; largest residual at any step "
                                         << coarse.worst << " J (dt = 1 us), " << fine.worst
                                         << " J (0.5 us)");
  MESSAGE("leaving out the tension's channel: "
          << coarse.without_nc << " J; the post-step's: " << coarse.without_post
          << " J; the films': " << coarse.without_films << " J");
  REQUIRE(coarse.walls > 0);
  // Measured (2026-12-16): 1.6 % of the walls' work at dt = 1 us, 1.0 % at 0.5 us. The bound
  // 3 % is twice the measurement; the residual is the integrator's (semi-implicit Euler, first
  // order, near its stability limit in the films): it must fall with dt, by 0.65 measured.
  CHECK(coarse.worst < 0.03 * coarse.walls);
  CHECK(fine.worst < 0.8 * coarse.worst);
  // The tension's and the films' channels count: without either the residual is past the
  // bound (so this test can fail). The post-step's is small here (0.8 % of the walls' work);
  // leaving it out gives 0.8 % instead of 1.6 %: the stored energy its moves add is what the
  // integrator's error takes back (docs/model.md, "Model version 2.1": the budget's residual).
  CHECK(coarse.without_nc > 0.03 * coarse.walls);
  CHECK(coarse.without_films > 0.03 * coarse.walls);
}

TEST_CASE(
    "power budget: the post-step channel is the kinetic and stored energy its application "
    "changes") {
  // One application of redistribution on a sheared foam, measured here from the state before
  // and after (kinetic energy from the nodes, stored energy from every force module): the
  // ledger's two post-step entries for that step must be those changes (budget.every = 1).
  LoadedPipeline lp = testing::load(sheared_foam(1e-6));
  Simulation& sim = *lp.sim;
  relax_and_shear(sim, 150);  // walls at -0.45 and 0.45 m/s
  sim.run_steps(1000);
  // Replay the next step by hand: the integrator, then the module on a copy.
  Simulation& s2 = sim;
  const EnergyLedger before = s2.state.ledger;
  State probe = s2.state;
  s2.run_steps(1);
  const double kinetic = s2.state.ledger.post_kinetic - before.post_kinetic;
  const double stored = s2.state.ledger.post_stored - before.post_stored;
  // The same step on the probe: integrate with the run's own modules, then apply the post-step.
  std::swap(s2.state, probe);
  s2.compute_forces();
  auto& n = s2.state.nodes;
  for (std::size_t i = 0; i < n.size(); ++i) {
    n.vx[i] += 1e-6 * n.fx[i] / n.mass[i], n.vy[i] += 1e-6 * n.fy[i] / n.mass[i];
    n.x[i] += 1e-6 * n.vx[i], n.y[i] += 1e-6 * n.vy[i];
  }
  const double k0 = kinetic_energy(s2.state), e0 = s2.stored_energy();
  s2.post_steps[0]->apply(s2.state, 1e-6);
  const double k1 = kinetic_energy(s2.state), e1 = s2.stored_energy();
  std::swap(s2.state, probe);
  CHECK(kinetic != 0);
  CHECK(kinetic == doctest::Approx(k1 - k0).epsilon(1e-9));
  CHECK(stored == doctest::Approx((e1 - e0) - (k1 - k0)).epsilon(1e-6));
}

TEST_CASE("power budget: a split's energy jump is counted once, whatever budget.every") {
  // The sheared foam above with break-up by outline stress (tests/ShearRunHelpers.h's tiny
  // cascade: 1.5 Pa at 200 1/s splits bubbles within 1-3 ms), run with the budget measured every
  // step and every 50 steps. The trajectory is the same (the budget only measures); the ledger's
  // post-step channel must be too, up to the extrapolation of redistribution's small smooth part.
  // Before the event channel (2026-12-16) a split on a measuring step was counted 50 times.
  struct Result {
    double residual = 0, jump = 0, walls = 0;
    std::size_t bubbles = 0;
  };
  auto run = [](long long every) {
    json c = sheared_foam(1e-6);
    c["post_step"].push_back({{"type", "breakup"},
                              {"criterion", "stress"},
                              {"critical_stress", 1.5},
                              {"check_every", 50}});
    c["budget"]["every"] = every;
    LoadedPipeline lp = testing::load(c);
    Simulation& sim = *lp.sim;
    relax_and_shear(sim, 200);
    const EnergyLedger l0 = sim.state.ledger;
    const double e0 = sim.stored_energy();
    Result r;
    // 2400 steps: splits from 1.45 ms on; this cascade stops by a squeezed film at 2.91 ms.
    for (int i = 0; i < 2400; ++i) {
      const auto layout = sim.state.topology;
      const double post_before = sim.state.ledger.post_stored;
      sim.run_steps(1);
      if (sim.state.topology != layout) r.jump += sim.state.ledger.post_stored - post_before;
    }
    const EnergyLedger& l = sim.state.ledger;
    r.walls = l.walls - l0.walls;
    r.residual = (l.walls - l0.walls) - (l.films - l0.films) +
                 (l.nonconservative - l0.nonconservative) + (l.post_kinetic - l0.post_kinetic) +
                 (l.post_stored - l0.post_stored) - (sim.stored_energy() - e0);
    r.bubbles = sim.state.bubble_count();
    return r;
  };
  const Result each = run(1), sparse = run(50);
  MESSAGE("bubbles 12 -> " << each.bubbles << "; walls' work " << each.walls
                           << " J; the splits' jumps " << each.jump << " J (measured every step); "
                           << "residual " << each.residual << " J every step, " << sparse.residual
                           << " J every 50 steps");
  REQUIRE(each.bubbles > 12);  // splits happened
  CHECK(sparse.bubbles == each.bubbles);
  // The jumps matter (measured: 8 times the walls' work over the window, mostly the two new
  // faces' surface energy of each split): counted 50 times they would move the residual by 49 of
  // them. Counted once, the two residuals differ by the extrapolation of redistribution's smooth
  // part only: measured 7 % of the jumps; allowed 20 %.
  REQUIRE(std::abs(each.jump) > 0.01 * each.walls);
  CHECK(std::abs(sparse.residual - each.residual) < 0.2 * std::abs(each.jump));
}

TEST_CASE(
    "power budget: every dissipative force reaches the films' channel, not only the contacts") {
  // One bubble of 32 nodes gliding at 0.1 m/s under node_damping alone (rate r = 100 1/s, no
  // other force): every node slows alike, so the kinetic energy it loses is what the damping
  // dissipates (the channel held 0 here before every dissipative force was summed into it).
  // Semi-implicit Euler: KE_n+1 = KE_n (1 - r dt)^2 while the channel counts 2 r dt KE_n, so
  // the residual is r dt / 2 of the dissipated energy (5e-5 at 1 us), first order in dt.
  auto residual = [](double dt) {
    json c = testing::single_bubble(32, 1e-3);
    c["scene"]["bubbles"][0]["velocity"] = {0.1, 0.0};
    c["forces"] = {{{"type", "node_damping"}, {"rate", 100.0}}};
    c["integrator"]["dt"] = dt;
    auto lp = testing::load(c);
    Simulation& sim = *lp.sim;
    sim.start();
    const double before = sim.stored_energy();
    sim.run_steps(std::llround(0.01 / dt));
    const double films = sim.state.ledger.films, lost = before - sim.stored_energy();
    CHECK(lost > 0.8 * before);  // exp(-2) of it is left after 0.01 s
    return (films - lost) / films;
  };
  const double r1 = residual(1e-6), r2 = residual(5e-7);
  MESSAGE("the budget's residual over the dissipated energy: " << r1 << " at dt 1 us, " << r2
                                                               << " at 0.5 us");
  CHECK(std::abs(r1) == doctest::Approx(5e-5).epsilon(0.05).scale(0));
  CHECK(r2 / r1 == doctest::Approx(0.5).epsilon(0.05).scale(0));
}

TEST_CASE("power budget: the window's warnings name the channel that feeds the films") {
  // Made-up window means (W) whose diagnosis is known by hand.
  auto has = [](const std::vector<std::string>& ws, const std::string& text) {
    return std::any_of(ws.begin(), ws.end(),
                       [&](const std::string& w) { return w.find(text) != std::string::npos; });
  };
  // A closed budget whose films dissipate what the walls put in: nothing to say.
  CHECK(budget_warnings(1, {1e-6, 1e-6, 0, 0, 0}).empty());
  // No power in (a rest window): nothing to divide by, nothing said.
  CHECK(budget_warnings(0, {0, 1e-9, 0, 0, 0}).empty());
  // Films at 1.08 of the walls, redistribution putting in 0.08 of them: the budget closes, and the
  // films' excess is redistribution's, so the contact law is not blamed; but 0.08 is more than
  // the 5 % a post-step may put in.
  {
    const auto ws = budget_warnings(2, {1e-6, 1.08e-6, 0.08e-6, 0, 0});
    REQUIRE(ws.size() == 2);
    CHECK(has(ws, "1.08 times"));
    CHECK(has(ws, "put in the rest"));
    CHECK_FALSE(has(ws, "making energy"));
    CHECK(has(ws, "redistribution puts in 8e-08 W, 0.08 of the walls' power (more than 5 %)"));
  }
  // Redistribution at 0.04 of the walls' power, films covered: nothing to say; taking power out
  // (the top rates' velocity interpolation), at any share: no remesher warning either.
  CHECK(budget_warnings(4, {1e-6, 1.04e-6, 0.04e-6, 0, 0}).empty());
  CHECK(budget_warnings(5, {1e-6, 0.83e-6, -0.17e-6, 0, 0}).empty());
  // Films at 1.5 of the walls with no other source: energy is made, and the budget is 1.5.
  {
    const auto ws = budget_warnings(3, {1e-6, 1.5e-6, 0, 0, 0});
    REQUIRE(ws.size() == 2);
    CHECK(has(ws,
              "1.50 times what the walls, redistribution and the tension put in together: "
              "the contact law is making energy"));
    CHECK(has(ws, "account for 1.500 of the walls'"));
  }
  // The lognormal-0.35 foam's 0.5 1/s hold (workflow/results/polydisperse_low/
  // run_lognormal_035/summary.csv): the sources are 1.908e-7 + 7.949e-8 - 1.489e-9 - 3.5e-12 =
  // 2.688e-7 W, so the films' 2.941e-7 W are 1.094 of them, with redistribution at 0.417 of the
  // walls': both causes are named; the closure is (2.941e-7 - 7.949e-8 + 1.489e-9 + 3.5e-12) /
  // 1.908e-7 = 1.132.
  {
    const auto ws =
        budget_warnings(0.5, {1.908294e-7, 2.940612e-7, 7.948798e-8, -1.489276e-9, 3.545e-12});
    REQUIRE(ws.size() == 3);
    CHECK(has(ws, "1.54 times the"));
    CHECK(has(ws, "redistribution puts in 7.95e-08 W, 0.42 of the walls' power"));
    CHECK(has(ws, "1.09 times what the walls, redistribution (7.95e-08 W, 0.42 of the walls')"));
    CHECK(has(ws, "or this is the budget's residual that grows with redistribution's share"));
    CHECK(has(ws, "account for 1.132 of the walls'"));
  }
}
