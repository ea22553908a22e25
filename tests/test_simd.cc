// The one instruction-set dispatch (engine/Simd.h): names, refusals, and that every vectorised
// kernel follows one choice.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "ContactScenes.h"
#include "Helpers.h"
#include "engine/Simd.h"
#include "engine/Simulation.h"

using namespace dysmal;

namespace {
// Back to what the process chose at start (DYSMAL_SIMD or the best the processor has).
void restore_choice() {
  const char* env = std::getenv("DYSMAL_SIMD");
  if (env && simd::select(env)) return;
  simd::select("avx512") || simd::select("avx2") || simd::select("sse2");
}
}  // namespace

TEST_CASE("simd dispatch: names, unknown names refused without a change, pick follows select") {
  CHECK(simd::supported(simd::Isa::kSse2));
  const std::string before = simd::active_name();
  CHECK_FALSE(simd::select("avx9"));
  CHECK_FALSE(simd::select(""));
  CHECK(std::string(simd::active_name()) == before);

  const simd::Variants<int> v{1, 2, 3, 4};
  REQUIRE(simd::select("sse2"));
  CHECK(simd::active() == simd::Isa::kSse2);
  CHECK(std::string(simd::active_name()) == "sse2");
  CHECK(simd::pick(v) == 1);
  if (simd::select("avx2")) {
    CHECK(std::string(simd::active_name()) == "avx2");
    CHECK(simd::pick(v) == 2);
  }
  // "avx512" and "avx512f" name the same set; the name reported is the processor flag's.
  if (simd::select("avx512")) {
    CHECK(std::string(simd::active_name()) == "avx512f");
    CHECK(simd::pick(v) == 3);
    CHECK(simd::select("avx512f"));
  } else {
    CHECK_FALSE(simd::select("avx512f"));
  }
  // The readable kernels run on every processor.
  CHECK(simd::supported(simd::Isa::kReference));
  REQUIRE(simd::select("reference"));
  CHECK(std::string(simd::active_name()) == "reference");
  CHECK(simd::pick(v) == 4);
  restore_choice();
}

TEST_CASE(
    "simd reference: a whole scene on the readable kernels follows the vector path within "
    "rounding") {
  // Tension, pressure, films between 24 bubbles that touch and slide (the film kernel's
  // lattice) and outline redistribution, on the best vector set and on "reference". The film
  // and redistribution kernels give the same bits either way; the ring loops' in-order sums
  // round otherwise than the vector sums, each force within 1e-12 of the largest ("ring
  // kernels" in tests/test_vector_passes.cc, which measured 8.6e-14). So the first step's
  // forces must agree within 1e-12 of the largest force F. A round-off of 1e-12 F moves a node
  // of mass m by at most 1e-12 F dt^2 / m a step; over 300 steps, added up, that is the scale
  // of the nodes' difference, and the stiff films grow it: measured on AVX-512F, forces 7e-14 F
  // apart (so 1.3e-18 m added up) and the nodes 1.1e-17 m apart, grown 9 times. The bound is
  // 100 times the added-up scale, for that growth; a wrong readable kernel is caught by the
  // forces long before.
  json c = testing::lattice_pipeline(6, 4, 32, 2e-5, 0.02, "verlet", 0.2);
  c["post_step"] = json::array({{{"type", "redistribute"}, {"rate", 1e5}, {"max_step", 5e-6}}});
  restore_choice();
  if (simd::active() == simd::Isa::kReference) REQUIRE(simd::select("sse2"));
  const std::string vector_isa = simd::active_name();
  struct Run {
    std::vector<double> fx, fy, x, y;
    double dt = 0, least_mass = 0;
  };
  auto run_on = [&](const std::string& isa) {
    REQUIRE(simd::select(isa));
    auto lp = testing::load(c);
    Simulation& sim = *lp.sim;
    sim.start();
    sim.run_steps(1);  // the forces of the first step, at the same start state in both runs
    Run r{sim.state.nodes.fx,
          sim.state.nodes.fy,
          {},
          {},
          sim.dt(),
          *std::min_element(sim.state.nodes.mass.begin(), sim.state.nodes.mass.end())};
    sim.run_steps(299);
    r.x = sim.state.nodes.x, r.y = sim.state.nodes.y;
    return r;
  };
  const Run vec = run_on(vector_isa), ref = run_on("reference");
  restore_choice();
  double largest = 0, force_diff = 0, place_diff = 0;
  for (std::size_t i = 0; i < vec.fx.size(); ++i) {
    largest = std::max({largest, std::abs(vec.fx[i]), std::abs(vec.fy[i])});
    force_diff =
        std::max({force_diff, std::abs(vec.fx[i] - ref.fx[i]), std::abs(vec.fy[i] - ref.fy[i])});
    place_diff =
        std::max({place_diff, std::abs(vec.x[i] - ref.x[i]), std::abs(vec.y[i] - ref.y[i])});
  }
  const double place_bound = 100 * 300 * 1e-12 * largest * vec.dt * vec.dt / vec.least_mass;
  MESSAGE("reference against ", vector_isa, ": first forces differ by ", force_diff / largest,
          " of the largest, nodes after 300 steps by ", place_diff, " m (bound ", place_bound,
          " m)");
  CHECK(largest > 0);
  CHECK(force_diff <= 1e-12 * largest);
  CHECK(force_diff > 0);  // the ring sums do round otherwise: the reference path really ran
  CHECK(place_diff <= place_bound);
}
