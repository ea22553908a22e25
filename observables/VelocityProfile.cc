// Velocity profile (spec section 6): bubble x-velocities (mean of their nodes) binned by
// centroid y between the walls, time-averaged over a window; the foam shear rate is the slope of
// a least-squares line through the bin means, leaving out `exclude_bins` at each wall.
#include <cmath>

#include "engine/Analysis.h"
#include "engine/Geometry.h"
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"

namespace dysmal {

class VelocityProfile : public Observable {
 public:
  VelocityProfile(Params& p, const BuildContext& ctx) {
    files = {"foam_shear_rate.csv", "velocity_profile.csv"};
    window_files = {"velocity_profile.csv"};
    every = p.integer("every", 100, Bound::at_least(1));
    bins_ = static_cast<int>(p.integer("bins", 20, Bound::at_least(2)));
    exclude_ = static_cast<int>(p.integer("exclude_bins", 1, Bound::non_negative()));
    if (2 * exclude_ + 2 > bins_) p.fail("exclude_bins", "leaves fewer than two bins to fit");
    if (ctx.state.walls.size() != 2) p.fail("type", "velocity_profile needs the two walls");
    sum_.assign(bins_, 0.0);
    count_.assign(bins_, 0.0);
  }
  void start(const Simulation& sim, const std::string& dir, const std::string& hash) override {
    rescale(sim.state);
    if (dir.empty()) return;
    series_.open(dir + "/foam_shear_rate.csv", "foam_shear_rate", hash, {"step", "time", "foam_shear_rate"});
    profiles_.open(dir + "/velocity_profile.csv", "velocity_profile", hash,
                   {"wall_shear_rate", "y", "vx_mean", "samples"});
  }
  // Per-bin mean x-velocity of this state's bubbles (NaN for empty bins).
  static void bin_velocities(const State& s, int bins, std::vector<double>& sum, std::vector<double>& count) {
    const double y0 = s.walls[0].y, h = s.walls[1].y - y0;
    for (std::size_t b = 0; b < s.bubble_count(); ++b) {
      const double cy = bubble_centroid(s, int(b)).y;
      const int k = std::clamp(int((cy - y0) / h * bins), 0, bins - 1);
      sum[k] += bubble_mean_velocity(s, int(b)).x;
      count[k] += 1;
    }
  }
  double fit(const State& s, const std::vector<double>& sum, const std::vector<double>& count) const {
    const double y0 = s.walls[0].y, h = s.walls[1].y - y0;
    std::vector<double> ys, vs;
    for (int k = exclude_; k < bins_ - exclude_; ++k)
      if (count[k] > 0) ys.push_back(y0 + (k + 0.5) * h / bins_), vs.push_back(sum[k] / count[k]);
    return fit_line(ys, vs).slope;
  }
  void sample(const Simulation& sim) override {
    if (sim.state.topology != scale_topology_) rescale(sim.state);  // a break-up changed <d>
    std::vector<double> sum(bins_, 0.0), count(bins_, 0.0);
    bin_velocities(sim.state, bins_, sum, count);
    const double instant = fit(sim.state, sum, count);
    if (series_.is_open()) series_.row({double(sim.state.step), sim.state.time, instant});
    if (!sim.averaging) return;
    if (std::isfinite(instant)) instant_.add(instant);
    for (int k = 0; k < bins_; ++k) sum_[k] += sum[k], count_[k] += count[k];
    last_rate_ = fit(sim.state, sum_, count_);
  }
  void finish(const Simulation&) override {
    series_.close();
    profiles_.close();
  }
  void begin_window() override {
    std::fill(sum_.begin(), sum_.end(), 0.0);
    std::fill(count_.begin(), count_.end(), 0.0);
    last_rate_ = NAN;
    instant_.reset();
  }
  std::vector<std::pair<std::string, double>> window_results() const override {
    // The spread: the standard deviation of the instantaneous profiles' slopes over the window.
    // capillary_number: Ca = mu gamma_foam <d> / sigma (spec section 6).
    return {{"foam_shear_rate", last_rate_},
            {"foam_shear_rate_std", instant_.stddev()},
            {"capillary_number", last_rate_ * rate_scale_}};
  }
  void end_window(const Simulation& sim, double label) override {
    if (!profiles_.is_open()) return;
    const double y0 = sim.state.walls[0].y, h = sim.state.walls[1].y - y0;
    for (int k = 0; k < bins_; ++k)
      profiles_.row({label, y0 + (k + 0.5) * h / bins_, count_[k] > 0 ? sum_[k] / count_[k] : NAN, count_[k]});
    profiles_.flush();
  }
  json save() const override {
    return {{"sum", sum_}, {"count", count_}, {"rate", last_rate_}, {"instant", instant_.save()}};
  }
  void restore(const json& j) override {
    sum_ = j["sum"].get<std::vector<double>>();
    count_ = j["count"].get<std::vector<double>>();
    last_rate_ = j["rate"].is_number() ? j["rate"].get<double>() : NAN;
    if (j.contains("instant")) instant_.restore(j["instant"]);
  }

 private:
  int bins_, exclude_;
  std::vector<double> sum_, count_;
  double last_rate_ = NAN;
  // mu <d> / sigma, <d> as in wall_stress (the bubbles at the window's last sample).
  void rescale(const State& s) {
    rate_scale_ = s.materials.viscosity * mean_nominal_diameter(s) / s.materials.surface_tension;
    scale_topology_ = s.topology;
  }
  double rate_scale_ = NAN;
  std::uint64_t scale_topology_ = 0;
  RunningStats instant_;  // slopes of the single samples, for the spread
  CsvWriter series_, profiles_;
};

DYSMAL_REGISTER_OBSERVABLE("velocity_profile", VelocityProfile,
                           "binned bubble x-velocity across the gap; foam shear rate by LSQ slope")

}  // namespace dysmal
