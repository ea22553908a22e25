// Outline redistribution (spec 4b): a bunched bubble relaxes to even spacing on its own outline,
// a regular polygon stays put, velocities are carried, material is handed over, and the
// pipeline's post-step stage runs it.
#include <doctest/doctest.h>

#include <random>

#include "engine/Geometry.h"
#include "engine/Registry.h"
#include "engine/Simd.h"
#include "poststep/RedistributeKernel.h"
#include "tests/Helpers.h"
#include "tests/ReferenceRedistribute.h"

using namespace dysmal;

namespace {
const double kR = 1e-3;
const int kN = 40;

// A circle of radius kR about the origin with nodes at uneven angles: bunched towards angle 0.
State bunched_circle(double bunching, Vec2 velocity = {0, 0}) {
  State s;
  std::vector<Vec2> ring, v;
  for (int k = 0; k < kN; ++k) {
    const double u = double(k) / kN;
    const double a = 2 * M_PI * (u + bunching * std::sin(2 * M_PI * u) / (2 * M_PI));
    ring.push_back({kR * std::cos(a), kR * std::sin(a)});
    v.push_back(velocity);
  }
  s.add_bubble(ring, v, kR, 1);
  s.materials.mass_current = false;
  s.update_masses();
  return s;
}
std::unique_ptr<PostStep> redistribute(const State& s, ThreadPool& pool,
                                       json extra = json::object()) {
  extra["type"] = "redistribute";
  Params p(extra, "post_step[0]", nullptr);
  return make_post_step(p, BuildContext{s, &pool});
}
double spacing_ratio(const State& s) {
  double lo = INFINITY, hi = 0;
  for (int k = 0; k < kN; ++k) {
    const int j = (k + 1) % kN;
    const double l = length(s.nodes.x[j] - s.nodes.x[k], s.nodes.y[j] - s.nodes.y[k]);
    lo = std::min(lo, l), hi = std::max(hi, l);
  }
  return hi / lo;
}
double regular_area() {
  return 0.5 * kN * kR * kR * std::sin(2 * M_PI / kN);
}
// Adds an uneven ring of n nodes (angles and radii jittered, random velocities) to s.
void add_uneven_ring(State& s, int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec2> ring, v;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * (k + 0.4 * u(rng)) / n, r = 1e-3 * (1 + 0.05 * u(rng));
    ring.push_back({0.01 + r * std::cos(a), 0.005 + r * std::sin(a)});
    v.push_back({u(rng), u(rng)});
  }
  s.add_bubble(ring, v, 1e-3, 1);
}
}  // namespace

TEST_CASE("redistribution: a regular polygon stays put") {
  State s = bunched_circle(0);
  const State before = s;
  ThreadPool pool(1);
  auto r = redistribute(s, pool);
  for (int n = 0; n < 1000; ++n) r->apply(s, 1e-6);
  double worst = 0;
  for (int i = 0; i < kN; ++i)
    worst = std::max({worst, std::abs(s.nodes.x[i] - before.nodes.x[i]),
                      std::abs(s.nodes.y[i] - before.nodes.y[i])});
  // Offsets of a regular polygon are round-off (1e-19 m): measured 0 after 1000 steps.
  CHECK(worst < 1e-15 * kR);
  CHECK(s.version == before.version + 1000);
}

