// The per-instruction-set ring loops of tension and pressure (forces/RingKernels.cc) against
// the textbook loops and each other, and the film law's wall list (forces/WallContact.cc)
// against a fresh scan of every node.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include "ContactScenes.h"
#include "Helpers.h"
#include "engine/Simd.h"
#include "engine/ThreadPool.h"
#include "forces/RingKernels.h"

using namespace dysmal;
using testing::same_bits;

TEST_CASE("ring kernels: every instruction set gives the same bits, and the plain loops' forces") {
  // Random rings of 3 to 70 nodes (every remainder of the vector loops), random weights. The
  // reference is the textbook loop (in-order sums, node by node): it differs from the kernels'
  // eight-lane sums in rounding only. Each sum errs by at most (n - 1) eps = 7.8e-15 of itself
  // (positive terms, n <= 70), and dp = p_in - p_out magnifies the area's error by
  // p_in / dp = 51 here: 4e-13 of the pressure force; the bound is 1e-12 of the largest force
  // (measured: 8.6e-14).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const double tension = 0.03 * 2e-3, dz = 2e-3, p_out = 1e5;
  int variants = 0;
  std::vector<std::vector<double>> first_bits;
  // "reference" is the engine's own textbook loops (DYSMAL_SIMD=reference): held to the same
  // bounds against this test's loops, and not to the vector variants' bits.
  for (const char* isa : {"sse2", "avx2", "avx512", "reference"}) {
    if (!simd::select(isa)) continue;
    const bool vector = std::string(isa) != "reference";
    variants += vector;
    CAPTURE(std::string(isa));
    std::mt19937_64 ring_rng(9);  // the same rings for every instruction set
    std::vector<std::vector<double>> bits;
    double worst = 0;
    for (int n = 3; n <= 70; ++n) {
      std::vector<double> x(n), y(n), w(n), fx(n, 0.0), fy(n, 0.0), scratch(6 * n);
      std::uniform_real_distribution<double> v(-1, 1);
      for (int k = 0; k < n; ++k) {
        const double a = 2 * M_PI * (k + 0.3 * v(ring_rng)) / n, r = 1e-3 * (1 + 0.1 * v(ring_rng));
        x[k] = 0.01 + r * std::cos(a), y[k] = 0.002 + r * std::sin(a), w[k] = 1 + 0.2 * v(ring_rng);
      }
      const double gas = 1.02 * p_out * M_PI * 1e-6 * dz;
      std::vector<double> vx(n), vy(n);
      for (int k = 0; k < n; ++k) vx[k] = 0.3 * v(ring_rng), vy[k] = 0.3 * v(ring_rng);
      for (TensionLaw::Kind kind : {TensionLaw::kStretch, TensionLaw::kConstant,
                                    TensionLaw::kBounded, TensionLaw::kBoundedMaterial}) {
        TensionLaw law;
        law.kind = kind, law.below = 0.2, law.above = 2.0;
        std::fill(fx.begin(), fx.end(), 0.0), std::fill(fy.begin(), fy.end(), 0.0);
        double power = NAN;
        ring_tension(n, x.data(), y.data(), vx.data(), vy.data(), w.data(), tension, law, fx.data(),
                     fy.data(), scratch.data(), &power);
        ring_pressure(n, x.data(), y.data(), gas, dz, p_out, fx.data(), fy.data(), scratch.data());
        // The textbook loops.
        std::vector<double> rx(n, 0.0), ry(n, 0.0);
        double perimeter = 0, a2 = 0;
        for (int k = 0; k < n; ++k) {
          const int j = (k + 1) % n;
          perimeter += std::hypot(x[j] - x[k], y[j] - y[k]);
          a2 += (x[k] - x[0]) * (y[j] - y[0]) - (x[j] - x[0]) * (y[k] - y[0]);
        }
        const double dp = gas / (0.5 * a2 * dz) - p_out;
        double largest = 0, ref_power = 0, power_scale = 0;
        for (int k = 0; k < n; ++k) {
          const int j = (k + 1) % n;
          const double dx = x[j] - x[k], dy = y[j] - y[k], l = std::hypot(dx, dy);
          const double stretch = l * n / (perimeter * w[k]), u = stretch - 1,
                       a = u < 0 ? law.below : law.above;
          const double um = 1 / w[k] - 1, am = um < 0 ? law.below : law.above;
          const double g =
              kind == TensionLaw::kStretch    ? stretch
              : kind == TensionLaw::kConstant ? 1.0
              : kind == TensionLaw::kBounded
                  ? 1 + u / std::pow(1 + std::pow(u / a, 4), 0.25)
                  : l * n / perimeter * (1 + um / std::pow(1 + std::pow(um / am, 4), 0.25));
          const double s_k = tension * g / l;
          // The non-conservative power: (tension - T_k) dl_k/dt.
          ref_power += (tension - tension * g) * (dx * (vx[j] - vx[k]) + dy * (vy[j] - vy[k])) / l;
          power_scale += tension * std::abs(dx * (vx[j] - vx[k]) + dy * (vy[j] - vy[k])) / l;
          rx[k] += s_k * dx, ry[k] += s_k * dy, rx[j] -= s_k * dx, ry[j] -= s_k * dy;
          rx[k] += 0.5 * dp * dz * dy, ry[k] -= 0.5 * dp * dz * dx;
          rx[j] += 0.5 * dp * dz * dy, ry[j] -= 0.5 * dp * dz * dx;
        }
        for (int k = 0; k < n; ++k) largest = std::max({largest, std::abs(rx[k]), std::abs(ry[k])});
        // The power: a sum of n terms, each within a few eps of the reference's, so within
        // 1e-13 of the sum of the terms' magnitudes; the constant tension's is 0 exactly.
        if (kind == TensionLaw::kConstant) CHECK(power == 0.0);
        CHECK(std::abs(power - ref_power) <= 1e-13 * power_scale);
        bits.push_back({power});
        for (int k = 0; k < n; ++k)
          worst = std::max(
              {worst, std::abs(fx[k] - rx[k]) / largest, std::abs(fy[k] - ry[k]) / largest});
        bits.push_back(fx), bits.push_back(fy);
      }
    }
    CHECK(worst <= 1e-12);
    if (!vector) continue;
    if (first_bits.empty()) first_bits = bits;
    long long differ = 0;
    for (std::size_t r = 0; r < bits.size(); ++r)
      for (std::size_t k = 0; k < bits[r].size(); ++k)
        differ += !same_bits(bits[r][k], first_bits[r][k]);
    CHECK(differ == 0);
  }
  CHECK(variants >= 1);
  simd::select(std::getenv("DYSMAL_SIMD") ? std::getenv("DYSMAL_SIMD") : "avx512") ||
      simd::select("avx2") || simd::select("sse2");
}

