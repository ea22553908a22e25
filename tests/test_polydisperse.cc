// The foam generator's size distributions (issue 22, docs/polydisperse.md): lognormal radii have
// the polydispersity asked for, bidisperse foams the ratio and fraction, every foam the packing
// fraction; node counts follow the perimeter; the seed's uniform foams are drawn as before; and a
// relaxed bidisperse foam with unequal node counts has even spacing on every outline.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "engine/FoamGenerator.h"
#include "engine/Geometry.h"
#include "engine/Output.h"
#include "tests/Helpers.h"

using namespace dysmal;

namespace {
json foam_pipeline(const json& foam) {
  return {{"scene",
           {{"box",
             {{"periodic_x", true}, {"length_x", 0.047}, {"walls", true}, {"height_y", 0.01725}}},
            {"foam", foam}}},
          {"forces", {{{"type", "surface_tension"}}}},
          {"integrator", {{"type", "euler"}, {"dt", 1e-6}}},
          {"run", {{"steps", 1}}},
          {"output", {{"dir", ""}}}};
}
double mean_of(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}
}  // namespace

TEST_CASE("lognormal radii have the polydispersity asked for, and a mean of 1 before scaling") {
  // 20000 radii: the standard error of a sample's std/mean is about p sqrt((1 + 2 p^2) / (2 N)),
  // 0.0012 at p = 0.2 and 0.0022 at 0.35 (the delta method; the lognormal's heavier tail adds a
  // little): 0.01 is about 5 of them. The mean's standard error is p / sqrt(N) < 0.0025.
  for (double p : {0.05, 0.2, 0.35}) {
    FoamSpec f;
    f.count = 20000, f.sizes = FoamSpec::Sizes::lognormal, f.polydispersity = p, f.seed = 7;
    const std::vector<double> r = foam_radii(f);
    MESSAGE("asked ", p, ": measured ", polydispersity(r), ", mean ", mean_of(r));
    CHECK(std::abs(polydispersity(r) - p) < 0.01);
    CHECK(std::abs(mean_of(r) - 1) < 0.01);
    // ln r is normal with variance ln(1 + p^2): its sample variance within 4 standard errors
    // (s2 sqrt(2 / N)).
    std::vector<double> l(r.size());
    std::transform(r.begin(), r.end(), l.begin(), [](double v) { return std::log(v); });
    const double m = mean_of(l), s2 = std::log1p(p * p);
    double var = 0;
    for (double v : l) var += (v - m) * (v - m);
    var /= double(l.size());
    CHECK(std::abs(var - s2) < 4 * s2 * std::sqrt(2.0 / double(l.size())));
  }
}

TEST_CASE("bidisperse foams have the ratio and the number fraction asked for") {
  FoamSpec f;
  f.count = 240, f.sizes = FoamSpec::Sizes::bidisperse, f.radius_ratio = 1.4,
  f.large_fraction = 0.3, f.seed = 2;
  const std::vector<double> r = foam_radii(f);
  const auto large = std::count(r.begin(), r.end(), 1.4),
             small = std::count(r.begin(), r.end(), 1.0);
  CHECK(large == 72);  // round(0.3 * 240)
  CHECK(small == 168);
  // Shuffled: the large ones are not all at the start.
  CHECK(std::count(r.begin(), r.begin() + 72, 1.4) < 72);
}

TEST_CASE("the seed's uniform foams are drawn as before the other distributions existed") {
  // The uniform radii are 1 + spread (2 u - 1), u from splitmix64 with the foam's seed, in bubble
  // order: the formula written out here, not the generator's own code path.
  FoamSpec f;
  f.count = 240, f.radius_spread = 0.05, f.seed = 1;
  const std::vector<double> r = foam_radii(f);
  std::uint64_t state = 1;
  for (int b = 0; b < 240; ++b) CHECK(r[b] == 1 + 0.05 * (2 * next_uniform(state) - 1));
}

