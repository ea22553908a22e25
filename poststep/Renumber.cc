// Bubbles renumbered so that each thread's block is a band of the box's height: every
// `interval` steps the bubbles are ranked by the mean y of their nodes (the gap's direction),
// the lowest block-count of them go to the first thread's block, the next to the second's, and
// so on, each keeping its present order among its block's bubbles. That is done when a bubble
// lies more than a mean bubble radius beyond its block's band, and not for less, so that a row
// at a band's edge does not swap places at every interval. A generated foam is numbered
// row by row, so its blocks start as bands, and sheared flow mixes the numbers: after the top
// decade's 24 s, 88 of run IV's 240 bubbles sat in the other thread's half of the box
// (docs/performance.md, "Bubble order and the second thread").
//
// Only the bubbles that crossed a band's edge move, so the numbering keeps what locality it had
// (a tiled box, tile after tile; a full sort by height made a 15,360-bubble box 13 % slower on
// one thread). On one thread there is one band and nothing moves: the bits are those of a run
// without the module. On more threads the physics does not change and the bits do: the film
// loop adds a node's contacts in the order of the other bubbles' numbers. Bubble numbers in
// outputs (snapshots' "bubble") are those of the moment, so the pipeline refuses this module
// beside one that names bubbles by number.
#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "engine/Registry.h"
#include "engine/ThreadPool.h"

namespace dysmal {

class Renumber : public PostStep {
 public:
  Renumber(Params& p, const BuildContext& ctx) : threads_(ctx.pool ? ctx.pool->size() : 1) {
    every = p.integer("every", 1, Bound::at_least(1));
    interval_ = p.integer("interval", 100000, Bound::at_least(1));  // steps between renumberings
    if (interval_ % every != 0)  // apply() runs every `every` steps only
      p.fail("interval",
             fmt::format("{} is not a multiple of every ({}): the renumbering would never "
                         "fall on a step where the module runs",
                         interval_, every));
  }

  // A renumbering changes the rings' layout (State::topology), so the run loop measures the
  // stored energy around it (the sum's order changes in the last digits) instead of
  // extrapolating a smooth module's change.
  bool event_due(const State& s) const override { return threads_ > 1 && due(s); }

  void apply(State& s, double) override {
    if (threads_ <= 1 || !due(s)) return;
    const std::size_t nb = s.bubble_count();
    height_.resize(nb);
    for (std::size_t b = 0; b < nb; ++b) {
      const int first = s.bubbles.first[b], n = s.bubbles.count[b];
      double sum = 0;
      for (int k = first; k < first + n; ++k) sum += s.nodes.y[k];
      height_[b] = sum / n;
    }
    // rank_[r]: the bubble of height rank r (ties: the lower number first).
    rank_.resize(nb);
    std::iota(rank_.begin(), rank_.end(), 0);
    std::stable_sort(rank_.begin(), rank_.end(),
                     [&](int a, int b) { return height_[a] < height_[b]; });
    // band_[b]: the block that bubble b's rank falls in, as ThreadPool::block splits [0, nb);
    // edge_[t]: the height where band t begins (band 0 has none).
    band_.assign(nb, 0);
    edge_.assign(std::size_t(threads_) + 1, 0.0);
    double radius = 0;
    for (std::size_t b = 0; b < nb; ++b) radius += s.bubbles.nominal_radius[b] / double(nb);
    for (int t = 0; t < threads_; ++t) {
      const auto [r0, r1] = ThreadPool::block(nb, t, threads_);
      for (std::size_t r = r0; r < r1; ++r) band_[std::size_t(rank_[r])] = t;
      if (r0 < nb) edge_[std::size_t(t)] = height_[std::size_t(rank_[r0])];
    }
    // Renumber only when a bubble lies more than a mean radius beyond its block's band: a row of
    // bubbles at an edge would otherwise swap places at every interval.
    bool moved = false;
    for (int t = 0; t < threads_; ++t) {
      const auto [b0, b1] = ThreadPool::block(nb, t, threads_);
      for (std::size_t b = b0; b < b1; ++b) {
        const bool too_low = t > 0 && height_[b] < edge_[std::size_t(t)] - radius;
        const bool too_high = t + 1 < threads_ && height_[b] > edge_[std::size_t(t) + 1] + radius;
        moved |= too_low || too_high;
      }
    }
    if (!moved) return;
    order_.resize(nb);
    std::iota(order_.begin(), order_.end(), 0);
    std::stable_sort(order_.begin(), order_.end(),
                     [&](int a, int b) { return band_[std::size_t(a)] < band_[std::size_t(b)]; });
    s.reorder_bubbles(order_);
  }

 private:
  // Post-step modules run before the step counter moves on: this is the step that ends at a
  // multiple of the interval, as `every` counts.
  bool due(const State& s) const { return (s.step + 1) % interval_ == 0; }
  int threads_ = 1;
  long long interval_ = 100000;
  std::vector<double> height_, edge_;
  std::vector<int> rank_, band_, order_;
};

DYSMAL_REGISTER_POST_STEP(
    "renumber", Renumber,
    "bubbles renumbered every `interval` steps so that each thread's block is a band of the "
    "box's height (nothing moves on one thread)")

}  // namespace dysmal