TEST_CASE("wall films: the run's listed nodes give the forces of a fresh scan at every check") {
  // Bubbles near both walls, one leaving the bottom one, pressed by a body force and dragged by
  // the moving bottom wall: the run's own
  // wall_contact module keeps its list of nodes near the walls (reused or remade), a fresh
  // module lists every node at its first call. They must agree bit for bit (the same nodes in
  // the same order) at every thread count. (Checked: with the list never remade after the
  // first step, 32 of its 86 assertions fail.)
  for (int threads : {1, 2}) {
    CAPTURE(threads);
    json c = {{"scene",
               {{"box",
                 {{"periodic_x", true},
                  {"length_x", 8e-3},
                  {"walls", true},
                  {"height_y", 6e-3},
                  {"wall_velocity", {0.3, 0.0}}}},
                {"bubbles",
                 {{{"center", {1e-3, 0.82e-3}},
                   {"radius", 8e-4},
                   {"nodes", 32},
                   {"velocity", {0.0, -0.02}}},
                  {{"center", {3e-3, 0.83e-3}},
                   {"radius", 8e-4},
                   {"nodes", 32},
                   {"velocity", {0.0, 0.15}}},
                  {{"center", {5e-3, 0.82e-3}}, {"radius", 8e-4}, {"nodes", 32}, {"angle", 0.1}},
                  {{"center", {7e-3, 5.18e-3}},
                   {"radius", 8e-4},
                   {"nodes", 32},
                   {"velocity", {0.0, 0.02}}}}}}},
              {"forces",
               {{{"type", "surface_tension"}},
                {{"type", "ideal_gas_pressure"}},
                {{"type", "segment_contact"}},
                {{"type", "wall_contact"}},
                {{"type", "body_force"}, {"acceleration", {0.0, -300.0}}}}},
              {"integrator", {{"type", "euler"}, {"dt", 1e-6}}},
              {"run", {{"steps", 1}}},
              {"output", {{"dir", ""}}},
              {"threads", threads}};
    auto run = testing::load_started(c, "wall_contact");
    Simulation& sim = *run.lp.sim;
    State& s = sim.state;
    Force* module = run.module;
    const std::vector<double> y0 = s.nodes.y;
    long long contacts = 0, checks = 0;
    for (int block = 0; block < 40; ++block) {
      sim.run_steps(50);
      s.clear_forces();
      module->compute(s);
      const std::vector<double> fx = s.nodes.fx, fy = s.nodes.fy;
      const auto walls = s.walls;
      ThreadPool pool(threads);
      auto fresh = testing::make_module("wall_contact", s, pool);
      s.clear_forces();
      for (auto& w : s.walls) w.elastic_fx = w.elastic_fy = w.viscous_fx = w.viscous_fy = 0;
      fresh->compute(s);
      long long differ = 0;
      for (std::size_t i = 0; i < s.node_count(); ++i)
        differ += !same_bits(s.nodes.fx[i], fx[i]) || !same_bits(s.nodes.fy[i], fy[i]);
      CAPTURE(block);
      CHECK(differ == 0);
      contacts += sim.quantity_total("wall_pairs");
      checks += sim.quantity_total("wall_pairs") > 0;
    }
    double moved = 0;  // the largest motion in y: more than the list's skin, so it was remade
    for (std::size_t i = 0; i < s.node_count(); ++i)
      moved = std::max(moved, std::abs(s.nodes.y[i] - y0[i]));
    MESSAGE(threads, " thread(s): ", contacts, " wall films in ", checks,
            " of 40 checks; nodes moved up to ", moved, " m in y");
    CHECK(checks >= 20);
    CHECK(moved > 2e-4);
  }
}
