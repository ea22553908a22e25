// Contact health figures: pairs in range, minimum film thickness and viscous power, for
// bubble-bubble and bubble-wall contacts (as the contact modules last found them).
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"

namespace dysmal {

class Contacts : public Observable {
 public:
  Contacts(Params& p, const BuildContext&) {
    every = p.integer("every", 100, Bound::at_least(1));
    file_ = p.text("file", "contacts.csv");
  }
  void start(const Simulation&, const std::string& dir, const std::string& hash) override {
    if (dir.empty()) return;
    csv_.open(dir + "/" + file_, "contacts", hash,
              {"step", "time", "bubble_pairs", "wall_pairs", "min_film_bubble", "min_film_wall",
               "power_dissipated_bubble", "power_dissipated_wall"});
  }
  void sample(const Simulation& sim) override {
    if (!csv_.is_open()) return;
    const auto& c = sim.state.contacts;
    csv_.row({double(sim.state.step), sim.state.time, double(c.bubble_pairs), double(c.wall_pairs),
              c.min_film_bubble, c.min_film_wall, c.dissipated_bubble, c.dissipated_wall});
  }

 private:
  std::string file_;
  CsvWriter csv_;
};

class WallStress : public Observable {
 public:
  WallStress(Params& p, const BuildContext& ctx) {
    every = p.integer("every", 100, Bound::at_least(1));
    file_ = p.text("file", "wall_stress.csv");
    if (ctx.state.walls.size() != 2 || !ctx.state.box.periodic_x)
      p.fail("type", "wall_stress needs two walls and a periodic box (scene.box)");
  }
  void start(const Simulation&, const std::string& dir, const std::string& hash) override {
    if (dir.empty()) return;
    csv_.open(dir + "/" + file_, "wall_stress", hash,
              {"step", "time", "stress_bottom", "stress_top", "stress_mean", "elastic_fx_bottom",
               "elastic_fx_top", "viscous_fx_bottom", "viscous_fx_top"});
  }
  void sample(const Simulation& sim) override {
    if (!csv_.is_open()) return;
    const State& s = sim.state;
    const double area = s.box.length_x * s.box.depth;
    const auto& b = s.walls[0];
    const auto& t = s.walls[1];
    // Spec section 6: tau = F_x(viscous, on wall) / (Lx dz). The top wall moves +x, so the
    // foam drags it towards -x: its stress is -F_x/(Lx dz); the bottom's is +F_x/(Lx dz).
    const double tau_b = b.viscous_fx / area, tau_t = -t.viscous_fx / area;
    csv_.row({double(s.step), s.time, tau_b, tau_t, 0.5 * (std::abs(tau_b) + std::abs(tau_t)),
              b.elastic_fx, t.elastic_fx, b.viscous_fx, t.viscous_fx});
  }

 private:
  std::string file_;
  CsvWriter csv_;
};

DYSMAL_REGISTER_OBSERVABLE("contacts", Contacts,
                           "contact count, minimum film thickness, viscous power")
DYSMAL_REGISTER_OBSERVABLE("wall_stress", WallStress,
                           "viscous and elastic wall forces; shear stress F_x/(Lx dz) per wall")

}  // namespace dysmal
