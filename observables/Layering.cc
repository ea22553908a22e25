// Layering (spec section 6, the seed's Fig. 3): histogram of bubble centroid y across the gap,
// accumulated over each window and written as one block of rows per wall shear rate.
#include "engine/Geometry.h"
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"

namespace dysmal {

class Layering : public Observable {
 public:
  Layering(Params& p, const BuildContext& ctx) {
    files = {"layering.csv"};
    every = p.integer("every", 100, Bound::at_least(1));
    bins_ = static_cast<int>(p.integer("bins", 60, Bound::at_least(2)));
    if (ctx.state.walls.size() != 2) p.fail("type", "layering needs the two walls");
    counts_.assign(bins_, 0.0);
  }
  void start(const Simulation&, const std::string& dir, const std::string& hash) override {
    if (dir.empty()) return;
    csv_.open(dir + "/layering.csv", "layering", hash, {"wall_shear_rate", "y", "fraction"});
  }
  void sample(const Simulation& sim) override {
    if (!sim.averaging) return;
    const State& s = sim.state;
    const double y0 = s.walls[0].y, h = s.walls[1].y - y0;
    for (std::size_t b = 0; b < s.bubble_count(); ++b) {
      const double cy = bubble_centroid(s, int(b)).y;
      counts_[std::clamp(int((cy - y0) / h * bins_), 0, bins_ - 1)] += 1;
    }
  }
  void begin_window() override { std::fill(counts_.begin(), counts_.end(), 0.0); }
  void end_window(const Simulation& sim, double label) override {
    if (!csv_.is_open()) return;
    double total = 0;
    for (double c : counts_) total += c;
    const double y0 = sim.state.walls[0].y, h = sim.state.walls[1].y - y0;
    for (int k = 0; k < bins_; ++k) csv_.row({label, y0 + (k + 0.5) * h / bins_, total > 0 ? counts_[k] / total : NAN});
    csv_.flush();
  }
  json save() const override { return counts_; }
  void restore(const json& j) override { counts_ = j.get<std::vector<double>>(); }

 private:
  int bins_;
  std::vector<double> counts_;
  CsvWriter csv_;
};

DYSMAL_REGISTER_OBSERVABLE("layering", Layering, "histogram of bubble centroid y per window")

}  // namespace dysmal