TEST_CASE("every distribution reaches the packing fraction, and nodes follow the perimeter") {
  for (const json& foam :
       {json{
            {"sizes", "lognormal"}, {"polydispersity", 0.35}, {"nodes_by_size", true}, {"seed", 3}},
        json{{"sizes", "bidisperse"}, {"radius_ratio", 1.4}, {"nodes_by_size", true}},
        json{{"sizes", "uniform"}, {"radius_spread", 0.05}}}) {
    json f = foam;
    f["count"] = 240, f["packing_fraction"] = 0.93, f["nodes"] = 40;
    LoadedPipeline lp = testing::load(foam_pipeline(f));
    const State& s = lp.sim->state;
    REQUIRE(s.bubble_count() == 240);
    double area = 0, r_mean = 0;
    for (std::size_t b = 0; b < 240; ++b) {
      const double r = s.bubbles.nominal_radius[b];
      area += M_PI * r * r, r_mean += r;
    }
    r_mean /= 240;
    CHECK(std::abs(area - 0.93 * 0.047 * 0.01725) <= 1e-12 * area);
    // Node counts: round(40 R_b / <R>), at least 12, so each bubble's nominal segment 2 pi R_b /
    // n_b is 2 pi <R> / 40 to within the rounding of n_b (half a node in 40 R_b / <R>).
    const bool by_size = f.value("nodes_by_size", false);
    for (std::size_t b = 0; b < 240; ++b) {
      const double want = 40 * s.bubbles.nominal_radius[b] / r_mean;
      if (by_size)
        CHECK(std::abs(s.bubbles.count[b] - std::max(12.0, want)) <= 0.5 + 1e-9);
      else
        CHECK(s.bubbles.count[b] == 40);
    }
    CHECK_FALSE(first_overlapping_bubbles(s));
  }
}

TEST_CASE("a size key of another distribution is refused, naming it") {
  const std::string e = testing::load_error(foam_pipeline(
      {{"count", 20}, {"sizes", "lognormal"}, {"polydispersity", 0.2}, {"radius_spread", 0.1}}));
  CHECK(e.find("scene.foam.radius_spread") != std::string::npos);
  CHECK(testing::load_error(foam_pipeline({{"count", 20}, {"sizes", "lognormal"}}))
            .find("scene.foam.polydispersity") != std::string::npos);
}

