// Analysis helpers: see Analysis.h.
#include "engine/Analysis.h"

#include "engine/State.h"

namespace dysmal {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  const std::size_t n = x.size();
  f.points = static_cast<int>(n);
  if (n < 2) return f;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= n, my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  if (sxx == 0) return f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  return f;
}

Nematic nematic_order(const std::vector<double>& angles) {
  Nematic r;
  if (angles.empty()) return r;
  double c = 0, s = 0;
  for (double a : angles) c += std::cos(2 * a), s += std::sin(2 * a);
  c /= angles.size(), s /= angles.size();
  r.order = std::hypot(c, s);
  r.angle = 0.5 * std::atan2(s, c);
  return r;
}

double mean_nominal_diameter(const State& s) {
  double sum = 0;
  for (double r : s.bubbles.nominal_radius) sum += r;
  return s.bubble_count() ? 2 * sum / double(s.bubble_count()) : NAN;
}

double wall_power_in(const State& s) {
  double p = 0;  // the walls push the foam with minus what they receive
  for (const auto& w : s.walls)
    p -=
        (w.elastic_fx + w.viscous_fx) * w.velocity_x + (w.elastic_fy + w.viscous_fy) * w.velocity_y;
  return p;
}

}  // namespace dysmal