TEST_CASE("redistribution: a bunched bubble relaxes to even spacing on its outline") {
  State s = bunched_circle(0.5);
  const double ratio0 = spacing_ratio(s);
  REQUIRE(ratio0 > 2.5);
  // Mean angular position of the nodes against equal spacing: kept by the targets.
  auto phase = [](const State& st) {
    double sum = 0;
    for (int k = 0; k < kN; ++k) {
      double d = std::atan2(st.nodes.y[k], st.nodes.x[k]) - 2 * M_PI * k / kN;
      sum += std::remainder(d, 2 * M_PI);
    }
    return sum / kN;
  };
  const double phase0 = phase(s);
  ThreadPool pool(2);
  auto r = redistribute(s, pool, {{"rate", 1e4}, {"max_step", 1e-6}});
  for (int n = 0; n < 3000; ++n) r->apply(s, 1e-6);
  const double ratio = spacing_ratio(s);
  double radius_err = 0;
  for (int i = 0; i < kN; ++i)
    radius_err = std::max(radius_err, std::abs(length(s.nodes.x[i], s.nodes.y[i]) - kR));
  const Vec2 c = bubble_centroid(s, 0);
  MESSAGE("spacing ratio ", ratio0, " -> ", ratio, "; largest radius error ", radius_err / kR,
          " R; centroid (", c.x / kR, ", ", c.y / kR,
          ") R; area / regular 40-gon - 1 = ", bubble_area(s, 0) / regular_area() - 1, "; phase ",
          phase0, " -> ", phase(s));
  // 3 ms at 1e4 1/s is 30 e-foldings: even to round-off in the spacing. Measured ratio
  // 1.000000, radius error 5e-11 R (the moves follow the circle to second order: the neglected
  // third-order term, d^3 kappa^2 with d <= 1 um, is 1e-15 m per move), the area of the regular
  // 40-gon to 6e-11, its centroid at the circle's centre within 4e-12 R, phase kept to 1e-16.
  // Bounds: 1.0001, 1e-6 R, 1e-6, 1e-6 R; the mean phase within 1e-3 rad (arc on the polygon, not
  // on the circle).
  CHECK(ratio < 1.0001);
  CHECK(radius_err < 1e-6 * kR);
  CHECK(std::abs(bubble_area(s, 0) / regular_area() - 1) < 1e-6);
  CHECK(length(c.x, c.y) < 1e-6 * kR);
  CHECK(std::abs(phase(s) - phase0) < 1e-3);
}

TEST_CASE("redistribution: material is handed over with the outline") {
  // The surface material between two nodes follows them: at the start node k sits at material
  // coordinate k/N. After the moves, a segment's weight / N is the material between its nodes,
  // read off the initial node positions (all on one circle: angle is the outline coordinate).
  State s = bunched_circle(0.5);
  std::vector<double> angle0(kN + 1);
  for (int k = 0; k < kN; ++k) angle0[k] = std::atan2(s.nodes.y[k], s.nodes.x[k]);
  for (int k = 1; k < kN; ++k)
    while (angle0[k] < angle0[k - 1]) angle0[k] += 2 * M_PI;
  angle0[kN] = angle0[0] + 2 * M_PI;
  auto material_at = [&](double a) {  // piecewise linear in angle between the initial nodes
    while (a < angle0[0]) a += 2 * M_PI;
    while (a >= angle0[kN]) a -= 2 * M_PI;
    int k = 0;
    while (angle0[k + 1] <= a) ++k;
    return (k + (a - angle0[k]) / (angle0[k + 1] - angle0[k])) / kN;
  };
  ThreadPool pool(1);
  auto r = redistribute(s, pool, {{"rate", 1e4}, {"max_step", 1e-6}});
  for (int n = 0; n < 300; ++n) r->apply(s, 1e-6);  // part way: weights far from 1
  double sum = 0, worst = 0, spread = 0;
  for (int k = 0; k < kN; ++k) {
    const int j = (k + 1) % kN;
    double m = material_at(std::atan2(s.nodes.y[j], s.nodes.x[j])) -
               material_at(std::atan2(s.nodes.y[k], s.nodes.x[k]));
    if (m < 0) m += 1;
    sum += s.nodes.segment_weight[k];
    worst = std::max(worst, std::abs(s.nodes.segment_weight[k] / kN - m) * kN);
    spread = std::max(spread, std::abs(s.nodes.segment_weight[k] - 1));
  }
  MESSAGE("weights sum to ", sum, "; largest weight - 1: ", spread,
          "; largest error against the material "
          "between the nodes: ",
          worst, " (in units of 1/N)");
  CHECK(sum == doctest::Approx(kN).epsilon(1e-13));  // hand-over conserves material exactly
  REQUIRE(spread > 0.3);
  // The hand-over takes the material as evenly spread within each segment (piecewise constant),
  // while the true material, mixed from segments of different density, is not: a first-order
  // smearing. Measured 0.033 / N after the weights have moved by up to 0.89; bound 0.06 / N.
  CHECK(worst < 0.06);
}

