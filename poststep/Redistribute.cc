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
  struct Scratch {
    std::vector<double> len, move, nx, ny, nvx, nvy, nw;
    double added = 0;
  };

  // Redistributes one bubble; returns the kinetic energy it put in (the velocity interpolation).
  // What the moves do to the stored energies (surface, gas, films) the run loop measures
  // (Simulation::account_step), since only it knows every force.
  double bubble(State& s, int b, double fraction, Scratch& w) const {
    auto& n = s.nodes;
    const int first = s.bubbles.first[b], count = s.bubbles.count[b];
    w.len.resize(count), w.move.resize(count);
    w.nx.resize(count), w.ny.resize(count), w.nvx.resize(count), w.nvy.resize(count),
        w.nw.resize(count);
    double perimeter = 0;
    for (int k = 0; k < count; ++k) {
      const int i = first + k, j = k + 1 == count ? first : i + 1;
      w.len[k] = length(n.x[j] - n.x[i], n.y[j] - n.y[i]);
      perimeter += w.len[k];
    }
    // Offsets from equal spacing that keep the mean arc-length position: s_k - k P/N has mean d,
    // the target of node k is d + k P / N.
    const double spacing = perimeter / count;
    double arc = 0, mean = 0;
    for (int k = 0; k < count; ++k) {
      w.move[k] = arc - k * spacing;  // s_k - k P/N for now
      mean += w.move[k];
      arc += w.len[k];
    }
    mean /= count;
    for (int k = 0; k < count; ++k) {
      const int kp = k == 0 ? count - 1 : k - 1;
      const double d = fraction * (mean - w.move[k]);
      // At most a quarter of the segment the node moves into: a node next to a collapsed segment
      // stays free to move away from it (a limit by the shorter of its two segments trapped it).
      const double limit = std::min(max_step_, 0.25 * (d > 0 ? w.len[k] : w.len[kp]));
      w.move[k] = std::clamp(d, -limit, limit);
    }
    double added = 0;
    for (int k = 0; k < count; ++k) {
      const int kp = k == 0 ? count - 1 : k - 1, kn = k + 1 == count ? 0 : k + 1;
      const int i = first + k, ip = first + kp, in = first + kn;
      const double d = w.move[k];
      w.nw[k] = n.segment_weight[i];
      if (d == 0) {
        w.nx[k] = n.x[i], w.ny[k] = n.y[i], w.nvx[k] = n.vx[i], w.nvy[k] = n.vy[i];
        continue;
      }
      // The circle through the neighbours: tangent ~ a/|a| |b| + b/|b| |a|, curvature
      // 2 (a x b) / (|a| |b| |a + b|); the node moves by arc length d along it (second order).
      const double ax = n.x[i] - n.x[ip], ay = n.y[i] - n.y[ip], bx = n.x[in] - n.x[i],
                   by = n.y[in] - n.y[i];
      const double la = w.len[kp], lb = w.len[k];
      double tx = ax / la * lb + bx / lb * la, ty = ay / la * lb + by / lb * la;
      const double tl = length(tx, ty);
      tx /= tl, ty /= tl;
      const double kappa = 2 * (ax * by - ay * bx) / (la * lb * length(ax + bx, ay + by));
      w.nx[k] = n.x[i] + d * tx - 0.5 * d * d * kappa * ty;
      w.ny[k] = n.y[i] + d * ty + 0.5 * d * d * kappa * tx;
      // Velocity interpolated along the segment the node moves into.
      const int toward = d > 0 ? in : ip;
      const double f = std::abs(d) / (d > 0 ? lb : la);
      w.nvx[k] = n.vx[i] + f * (n.vx[toward] - n.vx[i]);
      w.nvy[k] = n.vy[i] + f * (n.vy[toward] - n.vy[i]);
      added += 0.5 * n.mass[i] *
               (w.nvx[k] * w.nvx[k] + w.nvy[k] * w.nvy[k] - n.vx[i] * n.vx[i] - n.vy[i] * n.vy[i]);
    }
    // Material hand-over (from the old weights): a node moving forward by d passes over d / l_k
    // of segment k, which now lies behind it in segment k - 1; backward, the reverse.
    for (int k = 0; k < count; ++k) {
      const double d = w.move[k];
      if (d == 0) continue;
      const int kp = k == 0 ? count - 1 : k - 1;
      if (d > 0) {
        const double amount = n.segment_weight[first + k] * d / w.len[k];
        w.nw[k] -= amount, w.nw[kp] += amount;
      } else {
        const double amount = n.segment_weight[first + kp] * -d / w.len[kp];
        w.nw[kp] -= amount, w.nw[k] += amount;
      }
    }
    for (int k = 0; k < count; ++k) {
      const int i = first + k;
      n.x[i] = w.nx[k], n.y[i] = w.ny[k], n.vx[i] = w.nvx[k], n.vy[i] = w.nvy[k];
      n.segment_weight[i] = w.nw[k];
    }
    return added;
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
