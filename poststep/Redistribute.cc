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
      // Four bubbles at a time (their serial sums overlap), then the rest one by one; each
      // bubble's energy is added, and its weights relaxed, in bubble order (the bubbles share
      // no data, so relaxing one after its neighbours' redistribution changes nothing).
      std::size_t b = b0;
      for (; b + kRingBatch <= b1; b += kRingBatch) {
        RedistributeRing r[kRingBatch];
        std::size_t stride = 0;
        for (int i = 0; i < kRingBatch; ++i) {
          r[i] = ring(s, int(b) + i, fraction);
          stride = std::max(stride, ring_scratch(r[i].n));
        }
        if (w.ring.size() < kRingBatch * stride) w.ring.resize(kRingBatch * stride);
        double added[kRingBatch];
        redistribute_rings(r, w.ring.data(), stride, added);
        for (int i = 0; i < kRingBatch; ++i) {
          w.added += added[i];
          if (relax > 0) relax_weights(s, int(b) + i, relax);
        }
      }
      for (; b < b1; ++b) {
        const RedistributeRing r = ring(s, int(b), fraction);
        if (w.ring.size() < ring_scratch(r.n)) w.ring.resize(ring_scratch(r.n));
        w.added += redistribute_ring(r, w.ring.data());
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
    std::vector<double> ring;  // ring_scratch(n) per ring of a batch: the kernel's arrays
    double added = 0;
  };

  // One bubble's ring for the kernel (poststep/RedistributeKernel.cc), which returns the kinetic
  // energy it put in (the velocity interpolation). What the moves do to the stored energies
  // (surface, gas, films) the run loop measures (Simulation::account_step), since only it knows
  // every force.
  RedistributeRing ring(State& s, int b, double fraction) const {
    auto& n = s.nodes;
    const int first = s.bubbles.first[b], count = s.bubbles.count[b];
    return RedistributeRing{count,
                            n.x.data() + first,
                            n.y.data() + first,
                            n.vx.data() + first,
                            n.vy.data() + first,
                            n.segment_weight.data() + first,
                            n.mass.data() + first,
                            fraction,
                            max_step_};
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
