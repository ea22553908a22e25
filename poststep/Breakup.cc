// Bubble break-up (docs/breakup.md): the post-step module `breakup` splits a bubble
// whose outline stress (or elongation) passes a critical value into two, along its short axis.
#include "poststep/Breakup.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/Geometry.h"
#include "engine/Registry.h"

namespace dysmal {

namespace {

using V2 = Eigen::Vector2d;

struct Point {
  V2 x, v;              // position and velocity
  bool on_cut = false;  // a point where the outline meets the cut line
  // The surface material of the segment from this point to the next, in units of length (the
  // parent's segment k holds w_k P / N): what the daughters' segment weights are made from.
  double material = 0;
};

double ring_area(const std::vector<Point>& r) {
  double a = 0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const V2& p = r[k].x;
    const V2& q = r[(k + 1) % r.size()].x;
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

double ring_perimeter(const std::vector<Point>& r) {
  double p = 0;
  for (std::size_t k = 0; k < r.size(); ++k) p += (r[(k + 1) % r.size()].x - r[k].x).norm();
  return p;
}

// The part of ring r where side(x) >= 0 (side affine in x), with velocities interpolated at the
// crossings: Sutherland-Hodgman against one half-plane, which is exact for a ring that crosses
// the line twice.
std::vector<Point> clip(const std::vector<Point>& r, const V2& normal, double offset) {
  auto side = [&](const V2& x) { return normal.dot(x) - offset; };
  std::vector<Point> out;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const Point& p = r[k];
    const Point& q = r[(k + 1) % r.size()];
    const double sp = side(p.x), sq = side(q.x);
    if (sp >= 0) out.push_back(p);
    if ((sp >= 0) != (sq >= 0)) {
      const double t = sp / (sp - sq);
      // Segment p-q is cut at t: inside, the part before the cut keeps t of its material (and
      // the crossing starts the cut face, whose material close_half gives); outside, the
      // crossing starts the part after the cut, with 1 - t of it.
      const double after = sp >= 0 ? 0.0 : p.material * (1 - t);
      if (sp >= 0) out.back().material = p.material * t;
      out.push_back({p.x + t * (q.x - p.x), p.v + t * (q.v - p.v), true, after});
    }
  }
  return out;
}

// The clipped half of a ring, with the parent's nodes kept where they are (so its curved part
// has the parent's spacing and loses no area), the cut face divided at that spacing, and a
// parent node closer than half a spacing to a cut point dropped (no stub segment).
// A dropped node's segment joins the one before it, material and all. The cut face is new
// surface: each of its segments gets its own length of material (unstretched).
std::vector<Point> close_half(const std::vector<Point>& part, double spacing) {
  const std::size_t n = part.size();
  std::vector<Point> out;
  double before_first = 0;  // material of nodes dropped before the first one kept
  for (std::size_t k = 0; k < n; ++k) {
    const Point& p = part[k];
    const Point& prev = part[(k + n - 1) % n];
    const Point& next = part[(k + 1) % n];
    if (!p.on_cut && ((prev.on_cut && (p.x - prev.x).norm() < 0.5 * spacing) ||
                      (next.on_cut && (next.x - p.x).norm() < 0.5 * spacing))) {
      (out.empty() ? before_first : out.back().material) += p.material;
      continue;
    }
    out.push_back(p);
    if (p.on_cut && next.on_cut) {  // the cut face, from the exit point to the entry point
      const int pieces = std::max(1, int(std::lround((next.x - p.x).norm() / spacing)));
      const double piece = (next.x - p.x).norm() / pieces;
      out.back().material = piece;
      for (int i = 1; i < pieces; ++i) {
        const double t = double(i) / pieces;
        out.push_back({p.x + t * (next.x - p.x), p.v + t * (next.v - p.v), false, piece});
      }
    }
  }
  if (!out.empty()) out.back().material += before_first;
  return out;
}

// n points at even arc length along the closed ring r, starting at its first point; each new
// segment holds the material of the stretch of r it covers (r's material spread evenly along
// each of its segments).
std::vector<Point> resample(const std::vector<Point>& r, int n) {
  const double total = ring_perimeter(r);
  std::vector<Point> out;
  out.reserve(n);
  std::vector<double> material_at(n + 1, 0.0);  // the material from r's first point on
  double all_material = 0;
  for (const Point& p : r) all_material += p.material;
  material_at[n] = all_material;
  std::size_t k = 0;
  double walked = 0, passed = 0;  // arc length and material at the start of edge k
  for (int i = 0; i < n; ++i) {
    const double target = total * double(i) / double(n);
    double len = (r[(k + 1) % r.size()].x - r[k].x).norm();
    while (walked + len < target && k + 1 < r.size()) {
      walked += len;
      passed += r[k].material;
      ++k;
      len = (r[(k + 1) % r.size()].x - r[k].x).norm();
    }
    const Point& p = r[k];
    const Point& q = r[(k + 1) % r.size()];
    const double t = len > 0 ? std::clamp((target - walked) / len, 0.0, 1.0) : 0.0;
    material_at[i] = passed + t * p.material;
    out.push_back({p.x + t * (q.x - p.x), p.v + t * (q.v - p.v), false});
  }
  for (int i = 0; i < n; ++i) out[i].material = material_at[i + 1] - material_at[i];
  return out;
}

}  // namespace

double bubble_tension_stress(const State& s, int b) {
  const int first = s.bubbles.first[b], n = s.bubbles.count[b];
  Eigen::Matrix2d t = Eigen::Matrix2d::Zero();
  for (int k = 0; k < n; ++k) {
    const int i = first + k, j = first + (k + 1) % n;
    const V2 d(s.nodes.x[j] - s.nodes.x[i], s.nodes.y[j] - s.nodes.y[i]);
    const double l = d.norm();
    if (l > 0) t += d * d.transpose() / l;
  }
  t *= s.materials.surface_tension / bubble_area(s, b);
  return std::sqrt(0.25 * (t(0, 0) - t(1, 1)) * (t(0, 0) - t(1, 1)) + t(0, 1) * t(0, 1));
}

namespace {

// One daughter's nodes from its half of the outline: segment weights from the material each
// segment carries, mean 1 (spec 4b's w_k = N dm_k: a segment kept from the parent keeps its
// stretch, to one factor per daughter, and the cut face starts unstretched; floored at 1e-3 of
// the mean, for a segment clipped to nothing), and node masses of `per_length` over half of
// each node's two segments, added to the daughters' mass and momentum.
State::BubbleSpec daughter(const std::vector<Point>& r, const SplitOptions& o, double spacing,
                           double per_length, double& new_mass, V2& new_momentum) {
  const std::size_t m = r.size();
  State::BubbleSpec d;
  d.ring.resize(m), d.velocity.resize(m), d.mass.resize(m), d.weight.resize(m);
  double material = 0;
  for (const Point& p : r) material += std::max(p.material, 1e-3 * spacing);
  for (std::size_t k = 0; k < m; ++k)
    d.weight[k] =
        o.carry_material ? std::max(r[k].material, 1e-3 * spacing) * double(m) / material : 1.0;
  for (std::size_t k = 0; k < m; ++k) {
    const double before = (r[k].x - r[(k + m - 1) % m].x).norm(),
                 after = (r[(k + 1) % m].x - r[k].x).norm();
    d.mass[k] = per_length * 0.5 * (before + after);
    new_mass += d.mass[k];
    new_momentum += d.mass[k] * r[k].v;
  }
  return d;
}

}  // namespace

std::optional<std::pair<State::BubbleSpec, State::BubbleSpec>> split_bubble(const State& s, int b,
                                                                            const SplitOptions& o,
                                                                            std::string* why) {
  const int first = s.bubbles.first[b], n = s.bubbles.count[b];
  std::vector<Point> ring(n);
  double mass = 0;
  V2 momentum = V2::Zero();
  const double parent_perimeter = bubble_perimeter(s, b), parent_area = bubble_area(s, b);
  for (int k = 0; k < n; ++k) {
    const int i = first + k;
    ring[k] = {V2(s.nodes.x[i], s.nodes.y[i]), V2(s.nodes.vx[i], s.nodes.vy[i]), false,
               s.nodes.segment_weight[i] * parent_perimeter / n};
    mass += s.nodes.mass[i];
    momentum += s.nodes.mass[i] * ring[k].v;
  }
  const ShapeEllipse e = bubble_ellipse(s, b);
  const V2 axis(std::cos(e.orientation), std::sin(e.orientation));  // the major axis
  const V2 centre(e.centroid.x, e.centroid.y);
  int crossings = 0;
  for (int k = 0; k < n; ++k)
    crossings +=
        (axis.dot(ring[k].x - centre) >= 0) != (axis.dot(ring[(k + 1) % n].x - centre) >= 0);
  if (crossings != 2) {
    if (why)
      *why = fmt::format("its outline crosses the cut line {} times (a bent bubble)", crossings);
    return std::nullopt;
  }
  const double spacing = parent_perimeter / n;
  std::vector<Point> half[2];
  double half_area[2] = {0, 0};
  for (int h = 0; h < 2; ++h) {
    const V2 normal = h == 0 ? V2(axis) : V2(-axis);
    const std::vector<Point> part = clip(ring, normal, normal.dot(centre) + 0.5 * o.gap);
    if (part.size() < 3) {
      if (why) *why = "a half is empty (the gap is wider than the bubble)";
      return std::nullopt;
    }
    half[h] = close_half(part, spacing);
    const int want = o.fixed_nodes > 0 ? o.fixed_nodes : std::max(o.min_nodes, int(half[h].size()));
    if (int(half[h].size()) != want) half[h] = resample(half[h], want);
    half_area[h] = ring_area(half[h]);
  }
  const double area[2] = {half_area[0], half_area[1]};
  double length_sum = 0;
  for (const auto& h : half) length_sum += ring_perimeter(h);
  State::BubbleSpec spec[2];
  V2 new_momentum = V2::Zero();
  double new_mass = 0;
  // Mass per length: the parent's total over the daughters' outlines, or the model's.
  const double per_length = o.model_mass
                                ? s.materials.density * s.materials.mass_thickness * s.box.depth
                                : mass / length_sum;
  for (int h = 0; h < 2; ++h) {
    const double share = area[h] / (area[0] + area[1]);
    spec[h] = daughter(half[h], o, spacing, per_length, new_mass, new_momentum);
    spec[h].gas_constant = o.keep_pressure ? s.bubbles.gas_constant[b] * area[h] / parent_area
                                           : s.bubbles.gas_constant[b] * share;
    spec[h].nominal_radius = s.bubbles.nominal_radius[b] * std::sqrt(share);
  }
  const V2 shift = (momentum - new_momentum) / new_mass;
  for (int h = 0; h < 2; ++h)
    for (std::size_t k = 0; k < half[h].size(); ++k) {
      const V2 v = half[h][k].v + shift;
      spec[h].ring[k] = {half[h][k].x.x(), half[h][k].x.y()};
      spec[h].velocity[k] = {v.x(), v.y()};
    }
  return std::make_pair(std::move(spec[0]), std::move(spec[1]));
}

namespace {

// The module. Checked every `check_every` steps (the criterion costs a pass over every node);
// at most one split per bubble per check, the bubbles in id order.
class Breakup : public PostStep {
 public:
  Breakup(Params& p, const BuildContext& ctx) : initial_(ctx.state.bubble_count()) {
    // "capillary" (the default): tau_b R_b / sigma, the bubble's outline stress over its own
    // capillary pressure scale, a capillary number of the stress: a daughter, smaller, needs a
    // larger stress to break again (but it is a shape measure, and in the sheared dense foam
    // small daughters are as deformed as their parents: min_radius, not the criterion, ends a
    // cascade; docs/breakup.md). "stress": tau_b itself (Pa), the same threshold for every size.
    criterion_ = p.choice("criterion", "capillary", {"capillary", "stress", "aspect"});
    if (criterion_ == "capillary") {
      critical_ = p.real("critical_capillary", std::nullopt, Bound::positive());
    } else if (criterion_ == "stress") {
      // Pa: the outline stress bubble_tension_stress() above which a bubble splits.
      critical_ = p.real("critical_stress", std::nullopt, Bound::positive());
    } else {
      // a / b of the second-moment ellipse above which a bubble splits.
      critical_ = p.real("critical_aspect", std::nullopt, Bound::at_least(1.0 + 1e-9));
    }
    check_every_ = p.integer("check_every", 100, Bound::at_least(1));
    options_.gap = p.real("gap", 1e-5, Bound::positive());
    options_.min_nodes = int(p.integer("min_nodes", 12, Bound::closed(6, 10000)));
    // "reset" (default): the daughters' segment weights are 1, the surface material evened out
    // at the split; "carry": they carry the parent's (split_bubble). Neither is validated
    // (docs/breakup.md has the pilots that compared them).
    options_.carry_material = p.choice("material", "reset", {"reset", "carry"}) == "carry";
    // "pressure" (default): each daughter starts at the parent's pressure, the gap strip's share
    // of the gas lost (some 0.3 %); "amount": the gas amount is kept and the daughters start
    // that much above the parent's pressure (300 Pa against a Laplace pressure of 14 Pa), which
    // can push films through (docs/breakup.md measures both).
    options_.keep_pressure = p.choice("gas", "pressure", {"pressure", "amount"}) == "pressure";
    // "model" (default): the daughters' node masses are rho d_e l dz from their own segments
    // (spec 4), the cut faces bringing their films' mass; "conserve": the parent's total mass
    // shared by length, which thins the mass per length at every split and takes the films
    // past their stability limit after two generations (docs/breakup.md, "Mass per length").
    options_.model_mass = p.choice("mass", "model", {"model", "conserve"}) == "model";
    // m: no daughter smaller than this nominal radius (0: no limit).
    min_radius_ = p.real("min_radius", 0.0, Bound::non_negative());
    // s: a daughter is not tested until this long after its birth. A fresh daughter is a
    // half-bubble with a flat face and two corners, whose outline stress and elongation are
    // those of its cut shape, not of the flow: tested at once, it splits again, and its
    // daughters too (a cascade seen in the tiny sweep at 200 1/s: 12 bubbles became 22 within
    // 0.1 ms). The time to round off is the capillary time of the films, mu R / sigma ~ 0.1 ms
    // for the seed's foam, and the shape's own ringing, some ms (docs/breakup.md).
    cooldown_ = p.real("cooldown", 0.01, Bound::non_negative());
  }

