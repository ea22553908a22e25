// Health figures (spec section 6): total area drift, minimum film thickness, contact count,
// maximum node speed, power put in by the walls and power dissipated in the films. In a steady
// state the last two balance: a check on the whole force loop.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/Analysis.h"
#include "engine/CsvObservable.h"
#include "engine/Geometry.h"
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"
#include "engine/WindowStats.h"
#include "observables/BudgetWarnings.h"

namespace dysmal {

// The budget's channels over one sampling interval (W), from the run's energy ledger.
// The first row, which has no interval before it, has 0 in every channel (not NaN: a missing
// value in a CSV means a bug to the readers, tests/readback.py).
struct Budget {
  bool valid = false;
  double in = 0, dissipated = 0, post_kinetic = 0, post_stored = 0, tension = 0, stored = 0;
  // What the named channels leave of the walls' power: in + post + tension - dissipated - stored.
  double residual() const {
    return in + post_kinetic + post_stored + tension - dissipated - stored;
  }
};

std::vector<std::string> budget_warnings(double label, const BudgetMeans& m) {
  std::vector<std::string> out;
  if (!(m.walls > 0)) return out;
  const double supplied = m.walls + m.post_step + m.tension - m.stored;  // the films' sources
  const double share = std::abs(m.post_step) / m.walls;
  if (m.films > 1.05 * m.walls) {
    const std::string head = fmt::format(
        "rate {:.4g} 1/s: the films dissipate {:.3g} W, {:.2f} times the {:.3g} W the walls put in",
        label, m.films, m.films / m.walls, m.walls);
    if (m.films <= 1.05 * supplied)
      out.push_back(head +
                    fmt::format("; redistribution ({:.3g} W) and the tension ({:.3g} W) put in the "
                                "rest, to 5 % (docs/model.md, 'The budget')",
                                m.post_step, m.tension));
    else if (share < 0.02)
      out.push_back(head +
                    fmt::format(" and {:.2f} times what the walls, redistribution and the tension "
                                "put in together: the contact law is making energy (docs/model.md, "
                                "'Energy growth'; elastic_law \"film\" conserves it)",
                                m.films / supplied));
    else
      out.push_back(
          head + fmt::format(" and {:.2f} times what the walls, redistribution ({:.3g} W, {:.2f} "
                             "of the walls') and the tension ({:.3g} W) put in together: either "
                             "the contact law is making energy (docs/model.md, 'Energy growth'), "
                             "or this is the budget's residual that grows with redistribution's "
                             "share (docs/model.md, 'The budget')",
                             m.films / supplied, m.post_step, share, m.tension));
  }
  const double named = m.films - m.post_step - m.tension + m.stored;
  if (std::abs(named / m.walls - 1) > 0.05)
    out.push_back(fmt::format(
        "rate {:.4g} 1/s: the power budget does not close: films {:.3g}, post-step {:.3g}, tension "
        "{:.3g}, stored {:.3g} W account for {:.3f} of the walls' {:.3g} W (spec 6 asks for 5 %; "
        "redistribution's share of the walls' power is {:.2f}; docs/model.md, 'Model version 2.1' "
        "and 'The budget')",
        label, m.films, -m.post_step, -m.tension, m.stored, named / m.walls, m.walls, share));
  // Spec 4b: redistribution's power must stay a small fraction of the walls'. Putting energy in
  // (the sign that no outline move should have on its own), it moves the foam by itself: in the
  // polydisperse plugs measured, it made most of the non-affine motion at the same stress.
  if (m.post_step > 0.05 * m.walls)
    out.push_back(fmt::format(
        "rate {:.4g} 1/s: redistribution puts in {:.3g} W, {:.2f} of the walls' power (more than "
        "5 %): it moves the foam by itself, and where the foam does not flow this window's "
        "non-affine measures (swirl) may be its motion, not the flow's (docs/model.md, 'The "
        "remesher at rest')",
        label, m.post_step, m.post_step / m.walls));
  return out;
}

class Health : public CsvObservable {
 public:
  Health(Params& p, const BuildContext&) : CsvObservable(p, "health") {}
  void start(const Simulation& sim, const std::string& dir, const std::string& hash) override {
    total_area0_ = 0;
    for (std::size_t b = 0; b < sim.state.bubble_count(); ++b) total_area0_ += bubble_area(sim.state, int(b));
    if (dir.empty()) return;
    // power_* (W) are means over the interval since the previous row, from the run's energy
    // ledger (spec 6): the walls' power, the films' dissipation, what the post-step modules put
    // in (kinetic and stored parts), the tension's non-conservative power, the rate of change of
    // the stored energy (kinetic + surface + gas + film), and the residual in + post + tension -
    // dissipated - stored (0 for a closed budget, up to the time-step error); 0 in the first row.
    // With break-up on (a "breakup" post-step module), two more columns: the bubbles and nodes
    // there are at the sample (the splits so far are the bubbles beyond the first row's).
    counts_ = false;
    for (const auto& m : sim.post_steps) counts_ |= m->type == "breakup";
    std::vector<std::string> columns{"step",
                                     "time",
                                     "area_drift",
                                     "min_film_bubble",
                                     "min_film_wall",
                                     "bubble_pairs",
                                     "wall_pairs",
                                     "max_speed",
                                     "power_in",
                                     "power_dissipated",
                                     "power_post_step",
                                     "power_post_kinetic",
                                     "power_tension",
                                     "power_stored",
                                     "power_residual",
                                     "stored_energy",
                                     "max_weight",
                                     "max_turning"};
    if (counts_) columns.insert(columns.end(), {"bubbles", "nodes"});
    open_csv(dir, hash, columns);
  }
  void sample(const Simulation& sim) override {
    const State& s = sim.state;
    double area = 0, vmax = 0;
    for (std::size_t b = 0; b < s.bubble_count(); ++b) area += bubble_area(s, int(b));
    for (std::size_t i = 0; i < s.node_count(); ++i) vmax = std::max(vmax, length(s.nodes.vx[i], s.nodes.vy[i]));
    double wmax = 0;
    for (double w : s.nodes.segment_weight) wmax = std::max(wmax, w);
    const double turn = largest_turning_angle(s);
    const double drift = area / total_area0_ - 1;
    const double stored = sim.stored_energy();
    Budget b;
    const double span = s.time - last_time_;
    if (have_last_ && span > 0) {
      b.valid = true;
      const EnergyLedger& e = s.ledger;
      b.in = (e.walls - last_.walls) / span;
      b.dissipated = (e.films - last_.films) / span;
      b.post_kinetic = (e.post_kinetic - last_.post_kinetic) / span;
      b.post_stored = (e.post_stored - last_.post_stored) / span;
      b.tension = (e.nonconservative - last_.nonconservative) / span;
      b.stored = (stored - last_stored_) / span;
    }
    last_ = s.ledger, last_stored_ = stored, last_time_ = s.time, have_last_ = true;
    const double film_bubble = sim.quantity_least("min_film_bubble");
    const double film_wall = sim.quantity_least("min_film_wall");
    const double bubble_pairs = sim.quantity_total("bubble_pairs");
    const double film = std::min(film_bubble, film_wall);
    if (csv_.is_open()) {
      std::vector<double> row{double(s.step),
                              s.time,
                              drift,
                              film_bubble,
                              film_wall,
                              bubble_pairs,
                              sim.quantity_total("wall_pairs"),
                              vmax,
                              b.in,
                              b.dissipated,
                              b.post_kinetic + b.post_stored,
                              b.post_kinetic,
                              b.tension,
                              b.stored,
                              b.residual(),
                              stored,
                              wmax,
                              turn};
      if (counts_) row.insert(row.end(), {double(s.bubble_count()), double(s.node_count())});
      csv_.row(row);
    }
    if (!sim.averaging) return;
    if (b.valid) {
      power_in_.add(b.in), power_out_.add(b.dissipated),
          power_post_.add(b.post_kinetic + b.post_stored);
      power_kinetic_.add(b.post_kinetic), power_tension_.add(b.tension),
          power_stored_.add(b.stored);
    }
    contacts_.add(bubble_pairs);
    worst_drift_ = std::max(worst_drift_, std::abs(drift));
    min_film_ = std::min(min_film_, film);
    max_speed_ = std::max(max_speed_, vmax);
    max_weight_ = std::max(max_weight_, wmax);
    max_turning_ = std::max(max_turning_, turn);
  }
  void begin_window() override {
    stats_.reset();
    worst_drift_ = 0, min_film_ = INFINITY, max_speed_ = 0, max_weight_ = 0, max_turning_ = 0;
  }
  // The budget over the window (spec 6): budget_closure is (films - post-step - tension + stored)
  // / walls, 1 for a closed budget.
  std::vector<std::pair<std::string, double>> window_results() const override {
    const double in = power_in_.mean();
    const double named =
        power_out_.mean() - power_post_.mean() - power_tension_.mean() + power_stored_.mean();
    return {{"power_in", in},
            {"power_dissipated", power_out_.mean()},
            {"power_post_step", power_post_.mean()},
            {"power_post_kinetic", power_kinetic_.mean()},
            {"power_tension", power_tension_.mean()},
            {"power_stored", power_stored_.mean()},
            {"budget_closure", named / in},
            {"area_drift_max", worst_drift_},
            {"min_film", min_film_},
            {"bubble_contacts", contacts_.mean()},
            {"max_speed", max_speed_},
            {"max_weight", max_weight_},
            {"max_turning", max_turning_}};
  }
  // Spec 6: the films' dissipation against what the walls and the other channels put in, and the
  // budget's closure, over the window (observables/BudgetWarnings.h). The window's label is the
  // shear driver's wall shear rate.
  void end_window(const Simulation&, double label) override {
    const BudgetMeans m{power_in_.mean(), power_out_.mean(), power_post_.mean(),
                        power_tension_.mean(), power_stored_.mean()};
    for (const std::string& w : budget_warnings(label, m)) spdlog::warn("{}", w);
  }
  json save() const override {
    return {{"stats", stats_.save()},
            {"area_drift_max", worst_drift_},
            {"min_film", std::isfinite(min_film_) ? min_film_ : 1.0},
            {"max_speed", max_speed_},
            {"max_weight", max_weight_},
            {"max_turning", max_turning_},
            {"total_area0", total_area0_},
            {"last",
             {{"walls", last_.walls},
              {"films", last_.films},
              {"nonconservative", last_.nonconservative},
              {"post_kinetic", last_.post_kinetic},
              {"post_stored", last_.post_stored},
              {"stored", last_stored_},
              {"time", last_time_},
              {"valid", have_last_}}}};
  }
  void restore(const json& j) override {
    stats_.restore(j.at("stats"));
    worst_drift_ = j.at("area_drift_max"), min_film_ = j.at("min_film");
    max_speed_ = j.at("max_speed"), max_weight_ = j.at("max_weight");
    max_turning_ = j.at("max_turning"), total_area0_ = j.at("total_area0");
    const json& l = j.at("last");
    last_.walls = l.at("walls"), last_.films = l.at("films");
    last_.nonconservative = l.at("nonconservative"), last_.post_kinetic = l.at("post_kinetic");
    last_.post_stored = l.at("post_stored"), last_stored_ = l.at("stored");
    last_time_ = l.at("time"), have_last_ = l.at("valid").get<bool>();
  }
  // Format 1: one list, which grew by appending (7 or 14 entries).
  void restore_format1(const json& j) override {
    power_in_.restore(j[0]), power_out_.restore(j[1]), contacts_.restore(j[2]);
    worst_drift_ = j[3], min_film_ = j[4], max_speed_ = j[5], total_area0_ = j[6];
    if (j.size() > 7) power_post_.restore(j[7]);
    if (j.size() > 13) {
      power_kinetic_.restore(j[8]), power_tension_.restore(j[9]), power_stored_.restore(j[10]);
      const json& l = j[11];
      last_.walls = l[0], last_.films = l[1], last_.nonconservative = l[2],
      last_.post_kinetic = l[3];
      last_.post_stored = l[4], last_stored_ = l[5], last_time_ = l[6];
      have_last_ = l[7].get<double>() != 0;
      max_weight_ = j[12], max_turning_ = j[13];
    }
  }

 private:
  double total_area0_ = 1;
  WindowStats stats_{"power_in",      "power_dissipated", "bubble_contacts", "power_post_step",
                     "power_kinetic", "power_tension",    "power_stored"};
  RunningStats &power_in_ = stats_["power_in"], &power_out_ = stats_["power_dissipated"],
               &contacts_ = stats_["bubble_contacts"], &power_post_ = stats_["power_post_step"],
               &power_kinetic_ = stats_["power_kinetic"], &power_tension_ = stats_["power_tension"],
               &power_stored_ = stats_["power_stored"];
  double worst_drift_ = 0, min_film_ = INFINITY, max_speed_ = 0, max_weight_ = 0, max_turning_ = 0;
  EnergyLedger last_;
  double last_stored_ = 0, last_time_ = 0;
  bool have_last_ = false;
  bool counts_ = false;  // bubbles and nodes columns (break-up on)
};

DYSMAL_REGISTER_OBSERVABLE(
    "health", Health, "area drift, minimum film, contacts, max speed, the power budget's channels")

}  // namespace dysmal
