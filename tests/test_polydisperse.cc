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
    CHECK(area == doctest::Approx(0.93 * 0.047 * 0.01725).epsilon(1e-12));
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
  std::filesystem::create_directories(dir);
  const json c = {
      {"scene",
       {{"box", {{"periodic_x", true}, {"length_x", 9e-3}, {"walls", true}, {"height_y", 6e-3}}},
        {"foam",
         {{"count", 16},
          {"packing_fraction", 0.9},
          {"nodes", 20},
          {"sizes", "bidisperse"},
          {"radius_ratio", 1.4},
          {"nodes_by_size", true},
          {"seed", 5}}}}},
      {"forces",
       {{{"type", "surface_tension"}},
        {{"type", "ideal_gas_pressure"}},
        {{"type", "segment_contact"}},
        {{"type", "wall_contact"}}}},
      {"post_step", {{{"type", "redistribute"}, {"rate", 1e5}, {"max_step", 5e-6}}}},
      {"integrator", {{"type", "euler"}, {"variant", "semi_implicit"}, {"dt", 1e-6}}},
      {"protocol", {{"rates", {20.0}}, {"hold", 0.001}}},
      {"foam_relaxation", {{"ramp", 0.02}, {"settle", 0.15}}},
      {"observables", json::array()}};
  std::ofstream(dir + "/foam.json") << c.dump(1);
  REQUIRE(testing::run_command(std::string(DYSMAL_SHEAR_PATH) + " --config " + dir +
                               "/foam.json --out " + dir + "/relax --relax-only") == 0);
  State s;
  std::ifstream in(dir + "/relax/relaxed_state.json");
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