  // A split is an event for the power budget (PostStep::event_due): the steps the criterion is
  // checked on.
  bool event_due(const State& s) const override { return (s.step + 1) % check_every_ == 0; }

  void apply(State& s, double) override {
    if ((s.step + 1) % check_every_ != 0) return;
    const std::size_t count = s.bubble_count();
    for (std::size_t b = 0; b < count; ++b) {
      if (s.bubbles.born[b] != BubbleArrays::kNotBorn && s.time - s.bubbles.born[b] < cooldown_)
        continue;
      const double measure = criterion_ == "aspect" ? aspect(s, int(b))
                             : criterion_ == "stress"
                                 ? bubble_tension_stress(s, int(b))
                                 : bubble_tension_stress(s, int(b)) * s.bubbles.nominal_radius[b] /
                                       s.materials.surface_tension;
      if (!(measure > critical_)) continue;
      if (s.bubbles.nominal_radius[b] / std::sqrt(2.0) < min_radius_) continue;
      std::string why;
      auto parts = split_bubble(s, int(b), options_, &why);
      if (!parts) {
        if (!warned_)
          spdlog::warn(
              "breakup: bubble {} passed the criterion at t = {:.6g} s but was not split: {}", b,
              s.time, why);
        warned_ = true;
        continue;
      }
      parts->first.born = parts->second.born = s.time;
      s.replace_bubble(int(b), {parts->first, parts->second});
      spdlog::info(
          "breakup: bubble {} split at t = {:.6g} s ({} {:.4g} > {:.4g}); new bubble {}, {} "
          "bubbles",
          b, s.time, criterion_, measure, critical_, s.bubble_count() - 1, s.bubble_count());
    }
  }

  // Splits so far: bubbles beyond the pipeline's own (there is no coalescence).
  std::size_t splits(const State& s) const { return s.bubble_count() - initial_; }

 private:
  static double aspect(const State& s, int b) {
    const ShapeEllipse e = bubble_ellipse(s, b);
    return e.semi_minor > 0 ? e.semi_major / e.semi_minor : INFINITY;
  }

  std::size_t initial_;
  std::string criterion_;
  double critical_ = 0, min_radius_ = 0, cooldown_ = 0.01;
  long long check_every_ = 100;
  SplitOptions options_;
  bool warned_ = false;
};

}  // namespace

DYSMAL_REGISTER_POST_STEP(
    "breakup", Breakup,
    "bubble break-up (docs/breakup.md): a bubble past a critical outline stress or "
    "elongation splits in two along its short axis")

}  // namespace dysmal
