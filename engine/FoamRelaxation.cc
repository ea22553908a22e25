// Foam relaxation: see FoamRelaxation.h.
#include "engine/FoamRelaxation.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "engine/Geometry.h"
#include "engine/Output.h"
#include "engine/Registry.h"

namespace dysmal {

FoamRelaxation read_relaxation(Params p, bool default_enabled) {
  FoamRelaxation r;
  r.enabled = p.flag("enabled", default_enabled);
  r.ramp = p.real("ramp", 0.06, Bound::positive());
  r.settle = p.real("settle", 0.05, Bound::positive());
  r.damping = p.real("damping", 3e3, Bound::positive());
  r.kinetic_fraction = p.real("kinetic_fraction", 1e-6, Bound::positive());
  p.finish();
  return r;
}

namespace {

// The relaxation's failure to settle: where the motion is (the bubble holding most of the
// kinetic energy, and how much the five largest hold, so that one rattling bubble is told from
// a foam-wide drift), with the state reached written beside the outputs to look at.
[[noreturn]] void throw_unsettled(Simulation& sim, const FoamRelaxation& r, double settled,
                                  double surface) {
  const State& s = sim.state;
  std::vector<std::pair<double, int>> per;
  double total = 0;
  for (std::size_t b = 0; b < s.bubble_count(); ++b) {
    double e = 0;
    for (int k = s.bubbles.first[b]; k < s.bubbles.first[b] + s.bubbles.count[b]; ++k)
      e += 0.5 * s.nodes.mass[k] * (s.nodes.vx[k] * s.nodes.vx[k] + s.nodes.vy[k] * s.nodes.vy[k]);
    per.emplace_back(e, int(b));
    total += e;
  }
  std::sort(per.rbegin(), per.rend());
  double top5 = 0;
  for (std::size_t k = 0; k < std::min<std::size_t>(5, per.size()); ++k) top5 += per[k].first;
  std::string where;
  if (!sim.output_dir.empty()) {
    write_state_file(s, sim.output_dir + "/unsettled_state.json");
    where = fmt::format("; the state reached is in {}/unsettled_state.json", sim.output_dir);
  }
  const int b = per.empty() ? 0 : per[0].second;
  throw std::runtime_error(fmt::format(
      "foam relaxation did not settle: kinetic energy {:.3g} J after {:g} s "
      "(threshold {:.3g} J); bubble {} (nominal radius {:.4g} mm, {} nodes) holds {:.0f} % "
      "of it and the five largest {:.0f} %{}; raise foam_relaxation.settle or damping",
      total, settled, r.kinetic_fraction * surface, b, 1e3 * s.bubbles.nominal_radius[b],
      s.bubbles.count[b], total > 0 ? 100 * per[0].first / total : 0.0,
      total > 0 ? 100 * top5 / total : 0.0, where));
}

// The worst bubble's distance from its nominal area after the relaxation, which must be under
// 0.1 %: more means the foam is too compressed for its box.
double check_areas(const State& s) {
  double worst = 0;
  int worst_bubble = 0;
  const double pi = std::acos(-1.0);
  for (std::size_t b = 0; b < s.bubble_count(); ++b) {
    const double dev =
        std::abs(bubble_area(s, int(b)) / (pi * std::pow(s.bubbles.nominal_radius[b], 2)) - 1);
    if (dev > worst) worst = dev, worst_bubble = int(b);
  }
  if (worst > 1e-3)
    throw std::runtime_error(
        fmt::format("after relaxation bubble {} is {:.3g} % from its nominal area "
                    "(limit 0.1 %): the foam is too compressed",
                    worst_bubble, 100 * worst));
  return worst;
}

}  // namespace

void relax_foam(Simulation& sim, const FoamRelaxation& r) {
  State& s = sim.state;
  json damping = {{"type", "node_damping"}, {"rate", r.damping}};
  Params dp(damping, "foam_relaxation", nullptr);
  sim.forces.push_back(make_force(dp, BuildContext{s, &sim.pool}));
  const std::vector<double> target = s.bubbles.gas_constant;
  std::vector<double> initial(target.size());
  for (std::size_t b = 0; b < s.bubble_count(); ++b)
    initial[b] = s.materials.p_out * bubble_area(s, int(b)) * s.box.depth;
  // The gas constants grow in small increments (every 10 steps): a coarse ramp steps the
  // pressure by kPa at once and throws the films about.
  const long long block = 10, settle_block = std::max<long long>(1, std::llround(1e-3 / sim.dt()));
  const int blocks = std::max(1, int(std::llround(r.ramp / (block * sim.dt()))));
  spdlog::info("relaxing the foam: gas constants ramp to nominal over {:g} s, then settle", r.ramp);
  sim.start(false, false);  // observables open when the shear starts
  const long long ramp_end = sim.state.step + blocks * block;
  sim.progress_remaining = [&sim, ramp_end] {
    return std::max<long long>(0, ramp_end - sim.state.step);
  };
  for (int k = 1; k <= blocks; ++k) {
    const double f = double(k) / blocks;
    for (std::size_t b = 0; b < target.size(); ++b)
      s.bubbles.gas_constant[b] = initial[b] + f * (target[b] - initial[b]);
    sim.run_steps(block, "relax");
    if (sim.stop_requested()) throw RelaxationStopped(sim.state.step);
  }
  double surface = 0;
  for (std::size_t b = 0; b < s.bubble_count(); ++b)
    surface += s.materials.surface_tension * s.box.depth * bubble_perimeter(s, int(b));
  double settled = 0;
  while (kinetic_energy(s) > r.kinetic_fraction * surface) {
    if (settled >= r.settle) throw_unsettled(sim, r, settled, surface);
    sim.run_steps(settle_block, "settle");
    if (sim.stop_requested()) throw RelaxationStopped(sim.state.step);
    settled += settle_block * sim.dt();
  }
  const double worst = check_areas(s);
  spdlog::info(
      "foam relaxed: kinetic energy {:.3g} J (< {:g} of the surface energy), worst area "
      "deviation {:.2e}, {} bubble contacts",
      kinetic_energy(s), r.kinetic_fraction, worst, sim.quantity_total("bubble_pairs"));
  sim.forces.pop_back();
  sim.progress_remaining = nullptr;
  for (auto& n : s.nodes.vx) n = 0;
  for (auto& n : s.nodes.vy) n = 0;
  s.time = 0;
  s.step = 0;
  // The budget too starts with the sweep, as it does from a relaxed state file (which keeps no
  // ledger): the relaxation's drag and films are not the sweep's channels.
  s.ledger = EnergyLedger{};
}

}  // namespace dysmal
