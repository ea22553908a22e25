// Deformation and nematic order (spec section 6): each bubble's second-moment ellipse gives
// a/b - 1 (averaged over bubbles) and the major-axis angle theta_b; S = |<exp(2 i theta_b)>|.
#include "engine/Analysis.h"
#include "engine/Geometry.h"
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"

namespace dysmal {

struct ShapeSummary {
  double deformation = 0;
  Nematic nematic;
};

ShapeSummary shape_summary(const State& s) {
  ShapeSummary r;
  std::vector<double> angles;
  for (std::size_t b = 0; b < s.bubble_count(); ++b) {
    const auto e = bubble_ellipse(s, int(b));
    r.deformation += e.semi_major / e.semi_minor - 1;
    angles.push_back(e.orientation);
  }
  r.deformation /= s.bubble_count();
  r.nematic = nematic_order(angles);
  return r;
}

class ShapeOrder : public Observable {
 public:
  ShapeOrder(Params& p, const BuildContext&) {
    every = p.integer("every", 100, Bound::at_least(1));
    file_ = p.text("file", "deformation.csv");
  }
  void start(const Simulation&, const std::string& dir, const std::string& hash) override {
    if (dir.empty()) return;
    csv_.open(dir + "/" + file_, "deformation", hash,
              {"step", "time", "deformation", "nematic_order", "mean_orientation"});
  }
  void sample(const Simulation& sim) override {
    const ShapeSummary r = shape_summary(sim.state);
    if (csv_.is_open())
      csv_.row({double(sim.state.step), sim.state.time, r.deformation, r.nematic.order, r.nematic.angle});
    if (!sim.averaging) return;
    deformation_.add(r.deformation), order_.add(r.nematic.order), angle_.add(r.nematic.angle);
  }
  void begin_window() override { deformation_.reset(), order_.reset(), angle_.reset(); }
  std::vector<std::pair<std::string, double>> window_results() const override {
    return {{"deformation", deformation_.mean()},
            {"nematic_order", order_.mean()},
            {"mean_orientation", angle_.mean()}};
  }
  json save() const override { return {deformation_.save(), order_.save(), angle_.save()}; }
  void restore(const json& j) override { deformation_.restore(j[0]), order_.restore(j[1]), angle_.restore(j[2]); }

 private:
  std::string file_;
  CsvWriter csv_;
  RunningStats deformation_, order_, angle_;
};

DYSMAL_REGISTER_OBSERVABLE("deformation", ShapeOrder,
                           "mean ellipse deformation a/b - 1, nematic order S and mean angle")

}  // namespace dysmal
