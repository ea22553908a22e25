// The swirl observable (docs/polydisperse.md): how far the bubbles' motion departs from
// the mean shear flow. Per sample: the rms non-affine speed, the rms vorticity of the non-affine
// field, its correlation length, and (every `lag` samples) the mean D^2_min over the lag; each
// averaged per window for the summary.
#include "observables/Swirl.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "engine/Analysis.h"
#include "engine/CsvObservable.h"
#include "engine/Geometry.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"
#include "engine/WindowStats.h"

namespace dysmal {

namespace {
using V2 = Eigen::Vector2d;
V2 as_eigen(Vec2 v) {
  return {v.x, v.y};
}
// x_j - x_i at the minimum image in x.
V2 separation(const Vec2& i, const Vec2& j, double period) {
  double dx = j.x - i.x;
  if (period > 0) dx -= period * std::nearbyint(dx / period);
  return {dx, j.y - i.y};
}
}  // namespace

BubblePoints bubble_points(const State& s) {
  BubblePoints p;
  p.period = s.box.periodic_x ? s.box.length_x : 0.0;
  p.x.resize(s.bubble_count()), p.v.resize(s.bubble_count());
  for (std::size_t b = 0; b < s.bubble_count(); ++b) {
    p.x[b] = bubble_centroid(s, int(b));
    p.v[b] = bubble_mean_velocity(s, int(b));
  }
  return p;
}

std::vector<Vec2> nonaffine_velocities(const BubblePoints& p, double y0, double y1, int bins) {
  std::vector<double> sum(bins, 0.0), sum_y(bins, 0.0), count(bins, 0.0);
  const double h = (y1 - y0) / bins;
  auto bin_of = [&](double y) { return std::clamp(int((y - y0) / h), 0, bins - 1); };
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const int k = bin_of(p.x[i].y);
    sum[k] += p.v[i].x, sum_y[k] += p.x[i].y, count[k] += 1;
  }
  // The profile's nodes: each filled bin's mean velocity at its points' mean height, so that a
  // flow linear in y is reproduced exactly (interpolated between nodes, extrapolated beyond).
  std::vector<double> ny, nu;
  for (int k = 0; k < bins; ++k)
    if (count[k] > 0) ny.push_back(sum_y[k] / count[k]), nu.push_back(sum[k] / count[k]);
  std::vector<Vec2> u(p.x.size());
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    double flow = nu.empty() ? 0.0 : nu[0];
    if (ny.size() >= 2) {
      const double y = p.x[i].y;
      std::size_t k = std::upper_bound(ny.begin(), ny.end(), y) - ny.begin();
      k = std::clamp<std::size_t>(k, 1, ny.size() - 1);  // the interval [k-1, k], or an end one
      const double w = (y - ny[k - 1]) / (ny[k] - ny[k - 1]);
      flow = nu[k - 1] + w * (nu[k] - nu[k - 1]);
    }
    u[i] = {p.v[i].x - flow, p.v[i].y};
  }
  return u;
}

std::vector<double> point_vorticity(const BubblePoints& p, const std::vector<Vec2>& u,
                                    double radius) {
  const std::size_t n = p.x.size();
  std::vector<double> w(n, NAN);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Matrix2d xx = Eigen::Matrix2d::Zero(), ux = Eigen::Matrix2d::Zero();
    int near = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const V2 d = separation(p.x[i], p.x[j], p.period);
      if (d.squaredNorm() > radius * radius) continue;
      const V2 du = as_eigen(u[j]) - as_eigen(u[i]);
      xx += d * d.transpose(), ux += du * d.transpose();
      ++near;
    }
    if (near < 3 || std::abs(xx.determinant()) <= 1e-12 * xx.squaredNorm()) continue;
    const Eigen::Matrix2d g = ux * xx.inverse();
    w[i] = g(1, 0) - g(0, 1);
  }
  return w;
}

double correlation_length(const BubblePoints& p, const std::vector<Vec2>& u, double dr,
                          double r_max) {
  const std::size_t n = p.x.size();
  double self = 0;
  for (const Vec2& v : u) self += v.x * v.x + v.y * v.y;
  self /= double(n);
  if (!(self > 0)) return 0;
  const int bins = std::max(1, int(std::ceil(r_max / dr)));
  std::vector<double> sum(bins, 0.0), count(bins, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double r = separation(p.x[i], p.x[j], p.period).norm();
      if (r >= r_max) continue;
      const int k = std::min(bins - 1, int(r / dr));
      sum[k] += u[i].x * u[j].x + u[i].y * u[j].y, count[k] += 1;
    }
  // C at r = 0 is 1; walk the bins outwards to the first below 1/e.
  double r_prev = 0, c_prev = 1;
  const double target = std::exp(-1.0);
  for (int k = 0; k < bins; ++k) {
    if (count[k] == 0) continue;
    const double r = (k + 0.5) * dr, c = sum[k] / count[k] / self;
    if (c < target) return r_prev + (c_prev - target) / (c_prev - c) * (r - r_prev);
    r_prev = r, c_prev = c;
  }
  return r_max;
}