TEST_CASE(
    "redistribution: velocities are carried - uniform motion exactly - and momentum drift is "
    "bounded") {
  State s = bunched_circle(0.5, {0.3, -0.1});
  ThreadPool pool(1);
  auto r = redistribute(s, pool);
  for (int n = 0; n < 100; ++n) r->apply(s, 1e-6);
  for (int i = 0; i < kN; ++i) {
    CHECK(s.nodes.vx[i] == doctest::Approx(0.3).epsilon(1e-14));
    CHECK(s.nodes.vy[i] == doctest::Approx(-0.1).epsilon(1e-14));
  }
  // Random velocities: the interpolation changes sum m v by at most max_step / l of the
  // velocity differences per step. Measured per step: 5.6e-5 of sum m |v|; bound 2e-3.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  State t = bunched_circle(0.5);
  for (int i = 0; i < kN; ++i) t.nodes.vx[i] = u(rng), t.nodes.vy[i] = u(rng);
  double px = 0, py = 0, scale = 0;
  for (int i = 0; i < kN; ++i)
    px += t.nodes.mass[i] * t.nodes.vx[i], py += t.nodes.mass[i] * t.nodes.vy[i],
        scale += t.nodes.mass[i] * length(t.nodes.vx[i], t.nodes.vy[i]);
  r->apply(t, 1e-6);
  double qx = 0, qy = 0;
  for (int i = 0; i < kN; ++i)
    qx += t.nodes.mass[i] * t.nodes.vx[i], qy += t.nodes.mass[i] * t.nodes.vy[i];
  MESSAGE("momentum change in one step: ", length(qx - px, qy - py) / scale, " of sum m|v|");
  CHECK(length(qx - px, qy - py) < 2e-3 * scale);
}

TEST_CASE("redistribution runs as a post-step stage of a pipeline and is refused with a bad key") {
  json c = testing::single_bubble(40);
  c["post_step"] = {{{"type", "redistribute"}, {"rate", 5e3}, {"max_step", 2e-7}}};
  auto lp = testing::load(c);
  REQUIRE(lp.sim->post_steps.size() == 1);
  lp.sim->run_steps(100);
  CHECK(lp.sim->state.version == 100);
  c["post_step"][0]["rat"] = 1;
  CHECK(testing::load_error(c).find("post_step[0].rat") != std::string::npos);
  c["post_step"][0].erase("rat");
  c["post_step"][0]["type"] = "redistribution";
  CHECK(testing::load_error(c).find("did you mean \"redistribute\"") != std::string::npos);
}

TEST_CASE("redistribution: material_relaxation brings segment weights back to 1 and conserves material") {
  State s = bunched_circle(0);  // regular: no moves, only the relaxation acts
  for (int k = 0; k < kN; ++k) s.nodes.segment_weight[k] = 1 + 0.5 * std::sin(2 * M_PI * k / kN);
  ThreadPool pool(1);
  auto r = redistribute(s, pool, {{"material_relaxation", 100.0}});
  for (int n = 0; n < 10000; ++n) r->apply(s, 1e-6);  // 10 ms at 100 1/s: a factor e^-1
  double sum = 0, worst = 0;
  for (int k = 0; k < kN; ++k) {
    sum += s.nodes.segment_weight[k];
    const double expected = 1 + 0.5 * std::sin(2 * M_PI * k / kN) * std::exp(-1.0);
    worst = std::max(worst, std::abs(s.nodes.segment_weight[k] - expected));
  }
  CHECK(sum == doctest::Approx(kN).epsilon(1e-13));
  // (1 - 1e-4)^10000 against e^-1: 2e-5 relative in the decay; bound 1e-4 on the weights.
  CHECK(worst < 1e-4);
}

