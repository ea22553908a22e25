// Wall slip: the x-velocity of the bubble layer next to each wall against the wall's own, time-
// averaged over a window. The layer is the bubbles whose centroid lies within `layer` of the wall
// (default: one mean nominal diameter <d>). Per wall: slip = u_layer - v_wall at the bottom,
// v_wall - u_layer at the top (both positive when the foam lags behind a wall that drags it);
// slip_fraction = (slip_bottom + slip_top) / (v_top - v_bottom), the share of the walls' speed
// difference that is not carried across the foam's bulk: 0 for a foam that follows the walls,
// 1 for a plug at rest against a moving wall. A layer whose centroids sit h above the wall moves,
// in a linear profile of rate g that reaches the wall's speed at the wall, at g h from it: that
// part of the "slip" is the layer's own height, which `layer_height_*` (the mean centroid distance
// from each wall) lets a reader take off (docs/shear.md, "Wall slip").
#include <array>
#include <cmath>

#include "engine/Analysis.h"
#include "engine/Geometry.h"
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"
#include "engine/WindowStats.h"

namespace dysmal {

// The wall layers' mean bubble x-velocities and mean centroid heights above / below their walls:
// {u_bottom, u_top, h_bottom, h_top}; NaN for a layer with no bubble.
std::array<double, 4> wall_layers(const State& s, double layer) {
  const double y0 = s.walls[0].y, y1 = s.walls[1].y;
  double su[2] = {0, 0}, sh[2] = {0, 0}, n[2] = {0, 0};
  for (std::size_t b = 0; b < s.bubble_count(); ++b) {
    const double cy = bubble_centroid(s, int(b)).y;
    const double below = cy - y0, above = y1 - cy;
    for (int w = 0; w < 2; ++w) {
      const double h = w == 0 ? below : above;
      if (h > layer) continue;
      su[w] += bubble_mean_velocity(s, int(b)).x, sh[w] += h, n[w] += 1;
    }
  }
  auto mean = [](double sum, double count) { return count > 0 ? sum / count : NAN; };
  return {mean(su[0], n[0]), mean(su[1], n[1]), mean(sh[0], n[0]), mean(sh[1], n[1])};
}

class WallSlip : public Observable {
 public:
  WallSlip(Params& p, const BuildContext& ctx) {
    files = {"wall_slip.csv"};
    every = p.integer("every", 100, Bound::at_least(1));
    layer_ = p.real("layer", 0.0, Bound::non_negative());  // 0: one mean nominal diameter
    if (ctx.state.walls.size() != 2) p.fail("type", "wall_slip needs the two walls");
  }
  void start(const Simulation& sim, const std::string& dir, const std::string& hash) override {
    if (dir.empty()) return;
    csv_.open(dir + "/wall_slip.csv", "wall_slip", hash,
              {"step", "time", "u_layer_bottom", "u_layer_top", "v_wall_bottom", "v_wall_top",
               "slip_bottom", "slip_top"});
    (void)sim;
  }
  void sample(const Simulation& sim) override {
    const State& s = sim.state;
    const double layer = layer_ > 0 ? layer_ : mean_nominal_diameter(s);
    const auto [ub, ut, hb, ht] = wall_layers(s, layer);
    const double vb = s.walls[0].velocity_x, vt = s.walls[1].velocity_x;
    const double slip_b = ub - vb, slip_t = vt - ut;
    if (csv_.is_open()) csv_.row({double(s.step), s.time, ub, ut, vb, vt, slip_b, slip_t});
    if (!sim.averaging) return;
    if (std::isfinite(slip_b)) bottom_.add(slip_b), height_b_.add(hb);
    if (std::isfinite(slip_t)) top_.add(slip_t), height_t_.add(ht);
    if (std::isfinite(slip_b) && std::isfinite(slip_t) && vt != vb)
      fraction_.add((slip_b + slip_t) / (vt - vb));
  }
  void finish(const Simulation&) override { csv_.close(); }
  void flush() override { csv_.flush(); }
  void begin_window() override { stats_.reset(); }
  std::vector<std::pair<std::string, double>> window_results() const override {
    return {{"slip_bottom", bottom_.mean()},
            {"slip_top", top_.mean()},
            {"slip_fraction", fraction_.mean()},
            {"layer_height_bottom", height_b_.mean()},
            {"layer_height_top", height_t_.mean()}};
  }
  // Keyed by name in every format.
  json save() const override { return stats_.save(); }
  void restore(const json& j) override { stats_.restore(j); }

 private:
  double layer_ = 0;
  WindowStats stats_{"bottom", "top", "fraction", "height_bottom", "height_top"};
  RunningStats &bottom_ = stats_["bottom"], &top_ = stats_["top"], &fraction_ = stats_["fraction"],
               &height_b_ = stats_["height_bottom"], &height_t_ = stats_["height_top"];
  CsvWriter csv_;
};

DYSMAL_REGISTER_OBSERVABLE(
    "wall_slip", WallSlip,
    "the bubble layer next to each wall against the wall's x-velocity: "
    "slip per wall and the share of the walls' speed difference (wall_slip.csv)")

}  // namespace dysmal
