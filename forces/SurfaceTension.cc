// Surface tension (spec Eq. 1 with 4b's material and 4c's bound): segment k pulls its nodes
// together with sigma*dz*g(s_k), s_k = (l_k / P) / dm_k the material stretch.
#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/Geometry.h"
#include "engine/Registry.h"
#include "engine/ThreadPool.h"
#include "forces/RingKernels.h"
#include "forces/RingSums.h"

namespace dysmal {

class SurfaceTension : public Force, public RingForce {
 public:
  // sigma comes from materials.surface_tension, which also sets the gas constants.
  // "law" (docs/model.md, "Model version 2.1"):
  //  "bounded" (spec 4c's candidate 1): g(s) = 1 + u / (1 + (u / a)^4)^(1/4), u = s - 1, a =
  //    1 - floor below 1 and cap - 1 above: slope 1 at s = 1 (g - s = O((s - 1)^5)), and the
  //    tension stays within (floor, cap) times sigma*dz whatever material a segment holds;
  //    (without redistribution it lets bunched nodes fold: a short segment keeps the floor of its
  //    tension, so its neighbours cannot pull its nodes apart);
  //  "bounded_material" (the default): g = (l_k / l_av) m(1 / (N dm_k)), m the same bounded
  //    function of the material factor alone:
  //    Eq. 1's geometric stretch kept whole (its stiffness against bunched nodes), the material
  //    factor bounded, so piled-up material lowers a segment's tension by at most the floor;
  //  "stretch": g(s) = s, version 2's form (Eq. 1's l_k/l_av in material terms), which goes
  //    slack where material piles up;
  //  "constant": sigma*dz on every segment (the gradient of sigma*dz*P), no tangential
  //    stiffness: a diagnostic, not the model. "equalize": false is the older name for it.
  SurfaceTension(Params& p, const BuildContext& ctx)
      : pool_(ctx.pool), sigma_(ctx.state.materials.surface_tension) {
    const bool equalize = p.flag("equalize", true);
    const std::string law = p.choice("law", equalize ? "bounded_material" : "constant",
                                     {"bounded", "bounded_material", "stretch", "constant"});
    if (!equalize && law != "constant")
      p.fail("equalize", "\"equalize\": false is the constant tension; it contradicts \"law\": \"" +
                             law + "\" (drop one of them)");
    law_.kind = law == "bounded"            ? TensionLaw::kBounded
                : law == "bounded_material" ? TensionLaw::kBoundedMaterial
                : law == "stretch"          ? TensionLaw::kStretch
                                            : TensionLaw::kConstant;
    if (law_.kind == TensionLaw::kBounded || law_.kind == TensionLaw::kBoundedMaterial) {
      // The default floor, 0.8, and the cap, 3, are spec 4c's; docs/model.md ("Model version
      // 2.1") gives the measurements that chose them.
      const double floor = p.real("floor", 0.8, Bound::above_below(0, 1));
      const double cap = p.real("cap", 3.0, Bound::at_least(1.0 + 1e-6));
      law_.below = 1 - floor, law_.above = cap - 1;
    }
  }

  void compute(State& s) override {
    RingForce* self = this;
    evaluate_rings(&self, 1, s, pool_, false);
  }

  void begin_rings(const State& s, int parts) override {
    tension_ = sigma_ * s.box.depth;
    scratch_.prepare(s, parts, 6);
    power_.assign(parts, PartSum{});
  }

  // The vectorised ring (forces/RingKernels.cc): d_k, l_k, the perimeter P in eight lanes,
  // F_k = tension * g(s_k) d_k / l_k, and the ring's non-conservative power, summed per part in
  // bubble order.
  void add_ring(State& s, int b, int part) override {
    const int first = s.bubbles.first[b], n = s.bubbles.count[b];
    double p = 0;
    ring_tension(n, s.nodes.x.data() + first, s.nodes.y.data() + first, s.nodes.vx.data() + first,
                 s.nodes.vy.data() + first, s.nodes.segment_weight.data() + first, tension_, law_,
                 s.nodes.fx.data() + first, s.nodes.fy.data() + first, scratch_.array(part, 0), &p);
    power_[part].sum += p;
  }

  void end_rings() override {
    double total = 0;
    for (const PartSum& p : power_) total += p.sum;  // in part order
    nonconservative_ = total;
  }

  // The surface energy sigma*dz*P of every bubble: what the budget stores (spec 6); the
  // tension's work beyond its change is nonconservative_power().
  double stored_energy(const State& s) const override {
    double e = 0;
    for (std::size_t b = 0; b < s.bubble_count(); ++b) e += bubble_perimeter(s, int(b));
    return sigma_ * s.box.depth * e;
  }

  // The "stretch" form's pseudo-energy sigma*dz*(P + sum l_k^2 / (l_av w_k)) / 2: equals
  // sigma*dz*P for equal segments, and its rate of change matches the force's power up to terms
  // of second order in the segment-length spread times the rate of change of l_av
  // (docs/model.md). The other forms report sigma*dz*P.
  double potential_energy(const State& s) const override {
    if (law_.kind != TensionLaw::kStretch) return stored_energy(s);
    double e = 0;
    for (std::size_t b = 0; b < s.bubble_count(); ++b) {
      const int first = s.bubbles.first[b], n = s.bubbles.count[b];
      double p = 0, sq = 0;
      for (int k = 0; k < n; ++k) {
        const int i = first + k, j = first + (k + 1) % n;
        const double l = length(s.nodes.x[j] - s.nodes.x[i], s.nodes.y[j] - s.nodes.y[i]);
        p += l;
        sq += l * l / s.nodes.segment_weight[i];
      }
      e += 0.5 * (p + sq * n / p);
    }
    return sigma_ * s.box.depth * e;
  }

  // Sum F.v + sigma dz dP/dt over every bubble at the last compute() (spec 6): the power the
  // tension puts into the foam beyond the change of the surface energy; 0 for "constant".
  double nonconservative_power() const override { return nonconservative_; }

  // Chain of springs of stiffness sigma*dz/l_av on node masses rho*d_e*l_av*dz: highest mode
  // omega = 2 sqrt(sigma / (rho d_e)) / l_av (the bounded form's slope is at most 1, and its
  // cap multiplies the stiffness of the stretched segments by at most cap).
  double max_frequency(const State& s) const override {
    double l_min = INFINITY;
    for (std::size_t b = 0; b < s.bubble_count(); ++b) {
      const double pi = std::acos(-1.0);
      l_min = std::min(l_min, 2 * pi * s.bubbles.nominal_radius[b] / s.bubbles.count[b]);
    }
    return 2 * std::sqrt(sigma_ / (s.materials.density * s.materials.mass_thickness)) / l_min;
  }

 private:
  ThreadPool* pool_;
  double sigma_;
  TensionLaw law_;
  double tension_ = 0;   // sigma*dz, for the pass under way
  RingScratch scratch_;  // per part: dx, dy, l, gx, gy of one ring
  // Each part's power on its own cache line: it is added to after every ring.
  struct alignas(64) PartSum {
    double sum = 0;
  };
  std::vector<PartSum> power_;
  double nonconservative_ = 0;
};

DYSMAL_REGISTER_FORCE("surface_tension", SurfaceTension,
                      "Eq. 1: tension sigma*dz*g(stretch) along every segment (spec 4c: bounded)")

}  // namespace dysmal