TEST_CASE(
    "a relaxed bidisperse foam with node counts by size keeps even spacing on every outline") {
  // The film law and the redistribution work ring by ring; with unequal rings (17 to 24 nodes
  // here) each must still relax to even spacing at its own length. 16 bubbles, radius ratio 1.4,
  // relaxed by the shear driver with the study's redistribution; then on every bubble the longest
  // segment is within 10 % of its shortest (measured 1.00004), and the mean segment lengths of
  // the two sizes agree to 10 % (measured 3.5 %, the rounding of 16.7 and 23.3 nodes to 17 and
  // 23: 2 pi R / n differs by 1.4 * 17 / 23 - 1 = 3.5 %).
  const std::string dir = testing::fresh_dir("bidisperse");
  const std::string relaxed = testing::relax_foam(
      dir,
      {{"scene",
        {{"box", {{"periodic_x", true}, {"length_x", 9e-3}, {"walls", true}, {"height_y", 6e-3}}},
         {"foam",
          {{"count", 16},
           {"packing_fraction", 0.9},
           {"nodes", 20},
           {"sizes", "bidisperse"},
           {"radius_ratio", 1.4},
           {"nodes_by_size", true},
           {"seed", 5}}}}},
       {"forces", testing::foam_forces()},
       {"post_step", {{{"type", "redistribute"}, {"rate", 1e5}, {"max_step", 5e-6}}}},
       {"integrator", {{"type", "euler"}, {"variant", "semi_implicit"}, {"dt", 1e-6}}},
       {"protocol", {{"rates", {20.0}}, {"hold", 0.001}}},
       {"foam_relaxation", {{"ramp", 0.02}, {"settle", 0.15}}},
       {"observables", json::array()}});
  REQUIRE(!relaxed.empty());
  State s;
  std::ifstream in(relaxed);
  state_from_json(json::parse(in), s, "relaxed_state.json");
  int smallest = 1 << 30, largest = 0;
  double mean_len[2] = {0, 0}, n_of[2] = {0, 0}, worst = 0;
  const double r_small =
      *std::min_element(s.bubbles.nominal_radius.begin(), s.bubbles.nominal_radius.end());
  for (std::size_t b = 0; b < s.bubble_count(); ++b) {
    const int first = s.bubbles.first[b], n = s.bubbles.count[b];
    smallest = std::min(smallest, n), largest = std::max(largest, n);
    double lo = INFINITY, hi = 0;
    for (int k = 0; k < n; ++k) {
      const int i = first + k, j = first + (k + 1) % n;
      const double l = length(s.nodes.x[j] - s.nodes.x[i], s.nodes.y[j] - s.nodes.y[i]);
      lo = std::min(lo, l), hi = std::max(hi, l);
    }
    worst = std::max(worst, hi / lo);
    const int big = s.bubbles.nominal_radius[b] > 1.2 * r_small;
    mean_len[big] += bubble_perimeter(s, int(b)) / n, n_of[big] += 1;
  }
  const double ls = mean_len[0] / n_of[0], ll = mean_len[1] / n_of[1];
  MESSAGE("nodes ", smallest, " to ", largest, "; worst longest/shortest segment ", worst,
          "; mean segment, small bubbles ", ls, " m, large ", ll, " m");
  CHECK(largest > smallest);
  CHECK(worst < 1.1);
  CHECK(std::abs(ll / ls - 1) < 0.1);
  std::filesystem::remove_all(dir);
}

// ---- the swirl measures on constructed fields (observables/Swirl.h) ----
#include "observables/Swirl.h"

namespace {
// Points on a jittered square lattice of spacing a in [0, L) x [0, H), periodic in x.
BubblePoints lattice(int nx, int ny, double a, std::uint64_t seed = 9) {
  BubblePoints p;
  p.period = nx * a;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      p.x.push_back({(i + 0.5 + 0.3 * (next_uniform(seed) - 0.5)) * a,
                     (j + 0.5 + 0.3 * (next_uniform(seed) - 0.5)) * a});
  p.v.assign(p.x.size(), Vec2{});
  return p;
}
}  // namespace

TEST_CASE("swirl: a pure shear has no non-affine motion, vorticity or D2min") {
  const double a = 2e-3, rate = 50;
  BubblePoints p = lattice(24, 10, a);
  for (std::size_t i = 0; i < p.x.size(); ++i) p.v[i] = {rate * p.x[i].y, 0};
  const auto u = nonaffine_velocities(p, 0, 10 * a, 10);
  double worst = 0;
  for (const Vec2& v : u) worst = std::max(worst, std::hypot(v.x, v.y));
  // The profile is interpolated through each bin's mean velocity at its mean height, so a linear
  // profile is reproduced: zero to rounding of velocities of up to rate * 10 a = 1 m/s.
  CHECK(worst <= 1e-14 * rate * 10 * a);
  // The affine displacement of the same shear over a time t: D2min zero to rounding.
  std::vector<Vec2> after = p.x;
  for (Vec2& x : after) x.x += rate * 0.01 * x.y;  // a strain of 0.5
  double d2 = 0;
  for (double v : d2min(p.x, after, p.period, 2.5 * a))
    if (std::isfinite(v)) d2 = std::max(d2, v);
  // Rounding of separations of a few a: d2 ~ (1e-16 * 3 a)^2; 1e-28 a^2 leaves room.
  CHECK(d2 < 1e-28 * a * a);
  // The non-affine field's vorticity is rounding too (velocities of 1e-14 m/s over a).
  for (double w : point_vorticity(p, u, 2.5 * a))
    if (std::isfinite(w)) CHECK(std::abs(w) < 1e-10 * rate);
}

