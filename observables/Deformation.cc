// Deformation and nematic order (spec section 6): each bubble's second-moment ellipse gives
// a/b - 1 (averaged over bubbles) and the major-axis angle theta_b; S = |<exp(2 i theta_b)>|.
#include <algorithm>
#include <cmath>

#include "engine/Analysis.h"
#include "engine/CsvObservable.h"
#include "engine/Geometry.h"
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"
#include "engine/WindowStats.h"

namespace dysmal {

struct ShapeSummary {
  double deformation = 0;
  Nematic nematic;
  double roughness = 0;
};

// Outline roughness (spec 6): the spread (standard deviation) of the turning angles at a
// bubble's nodes over their mean, 2 pi / N; 0 for a regular polygon.
double outline_roughness(const State& s, int b) {
  const int first = s.bubbles.first[b], n = s.bubbles.count[b];
  double sum = 0, sq = 0;
  for (int k = 0; k < n; ++k) {
    const int i = first + k, ip = s.prev_node(i), in = s.next_node(i);
    const double ax = s.nodes.x[i] - s.nodes.x[ip], ay = s.nodes.y[i] - s.nodes.y[ip];
    const double bx = s.nodes.x[in] - s.nodes.x[i], by = s.nodes.y[in] - s.nodes.y[i];
    const double turn = std::atan2(ax * by - ay * bx, ax * bx + ay * by);
    sum += turn, sq += turn * turn;
  }
  const double mean = sum / n, var = std::max(0.0, sq / n - mean * mean);
  return std::sqrt(var) / (2 * std::acos(-1.0) / n);
}

ShapeSummary shape_summary(const State& s) {
  ShapeSummary r;
  std::vector<double> angles;
  for (std::size_t b = 0; b < s.bubble_count(); ++b) {
    const auto e = bubble_ellipse(s, int(b));
    r.deformation += e.semi_major / e.semi_minor - 1;
    r.roughness += outline_roughness(s, int(b));
    angles.push_back(e.orientation);
  }
  r.deformation /= s.bubble_count();
  r.roughness /= s.bubble_count();
  r.nematic = nematic_order(angles);
  return r;
}

class Deformation : public CsvObservable {
 public:
  Deformation(Params& p, const BuildContext&) : CsvObservable(p, "deformation") {}
  void start(const Simulation&, const std::string& dir, const std::string& hash) override {
    open_csv(dir, hash,
             {"step", "time", "deformation", "nematic_order", "mean_orientation", "roughness"});
  }
  void sample(const Simulation& sim) override {
    const ShapeSummary r = shape_summary(sim.state);
    if (csv_.is_open())
      csv_.row({double(sim.state.step), sim.state.time, r.deformation, r.nematic.order,
                r.nematic.angle, r.roughness});
    if (!sim.averaging) return;
    deformation_.add(r.deformation), order_.add(r.nematic.order), angle_.add(r.nematic.angle);
    roughness_.add(r.roughness);
  }
  void begin_window() override { stats_.reset(); }
  std::vector<std::pair<std::string, double>> window_results() const override {
    return {{"deformation", deformation_.mean()},
            {"nematic_order", order_.mean()},
            {"mean_orientation", angle_.mean()},
            {"roughness", roughness_.mean()}};
  }
  json save() const override { return stats_.save(); }
  void restore(const json& j) override { stats_.restore(j); }
  // Format 1: a list; one without the roughness (written before it existed) leaves it reset.
  void restore_format1(const json& j) override { stats_.restore_positional(j); }

 private:
  WindowStats stats_{"deformation", "nematic_order", "mean_orientation", "roughness"};
  RunningStats &deformation_ = stats_["deformation"], &order_ = stats_["nematic_order"],
               &angle_ = stats_["mean_orientation"], &roughness_ = stats_["roughness"];
};

DYSMAL_REGISTER_OBSERVABLE(
    "deformation", Deformation,
    "mean ellipse deformation a/b - 1, nematic order S, mean angle, outline roughness")

}  // namespace dysmal
