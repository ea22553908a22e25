// Small analysis helpers shared by observables and tests: least-squares lines, nematic order,
// running mean and variance.
#pragma once

#include <cmath>
#include <vector>

#include "engine/Params.h"

namespace dysmal {

struct LineFit {
  double slope = NAN, intercept = NAN;
  int points = 0;
};
// Least-squares line through (x_i, y_i); NaN slope with fewer than two distinct x.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

struct Nematic {
  double order = 0;  // S = |<exp(2 i theta)>|
  double angle = 0;  // mean orientation (1/2) arg <exp(2 i theta)>
};
Nematic nematic_order(const std::vector<double>& angles);

class State;
// The mean nominal diameter <d> = 2 <R_b> of the scene's bubbles (spec section 6: the length
// of the dimensionless stress and capillary number).
double mean_nominal_diameter(const State& s);

// The power the walls put into the foam (W) at the last force evaluation: minus the force each
// wall received dotted with its velocity.
double wall_power_in(const State& s);

// Mean and standard deviation of a stream of samples (Welford), saveable.
class RunningStats {
 public:
  void add(double v) {
    ++n_;
    const double d = v - mean_;
    mean_ += d / n_;
    m2_ += d * (v - mean_);
  }
  long long count() const { return n_; }
  double mean() const { return n_ ? mean_ : NAN; }
  double stddev() const { return n_ > 1 ? std::sqrt(m2_ / (n_ - 1)) : NAN; }
  json save() const { return json::array({n_, mean_, m2_}); }
  // Throws (json::exception) on anything but a list of three numbers.
  void restore(const json& j) {
    n_ = j.at(0).get<long long>(), mean_ = j.at(1).get<double>(), m2_ = j.at(2).get<double>();
  }
  void reset() { n_ = 0, mean_ = 0, m2_ = 0; }

 private:
  long long n_ = 0;
  double mean_ = 0, m2_ = 0;
};

}  // namespace dysmal