TEST_CASE("swirl: a rigid rotation has vorticity 2 Omega, and a Rankine vortex its circulation") {
  const double a = 1e-3, omega = 3.0;
  BubblePoints p = lattice(40, 40, a);
  p.period = 0;  // a vortex in open space: no image
  const Vec2 c{20 * a, 20 * a};
  std::vector<Vec2> rigid(p.x.size());
  for (std::size_t i = 0; i < p.x.size(); ++i)
    rigid[i] = {-omega * (p.x[i].y - c.y), omega * (p.x[i].x - c.x)};
  // A linear field: the least-squares gradient is exact, to rounding.
  for (double w : point_vorticity(p, rigid, 2.5 * a))
    CHECK(std::abs(w - 2 * omega) <= 1e-9 * 2 * omega);
  // Rankine vortex of core R0 = 5a: u_theta = Omega r inside, Omega R0^2 / r outside; its
  // circulation is 2 pi Omega R0^2, all of it vorticity in the core. Sum omega_i over the points
  // times the area per point (a^2), out to 12a: the gradient fit smears the core's edge over the
  // neighbour radius, which moves circulation but does not create it; measured 1.2e-4 off.
  const double r0 = 5 * a;
  std::vector<Vec2> rankine(p.x.size());
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double dx = p.x[i].x - c.x, dy = p.x[i].y - c.y, r = std::hypot(dx, dy);
    const double ut = r < r0 ? omega * r : omega * r0 * r0 / r;
    rankine[i] = {-ut * dy / r, ut * dx / r};
  }
  const auto w = point_vorticity(p, rankine, 2.5 * a);
  double circulation = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i)
    if (std::hypot(p.x[i].x - c.x, p.x[i].y - c.y) < 12 * a && std::isfinite(w[i]))
      circulation += w[i] * a * a;
  const double exact = 2 * M_PI * omega * r0 * r0;
  MESSAGE("Rankine vortex: circulation ", circulation, " against ", exact);
  CHECK(std::abs(circulation - exact) <= 0.01 * exact);
}

TEST_CASE("swirl: correlation length of a field of one scale, and D2min of a local rearrangement") {
  // u = (cos(2 pi y / lambda), 0) on a lattice: C(r) averages cos(2 pi dy / lambda) over
  // directions, which is J0(2 pi r / lambda); J0 = 1/e at 2 pi r / lambda = 1.6127, so the
  // length is 0.2567 lambda for an isotropic average. The 48 a tall domain has fewer pairs at
  // large vertical separations than that average, which lengthens it: measured 0.2723 (6 %);
  // the check allows 10 %.
  const double a = 1e-3, lambda = 12 * a;
  BubblePoints p = lattice(48, 48, a);
  std::vector<Vec2> u(p.x.size());
  for (std::size_t i = 0; i < p.x.size(); ++i) u[i] = {std::cos(2 * M_PI * p.x[i].y / lambda), 0};
  const double len = correlation_length(p, u, 0.25 * a, 20 * a);
  MESSAGE("correlation length ", len / lambda, " lambda (J0's 1/e point: 0.2567)");
  CHECK(std::abs(len / lambda - 0.2567) <= 0.1 * 0.2567);
  // D2min: one point moved by delta while the rest stay: its own D2min is about delta^2 (its
  // neighbours' best J is the identity; measured), and the points far from it stay at zero.
  std::vector<Vec2> after = p.x;
  const std::size_t moved = 24 * 48 + 24;
  const double delta = 0.2 * a;
  after[moved].x += delta;
  const auto d2 = d2min(p.x, after, p.period, 2.5 * a);
  MESSAGE("moved point: D2min ", d2[moved] / (delta * delta), " delta^2");
  CHECK(d2[moved] > 0.5 * delta * delta);
  CHECK(d2[moved] <= delta * delta * 1.0001);
  CHECK(d2[0] < 1e-20 * a * a);
}
