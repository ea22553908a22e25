// Layering (spec section 6, the seed's Fig. 3): histogram of bubble centroid y across the gap,
// accumulated over each window and written as one block of rows per wall shear rate; with
// series_every, also the histogram accumulated over each stretch of that many steps, averaging or
// not, as a time series (layering_series.csv: the layering map over time).
#include <fmt/format.h>

#include "engine/Geometry.h"
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"

namespace dysmal {

class Layering : public Observable {
 public:
  Layering(Params& p, const BuildContext& ctx) {
    files = {"layering.csv"};
    window_files = {"layering.csv"};
    every = p.integer("every", 100, Bound::at_least(1));
    bins_ = static_cast<int>(p.integer("bins", 60, Bound::at_least(2)));
    series_every_ = p.integer("series_every", 0, Bound::non_negative());
    if (series_every_ > 0) {
      if (series_every_ % every != 0)
        p.fail("series_every",
               fmt::format("{} steps is not a multiple of every ({} steps)", series_every_, every));
      files.push_back("layering_series.csv");
    }
    if (ctx.state.walls.size() != 2) p.fail("type", "layering needs the two walls");
    counts_.assign(bins_, 0.0);
    series_.assign(bins_, 0.0);
  }
  void start(const Simulation&, const std::string& dir, const std::string& hash) override {
    if (dir.empty()) return;
    csv_.open(dir + "/layering.csv", "layering", hash, {"wall_shear_rate", "y", "fraction"});
    if (series_every_ > 0)
      series_csv_.open(dir + "/layering_series.csv", "layering_series", hash,
                       {"step", "time", "y", "fraction"});
  }
  void sample(const Simulation& sim) override {
    const State& s = sim.state;
    if (!sim.averaging && series_every_ == 0) return;
    const double y0 = s.walls[0].y, h = s.walls[1].y - y0;
    for (std::size_t b = 0; b < s.bubble_count(); ++b) {
      const double cy = bubble_centroid(s, int(b)).y;
      const int k = std::clamp(int((cy - y0) / h * bins_), 0, bins_ - 1);
      if (sim.averaging) counts_[k] += 1;
      if (series_every_ > 0) series_[k] += 1;
    }
    // The stretch ends on a multiple of series_every (checkpoints fall on multiples of every).
    if (series_every_ > 0 && s.step % series_every_ == 0 && s.step > 0) {
      double total = 0;
      for (double c : series_) total += c;
      if (series_csv_.is_open() && total > 0)
        for (int k = 0; k < bins_; ++k)
          series_csv_.row({double(s.step), s.time, y0 + (k + 0.5) * h / bins_, series_[k] / total});
      std::fill(series_.begin(), series_.end(), 0.0);
    }
  }
  void begin_window() override { std::fill(counts_.begin(), counts_.end(), 0.0); }
  void finish(const Simulation&) override {
    csv_.close();
    series_csv_.close();
  }
  void end_window(const Simulation& sim, double label) override {
    if (!csv_.is_open()) return;
    double total = 0;
    for (double c : counts_) total += c;
    const double y0 = sim.state.walls[0].y, h = sim.state.walls[1].y - y0;
    for (int k = 0; k < bins_; ++k) csv_.row({label, y0 + (k + 0.5) * h / bins_, total > 0 ? counts_[k] / total : NAN});
    csv_.flush();
  }
  json save() const override { return {{"window", counts_}, {"series", series_}}; }
  void restore(const json& j) override {
    counts_ = j.at("window").get<std::vector<double>>();
    series_ = j.at("series").get<std::vector<double>>();
  }
  // Format 1: the window's counts alone where there was no series.
  void restore_format1(const json& j) override {
    if (j.is_object()) {
      counts_ = j.at("window").get<std::vector<double>>();
      series_ = j.at("series").get<std::vector<double>>();
    } else {
      counts_ = j.get<std::vector<double>>();
    }
  }

 private:
  int bins_;
  long long series_every_ = 0;
  std::vector<double> counts_, series_;
  CsvWriter csv_, series_csv_;
};

DYSMAL_REGISTER_OBSERVABLE("layering", Layering, "histogram of bubble centroid y per window")

}  // namespace dysmal
