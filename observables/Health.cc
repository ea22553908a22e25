// Health figures (spec section 6): total area drift, minimum film thickness, contact count,
// maximum node speed, power put in by the walls and power dissipated in the films. In a steady
// state the last two balance: a check on the whole force loop.
#include <spdlog/spdlog.h>

#include <cmath>

#include "engine/Analysis.h"
#include "engine/Geometry.h"
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"

namespace dysmal {

double wall_power_in(const State& s) {
  double p = 0;  // the walls push the foam with minus what they receive
  for (const auto& w : s.walls)
    p -= (w.elastic_fx + w.viscous_fx) * w.velocity_x + (w.elastic_fy + w.viscous_fy) * w.velocity_y;
  return p;
}

class Health : public Observable {
 public:
  Health(Params& p, const BuildContext&) {
    every = p.integer("every", 100, Bound::at_least(1));
    file_ = p.file_name("file", "health.csv");
    files = {file_};
  }
  void start(const Simulation& sim, const std::string& dir, const std::string& hash) override {
    total_area0_ = 0;
    for (std::size_t b = 0; b < sim.state.bubble_count(); ++b) total_area0_ += bubble_area(sim.state, int(b));
    if (dir.empty()) return;
    csv_.open(dir + "/" + file_, "health", hash,
              {"step", "time", "area_drift", "min_film_bubble", "min_film_wall", "bubble_pairs",
               "wall_pairs", "max_speed", "power_in", "power_dissipated", "power_post_step"});
  }
  void sample(const Simulation& sim) override {
    const State& s = sim.state;
    double area = 0, vmax = 0;
    for (std::size_t b = 0; b < s.bubble_count(); ++b) area += bubble_area(s, int(b));
    for (std::size_t i = 0; i < s.node_count(); ++i) vmax = std::max(vmax, length(s.nodes.vx[i], s.nodes.vy[i]));
    const double drift = area / total_area0_ - 1;
    const double in = wall_power_in(s), out = s.contacts.dissipated_bubble + s.contacts.dissipated_wall;
    double post = 0;  // what post-step modules (redistribution) put in
    for (const auto& m : sim.post_steps) post += m->power();
    const double film = std::min(s.contacts.min_film_bubble, s.contacts.min_film_wall);
    if (csv_.is_open())
      csv_.row({double(s.step), s.time, drift, s.contacts.min_film_bubble, s.contacts.min_film_wall,
                double(s.contacts.bubble_pairs), double(s.contacts.wall_pairs), vmax, in, out, post});
    if (!sim.averaging) return;
    power_in_.add(in), power_out_.add(out), contacts_.add(double(s.contacts.bubble_pairs));
    power_post_.add(post);
    worst_drift_ = std::max(worst_drift_, std::abs(drift));
    min_film_ = std::min(min_film_, film);
    max_speed_ = std::max(max_speed_, vmax);
  }
  void begin_window() override {
    power_in_.reset(), power_out_.reset(), contacts_.reset(), power_post_.reset();
    worst_drift_ = 0, min_film_ = INFINITY, max_speed_ = 0;
  }
  std::vector<std::pair<std::string, double>> window_results() const override {
    return {{"power_in", power_in_.mean()},      {"power_dissipated", power_out_.mean()},
            {"power_post_step", power_post_.mean()},
            {"area_drift_max", worst_drift_},    {"min_film", min_film_},
            {"bubble_contacts", contacts_.mean()}, {"max_speed", max_speed_}};
  }
  // Spec 6: films that dissipate more than the walls put in, over a steady window, are making
  // energy; the window's label is the shear driver's wall shear rate.
  void end_window(const Simulation&, double label) override {
    const double in = power_in_.mean(), out = power_out_.mean();
    if (in > 0 && out > 1.05 * in)
      spdlog::warn(
          "rate {:.4g} 1/s: the films dissipate {:.3g} W, {:.1f} times the {:.3g} W the walls put "
          "in: the "
          "contact law is making energy (docs/model.md, 'Energy growth'; elastic_law \"film\" "
          "conserves it)",
          label, out, out / in, in);
  }
  json save() const override {
    return {power_in_.save(), power_out_.save(), contacts_.save(), worst_drift_,
            std::isfinite(min_film_) ? min_film_ : 1.0, max_speed_, total_area0_, power_post_.save()};
  }
  void restore(const json& j) override {
    power_in_.restore(j[0]), power_out_.restore(j[1]), contacts_.restore(j[2]);
    worst_drift_ = j[3], min_film_ = j[4], max_speed_ = j[5], total_area0_ = j[6];
    if (j.size() > 7) power_post_.restore(j[7]);
  }

 private:
  std::string file_;
  CsvWriter csv_;
  double total_area0_ = 1;
  RunningStats power_in_, power_out_, contacts_, power_post_;
  double worst_drift_ = 0, min_film_ = INFINITY, max_speed_ = 0;
};

DYSMAL_REGISTER_OBSERVABLE("health", Health,
                           "area drift, minimum film, contacts, max speed, wall power in vs dissipated")

}  // namespace dysmal
