// Bubbles renumbered in the order of their height: every `interval` steps the bubbles are
// sorted by the slab (one mean bubble diameter high) that holds the mean y of their nodes (the
// gap's direction), keeping their order within a slab, so that the threads' blocks of
// bubbles and of nodes are slabs of the box again. A generated foam is numbered row by row,
// and sheared flow mixes the numbers: after the top decade's 24 s, 88 of run IV's 240 bubbles
// sat in the other thread's half of the box, and a 2-thread run of that state gained nothing
// from its second thread (docs/performance.md, "Bubble order and the second thread").
//
// The physics does not change; the bits do: the film loop adds a node's contacts in the
// order of the bubbles' numbers. Bubble numbers in outputs (snapshots' "bubble") are those of
// the moment, so the pipeline refuses this module beside one that names bubbles by number.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "engine/Registry.h"

namespace dysmal {

class Renumber : public PostStep {
 public:
  Renumber(Params& p, const BuildContext&) {
    every = p.integer("every", 1, Bound::at_least(1));
    interval_ = p.integer("interval", 100000, Bound::at_least(1));  // steps between sorts
    if (interval_ % every != 0)  // apply() runs every `every` steps only
      p.fail("interval",
             fmt::format("{} is not a multiple of every ({}): the renumbering would never "
                         "fall on a step where the module runs",
                         interval_, every));
  }

  // A renumbering changes the rings' layout (State::topology), so the run loop measures the
  // stored energy around it (the sum's order changes in the last digits) instead of
  // extrapolating a smooth module's change.
  bool event_due(const State& s) const override { return due(s); }

  void apply(State& s, double) override {
    if (!due(s)) return;
    const std::size_t nb = s.bubble_count();
    if (nb == 0) return;
    // The key is the slab of one mean bubble diameter that holds the bubble's node mean: a
    // row's bubbles share it, so their small motions up and down do not reorder them.
    double diameter = 0;
    for (std::size_t b = 0; b < nb; ++b) diameter += 2 * s.bubbles.nominal_radius[b];
    diameter /= double(nb);
    height_.resize(nb);
    for (std::size_t b = 0; b < nb; ++b) {
      const int first = s.bubbles.first[b], n = s.bubbles.count[b];
      double sum = 0;
      for (int k = first; k < first + n; ++k) sum += s.nodes.y[k];
      height_[b] = diameter > 0 ? std::floor(sum / n / diameter) : sum / n;
    }
    order_.resize(nb);
    std::iota(order_.begin(), order_.end(), 0);
    // Ties (one slab) keep the present order, so a sorted foam is left alone.
    std::stable_sort(order_.begin(), order_.end(),
                     [&](int a, int b) { return height_[a] < height_[b]; });
    for (std::size_t k = 0; k < nb; ++k)
      if (order_[k] != int(k)) {
        s.reorder_bubbles(order_);
        return;
      }
  }

 private:
  // Post-step modules run before the step counter moves on: this is the step that ends at a
  // multiple of the interval, as `every` counts.
  bool due(const State& s) const { return (s.step + 1) % interval_ == 0; }
  long long interval_ = 100000;
  std::vector<double> height_;
  std::vector<int> order_;
};

DYSMAL_REGISTER_POST_STEP(
    "renumber", Renumber,
    "bubbles renumbered by height every `interval` steps, so that threads own slabs of the box")

}  // namespace dysmal
