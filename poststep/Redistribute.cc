// Outline redistribution (spec 4b): after each step, every node moves a little along its
// bubble's outline towards equal arc-length spacing. Along the outline means on the circle
// through the node and its two neighbours, never onto a chord; the material of the surface
// moves with the outline (segment weights are handed over), so Eq. 1 sees the same stretch;
// velocities are interpolated at the new place; the mean arc-length position is kept.
#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/Registry.h"
#include "engine/ThreadPool.h"
#include "poststep/RedistributeKernel.h"

namespace dysmal {

class Redistribute : public PostStep {
 public:
  Redistribute(Params& p, const BuildContext& ctx) : pool_(ctx.pool) {
    rate_ = p.real("rate", 1e4, Bound::positive());  // 1/s: fraction of the offset per second
    max_step_ = p.real("max_step", 1e-7, Bound::positive());  // m per application
    every = p.integer("every", 1, Bound::at_least(1));
    // Not in the spec (docs/model.md, "Slack segments"): the segment weights relax towards 1 at
    // this rate (1/s), so that material piled up by the films' drag cannot leave a segment
    // without tension. 0 (the default) is the spec's letter: material moves with the outline only.
    material_relaxation_ = p.real("material_relaxation", 0.0, Bound::non_negative());
    scratch_.resize(pool_ ? pool_->size() : 1);
  }

  void apply(State& s, double dt) override {
    const double fraction = std::min(0.5, rate_ * dt * double(every));
    const double relax = std::min(1.0, material_relaxation_ * dt * double(every));
    const int threads = pool_ ? pool_->size() : 1;
    auto work = [&](int t) {
      Scratch& w = scratch_[t];
      w.added = 0;
      const auto [b0, b1] = ThreadPool::block(s.bubble_count(), t, threads);
      for (std::size_t b = b0; b < b1; ++b) {
        w.added += bubble(s, int(b), fraction, w);
        if (relax > 0) relax_weights(s, int(b), relax);
      }
    };
    if (pool_ && threads > 1)
      pool_->run(work);
    else
      work(0);
    double added = 0;
    for (const Scratch& w : scratch_) added += w.added;
    power_ = added / (dt * double(every));
    ++s.version;
  }
  double power() const override { return power_; }

 private:
  // One per thread, each on its own cache lines: `added` is written after every bubble, and two
  // threads writing one line would pass it between their cores at every write.
  struct alignas(64) Scratch {
    std::vector<double> ring;  // 17 n + 10: the kernel's arrays
    double added = 0;
  };

  // Redistributes one bubble (poststep/RedistributeKernel.cc); returns the kinetic energy it put
  // in (the velocity interpolation). What the moves do to the stored energies (surface, gas,
  // films) the run loop measures (Simulation::account_step), since only it knows every force.
  double bubble(State& s, int b, double fraction, Scratch& w) const {
    auto& n = s.nodes;
    const int first = s.bubbles.first[b], count = s.bubbles.count[b];
    if (w.ring.size() < 17 * std::size_t(count) + 10) w.ring.resize(17 * std::size_t(count) + 10);
    const RedistributeRing r{count,
                             n.x.data() + first,
                             n.y.data() + first,
                             n.vx.data() + first,
                             n.vy.data() + first,
                             n.segment_weight.data() + first,
                             n.mass.data() + first,
                             fraction,
                             max_step_};
    return redistribute_ring(r, w.ring.data());
  }

  // w <- w + relax (1 - w), then rescaled to mean 1 exactly (material is conserved).
  static void relax_weights(State& s, int b, double relax) {
    const int first = s.bubbles.first[b], count = s.bubbles.count[b];
    double* w = s.nodes.segment_weight.data() + first;
    double sum = 0;
    for (int k = 0; k < count; ++k) w[k] += relax * (1 - w[k]), sum += w[k];
    const double scale = count / sum;
    for (int k = 0; k < count; ++k) w[k] *= scale;
  }

  ThreadPool* pool_;
  double rate_ = 1e4, max_step_ = 1e-7, material_relaxation_ = 0;
  mutable std::vector<Scratch> scratch_;
  double power_ = 0;
};

DYSMAL_REGISTER_POST_STEP(
    "redistribute", Redistribute,
    "outline redistribution (spec 4b): nodes drift along the outline to even spacing")

}  // namespace dysmal
