// Wall shear stress (spec section 6): tau = F_x(viscous, on wall) / (Lx dz) for each wall, their
// mean magnitude, and the elastic part for comparison; averaged over a window.
#include <cmath>

#include "engine/Analysis.h"
#include "engine/CsvObservable.h"
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"
#include "engine/WindowStats.h"

namespace dysmal {

class WallStress : public CsvObservable {
 public:
  WallStress(Params& p, const BuildContext& ctx) : CsvObservable(p, "wall_stress") {
    if (ctx.state.walls.size() != 2 || !ctx.state.box.periodic_x)
      p.fail("type", "wall_stress needs two walls and a periodic box (scene.box)");
  }
  void start(const Simulation& sim, const std::string& dir, const std::string& hash) override {
    rescale(sim.state);
    open_csv(dir, hash,
             {"step", "time", "stress_bottom", "stress_top", "stress_mean", "elastic_stress_bottom",
              "elastic_stress_top", "viscous_fx_bottom", "viscous_fx_top"});
  }
  void sample(const Simulation& sim) override {
    const State& s = sim.state;
    if (s.topology != scale_topology_) rescale(s);  // a break-up changed <d>
    const double area = s.box.length_x * s.box.depth;
    const auto& b = s.walls[0];
    const auto& t = s.walls[1];
    // The top wall moves +x in the shear protocol and the foam drags it towards -x: its stress
    // is -F_x/(Lx dz); the bottom wall's is +F_x/(Lx dz). Both positive in forward shear.
    const double tau_b = b.viscous_fx / area, tau_t = -t.viscous_fx / area;
    const double tau = 0.5 * (std::abs(tau_b) + std::abs(tau_t));
    const double el_b = b.elastic_fx / area, el_t = -t.elastic_fx / area;
    if (csv_.is_open()) csv_.row({double(s.step), s.time, tau_b, tau_t, tau, el_b, el_t, b.viscous_fx, t.viscous_fx});
    if (!sim.averaging) return;
    mean_.add(tau), bottom_.add(tau_b), top_.add(tau_t), elastic_.add(0.5 * (el_b + el_t));
  }
  void begin_window() override { stats_.reset(); }
  std::vector<std::pair<std::string, double>> window_results() const override {
    // stress_dimless: tau <d> / sigma (spec section 6).
    return {{"shear_stress", mean_.mean()},
            {"shear_stress_std", mean_.stddev()},
            {"stress_dimless", mean_.mean() * stress_scale_},
            {"stress_bottom", bottom_.mean()},
            {"stress_top", top_.mean()},
            {"elastic_stress", elastic_.mean()},
            {"stress_samples", double(mean_.count())}};
  }
  json save() const override { return stats_.save(); }
  void restore(const json& j) override { stats_.restore(j); }
  void restore_format1(const json& j) override { stats_.restore_positional(j); }

 private:
  WindowStats stats_{"mean", "bottom", "top", "elastic"};
  RunningStats &mean_ = stats_["mean"], &bottom_ = stats_["bottom"], &top_ = stats_["top"],
               &elastic_ = stats_["elastic"];
  // <d> / sigma, <d> the mean nominal diameter of the bubbles there are: with break-up on, those
  // at the window's last sample (the same in a straight and a resumed run).
  void rescale(const State& s) {
    stress_scale_ = mean_nominal_diameter(s) / s.materials.surface_tension;
    scale_topology_ = s.topology;
  }
  double stress_scale_ = NAN;
  std::uint64_t scale_topology_ = 0;
};

DYSMAL_REGISTER_OBSERVABLE("wall_stress", WallStress,
                           "wall shear stress F_x/(Lx dz) per wall (viscous; elastic alongside)")

}  // namespace dysmal