TEST_CASE("redistribution kernel: every instruction set gives the bits of the scalar loop") {
  // Uneven rings of 3 to 70 nodes (every remainder of the vector loops) with random weights and
  // velocities, moved by large and small fractions, some nodes held by the move limit: the
  // positions, velocities and weights must be the reference loop's bits
  // (tests/ReferenceRedistribute.h); the kinetic energy is summed in another order, so it
  // agrees to rounding (n eps of the sum of the terms' magnitudes).
  int variants = 0;
  // "reference": the readable build, one node at a time (engine/Simd.h).
  for (const char* isa : {"sse2", "avx2", "avx512", "reference"}) {
    if (!simd::select(isa)) continue;
    ++variants;
    CAPTURE(std::string(isa));
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    long long differ = 0, compared = 0;
    for (int n = 3; n <= 70; ++n)
      for (double fraction : {0.02, 0.5}) {
        State s;
        add_uneven_ring(s, n, rng);
        s.materials.mass_current = false;
        s.update_masses();
        double sum = 0;
        for (int k = 0; k < n; ++k)
          s.nodes.segment_weight[k] = 1 + 0.3 * u(rng), sum += s.nodes.segment_weight[k];
        for (int k = 0; k < n; ++k) s.nodes.segment_weight[k] *= n / sum;
        State ref = s;
        testing::ReferenceRedistribute reference;
        reference.max_step_ = 2e-5;
        testing::ReferenceRedistribute::Scratch rs;
        const double ref_added = reference.bubble(ref, 0, fraction, rs);
        std::vector<double> scratch(ring_scratch(n));
        const RedistributeRing r{n,
                                 s.nodes.x.data(),
                                 s.nodes.y.data(),
                                 s.nodes.vx.data(),
                                 s.nodes.vy.data(),
                                 s.nodes.segment_weight.data(),
                                 s.nodes.mass.data(),
                                 fraction,
                                 2e-5};
        const double added = redistribute_ring(r, scratch.data());
        double scale = 0;
        for (int k = 0; k < n; ++k) {
          for (auto [a, b] : {std::pair{s.nodes.x[k], ref.nodes.x[k]},
                              {s.nodes.y[k], ref.nodes.y[k]},
                              {s.nodes.vx[k], ref.nodes.vx[k]},
                              {s.nodes.vy[k], ref.nodes.vy[k]},
                              {s.nodes.segment_weight[k], ref.nodes.segment_weight[k]}}) {
            differ += !testing::same_bits(a, b);
            ++compared;
          }
          scale += 0.5 * s.nodes.mass[k] * 4;  // |v|^2 <= 2 before and after
        }
        CHECK(std::abs(added - ref_added) <= 100 * 2.3e-16 * scale);
      }
    CHECK(compared > 0);
    CHECK(differ == 0);
  }
  CHECK(variants >= 1);
  simd::select(std::getenv("DYSMAL_SIMD") ? std::getenv("DYSMAL_SIMD") : "avx512") ||
      simd::select("avx2") || simd::select("sse2");
}

TEST_CASE("redistribution kernel: a batch of four rings gives each ring's bits alone") {
  // Four rings of one node count (their serial sums interleaved) and four of different counts
  // (run one at a time): every position, velocity, weight and energy must be the bits that
  // redistribute_ring gives each ring on its own, in every instruction set.
  for (const char* isa : {"sse2", "avx2", "avx512", "reference"}) {
    if (!simd::select(isa)) continue;
    CAPTURE(std::string(isa));
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (const std::vector<int>& counts : std::vector<std::vector<int>>{
             {3, 3, 3, 3}, {17, 17, 17, 17}, {40, 40, 40, 40}, {40, 41, 40, 39}, {9, 70, 12, 33}})
      for (double fraction : {0.02, 0.5}) {
        State s;
        for (int n : counts) add_uneven_ring(s, n, rng);
        s.materials.mass_current = false;
        s.update_masses();
        for (double& w : s.nodes.segment_weight) w = 1 + 0.3 * u(rng);
        State alone = s;
        auto ring_of = [&](State& st, int b) {
          const int f = st.bubbles.first[b];
          return RedistributeRing{st.bubbles.count[b],
                                  st.nodes.x.data() + f,
                                  st.nodes.y.data() + f,
                                  st.nodes.vx.data() + f,
                                  st.nodes.vy.data() + f,
                                  st.nodes.segment_weight.data() + f,
                                  st.nodes.mass.data() + f,
                                  fraction,
                                  2e-5};
        };
        const std::size_t stride = ring_scratch(70);
        std::vector<double> scratch(kRingBatch * stride);
        RedistributeRing batch[kRingBatch];
        for (int i = 0; i < kRingBatch; ++i) batch[i] = ring_of(s, i);
        double added[kRingBatch];
        redistribute_rings(batch, scratch.data(), stride, added);
        long long differ = 0;
        for (int i = 0; i < kRingBatch; ++i) {
          const double one = redistribute_ring(ring_of(alone, i), scratch.data());
          differ += !testing::same_bits(one, added[i]);
        }
        for (std::size_t k = 0; k < s.node_count(); ++k)
          for (auto [a, b] : {std::pair{s.nodes.x[k], alone.nodes.x[k]},
                              {s.nodes.y[k], alone.nodes.y[k]},
                              {s.nodes.vx[k], alone.nodes.vx[k]},
                              {s.nodes.vy[k], alone.nodes.vy[k]},
                              {s.nodes.segment_weight[k], alone.nodes.segment_weight[k]}})
            differ += !testing::same_bits(a, b);
        CHECK(differ == 0);
      }
  }
  simd::select(std::getenv("DYSMAL_SIMD") ? std::getenv("DYSMAL_SIMD") : "avx512") ||
      simd::select("avx2") || simd::select("sse2");
}
