// Example observable (docs/adding-a-module.md): the foam's centre of mass and its velocity, as
// a time series (centre_of_mass.csv) and, per averaging window, the mean x velocity in
// summary.csv (a shear run's summary gets the column "mean_vx_cm").
#include "engine/CsvObservable.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"

namespace {

// CsvObservable (engine/CsvObservable.h) reads "every" and "file" (centre_of_mass.csv), names
// the file for the loader's checks, opens it when the run has an output directory and flushes
// it at the end.
class CentreOfMass : public dysmal::CsvObservable {
 public:
  CentreOfMass(dysmal::Params& p, const dysmal::BuildContext&)
      : CsvObservable(p, "centre_of_mass") {}
  void start(const dysmal::Simulation&, const std::string& dir, const std::string& hash) override {
    open_csv(dir, hash, {"step", "time", "x", "y", "vx", "vy"});
  }
  void sample(const dysmal::Simulation& sim) override {
    const auto& n = sim.state.nodes;
    double m = 0, x = 0, y = 0, vx = 0, vy = 0;
    for (std::size_t i = 0; i < n.size(); ++i) {
      m += n.mass[i];
      x += n.mass[i] * n.x[i], y += n.mass[i] * n.y[i];
      vx += n.mass[i] * n.vx[i], vy += n.mass[i] * n.vy[i];
    }
    last_vx_ = vx / m;
    if (sim.averaging) sum_vx_ += last_vx_, ++count_;  // inside a window (the shear driver)
    if (csv_.is_open())
      csv_.row({double(sim.state.step), sim.state.time, x / m, y / m, vx / m, vy / m});
  }
  void begin_window() override { sum_vx_ = 0, count_ = 0; }
  std::vector<std::pair<std::string, double>> window_results() const override {
    return {{"mean_vx_cm", count_ ? sum_vx_ / double(count_) : 0.0}};
  }
  // What a checkpoint inside a window must carry for the resumed run to give the same mean,
  // keyed by name (checkpoint format 2, engine/Lifecycle.h).
  dysmal::json save() const override { return {{"sum_vx", sum_vx_}, {"count", count_}}; }
  void restore(const dysmal::json& j) override {
    sum_vx_ = j.at("sum_vx").get<double>(), count_ = j.at("count").get<long long>();
  }
  // A checkpoint of format 1 held them as a list.
  void restore_format1(const dysmal::json& j) override {
    sum_vx_ = j.at(0).get<double>(), count_ = j.at(1).get<long long>();
  }
  double last_vx() const { return last_vx_; }

 private:
  double sum_vx_ = 0, last_vx_ = 0;
  long long count_ = 0;
};

}  // namespace

DYSMAL_REGISTER_OBSERVABLE("centre_of_mass", CentreOfMass,
                           "plugin example: centre of mass and its velocity; mean vx per window")