std::vector<double> d2min(const std::vector<Vec2>& before, const std::vector<Vec2>& after,
                          double period, double radius) {
  const std::size_t n = before.size();
  std::vector<double> out(n, NAN);
  std::vector<std::pair<V2, V2>> pairs;
  for (std::size_t i = 0; i < n; ++i) {
    pairs.clear();
    Eigen::Matrix2d x = Eigen::Matrix2d::Zero(), y = Eigen::Matrix2d::Zero();
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const V2 d0 = separation(before[i], before[j], period);
      if (d0.squaredNorm() > radius * radius) continue;
      const V2 d1 = separation(after[i], after[j], period);
      x += d1 * d0.transpose(), y += d0 * d0.transpose();
      pairs.emplace_back(d0, d1);
    }
    if (pairs.size() < 3 || std::abs(y.determinant()) <= 1e-12 * y.squaredNorm()) continue;
    const Eigen::Matrix2d j = x * y.inverse();
    double sum = 0;
    for (const auto& [d0, d1] : pairs) sum += (d1 - j * d0).squaredNorm();
    out[i] = sum / double(pairs.size());
  }
  return out;
}

namespace {

double rms(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x * x, ++n;
  return n ? std::sqrt(s / n) : 0.0;
}

class Swirl : public CsvObservable {
 public:
  Swirl(Params& p, const BuildContext& ctx) : CsvObservable(p, "swirl", 1000) {
    if (ctx.state.walls.size() != 2)
      p.fail("type", "swirl needs the two walls (the mean flow is binned between them)");
    bins_ = static_cast<int>(p.integer("bins", 20, Bound::closed(2, 100000)));
    // In units of the mean nominal diameter <d>.
    radius_ = p.real("neighbour_radius", 2.0, Bound::positive());
    dr_ = p.real("correlation_bin", 0.25, Bound::positive());
    lag_ = p.integer("lag", 10, Bound::at_least(1));  // samples between D^2_min's two times
  }
  void start(const Simulation&, const std::string& dir, const std::string& hash) override {
    open_csv(
        dir, hash,
        {"step", "time", "nonaffine_speed", "nonaffine_vorticity", "correlation_length", "d2min"});
  }
  void sample(const Simulation& sim) override {
    const State& s = sim.state;
    const double d = mean_nominal_diameter(s);
    const BubblePoints p = bubble_points(s);
    const std::vector<Vec2> u = nonaffine_velocities(p, s.walls[0].y, s.walls[1].y, bins_);
    double speed = 0;
    for (const Vec2& v : u) speed += v.x * v.x + v.y * v.y;
    speed = std::sqrt(speed / double(u.size()));
    const double vorticity = rms(point_vorticity(p, u, radius_ * d));
    const double r_max =
        0.5 * std::min(p.period > 0 ? p.period : INFINITY, s.walls[1].y - s.walls[0].y);
    const double length = correlation_length(p, u, dr_ * d, r_max);
    // D^2_min between this sample and the one `lag` samples before, over the same bubbles.
    bool fresh = false;
    if (adopt_)
      ref_topology_ = s.topology, adopt_ = false;  // restored: the counter is the run's own
    if (ref_.size() != s.bubble_count() || ref_topology_ != s.topology) {
      ref_ = p.x, ref_topology_ = s.topology, since_ = 0;
    } else if (++since_ == lag_) {
      const std::vector<double> d2 = d2min(ref_, p.x, p.period, radius_ * d);
      double sum = 0;
      int n = 0;
      for (double v : d2)
        if (std::isfinite(v)) sum += v, ++n;
      last_d2_ = n ? sum / n / (d * d) : 0.0;
      fresh = true;
      ref_ = p.x, since_ = 0;
    }
    if (csv_.is_open()) csv_.row({double(s.step), s.time, speed, vorticity, length, last_d2_});
    if (!sim.averaging) return;
    speed_.add(speed), vorticity_.add(vorticity), length_.add(length / d);
    if (fresh) d2_.add(last_d2_);
  }
  void begin_window() override { stats_.reset(); }
  std::vector<std::pair<std::string, double>> window_results() const override {
    return {{"nonaffine_speed", speed_.mean()},
            {"nonaffine_vorticity", vorticity_.mean()},
            {"swirl_length", length_.mean()},  // correlation length over <d>
            {"d2min", d2_.mean()}};
  }
  json save() const override {
    json ref = json::array();
    for (const Vec2& x : ref_) ref.push_back({x.x, x.y});
    return {{"stats", stats_.save()}, {"reference", ref}, {"since", since_}, {"d2min", last_d2_}};
  }
  void restore(const json& j) override {
    stats_.restore(j.at("stats"));
    restore_reference(j.at("reference"), j.at("since"), j.at("d2min"));
  }
  void restore_format1(const json& j) override {
    stats_.restore_positional(j);
    restore_reference(j[4], j[5], j[6]);
  }

 private:
  int bins_ = 20;
  double radius_ = 2, dr_ = 0.25;
  long long lag_ = 10, since_ = 0;
  std::vector<Vec2> ref_;
  std::uint64_t ref_topology_ = 0;
  bool adopt_ = false;
  double last_d2_ = 0;
  WindowStats stats_{"nonaffine_speed", "nonaffine_vorticity", "swirl_length", "d2min"};
  RunningStats &speed_ = stats_["nonaffine_speed"], &vorticity_ = stats_["nonaffine_vorticity"],
               &length_ = stats_["swirl_length"], &d2_ = stats_["d2min"];
  void restore_reference(const json& ref, const json& since, const json& d2) {
    ref_.clear();
    for (const json& x : ref) ref_.push_back({x[0].get<double>(), x[1].get<double>()});
    since_ = since.get<long long>(), last_d2_ = d2.get<double>();
    // The topology counter is not the straight run's after a restore: the next sample adopts
    // it (a split since the checkpoint still shows as a changed bubble count).
    adopt_ = true;
  }
};

}  // namespace

DYSMAL_REGISTER_OBSERVABLE(
    "swirl", Swirl,
    "non-affine motion: rms speed, vorticity, correlation length and D2min (docs/polydisperse.md)")

}  // namespace dysmal
