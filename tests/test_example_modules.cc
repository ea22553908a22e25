// The guide's example post-step module and observable (docs/adding-a-module.md,
// examples/plugin/), loaded as plugins, against what is known without them: a body force on one
// bubble of a free pair accelerates the centre of mass at a * m_0 / M exactly (every other force
// is internal and sums to zero), and removing the mean velocity after each step holds it at rest.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "engine/Output.h"
#include "tests/Helpers.h"

using namespace dysmal;

namespace {

json pushed_pair(bool zero_momentum, long long steps) {
  json c = testing::single_bubble(24);
  c["plugins"] = {DYSMAL_CENTRE_OF_MASS_PATH, DYSMAL_ZERO_MOMENTUM_PATH};
  c["scene"]["bubbles"] = {{{"center", {0.0, 0.0}}, {"radius", 1e-3}, {"nodes", 24}},
                           {{"center", {3e-3, 0.0}}, {"radius", 1e-3}, {"nodes", 24}}};
  c["forces"].push_back({{"type", "body_force"}, {"acceleration", {2.0, 0.0}}, {"bubbles", {0}}});
  c["observables"] = {{{"type", "centre_of_mass"}, {"every", 10}}};
  if (zero_momentum) c["post_step"] = {{{"type", "zero_momentum"}}};
  c["run"] = {{"steps", steps}};
  return c;
}

// The rows (step, time, x, y, vx, vy) of centre_of_mass.csv after running config in dir.
std::vector<std::vector<double>> run_and_read(const json& config, const std::string& name) {
  const std::string dir = testing::fresh_dir(name);
  std::filesystem::create_directories(dir);
  auto lp = testing::load(config);
  lp.sim->output_dir = dir;
  lp.sim->run_steps(lp.steps);
  lp.sim->finish();
  CsvWriter::flush_all();
  std::ifstream in(dir + "/centre_of_mass.csv");
  std::string line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 's') continue;  // provenance, header
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  std::filesystem::remove_all(dir);
  return rows;
}

double bubble_mass_share(const json& config) {
  auto lp = testing::load(config);
  const auto& n = lp.sim->state.nodes;
  double m0 = 0, m = 0;
  for (std::size_t i = 0; i < n.size(); ++i) (n.bubble[i] == 0 ? m0 : m) += n.mass[i];
  return m0 / (m0 + m);
}

}  // namespace

TEST_CASE("example observable centre_of_mass: a body force on one bubble gives v_cm = a t m0/M") {
  const json c = pushed_pair(false, 2000);
  const double share = bubble_mass_share(c);
  const auto rows = run_and_read(c, "com_free");
  REQUIRE(rows.size() == 201);  // step 0 and every 10th step
  for (const auto& r : rows) {
    // Semi-implicit Euler with constant masses gives the exact sum: v_cm(n dt) = n dt a m0/M.
    // Tolerance: the internal forces sum to zero only to rounding, ~1e-16 of each node's force
    // (tension ~sigma dz, 1e7 times m a here) per step, summed over 2000 steps: 1e-6 relative.
    CHECK(r[4] == doctest::Approx(2.0 * share * r[1]).epsilon(1e-6));
    CHECK(std::abs(r[5]) < 1e-9 * 2.0 * share * 2000e-6);
  }
}

TEST_CASE("example post-step zero_momentum: the pushed pair's centre of mass stays at rest") {
  const json c = pushed_pair(true, 2000);
  const double share = bubble_mass_share(c), dt = 1e-6, a = 2.0;
  const auto rows = run_and_read(c, "com_fixed");
  REQUIRE(rows.size() == 201);
  const double unfixed = a * share * 2000 * dt;  // what v_cm would reach without the module
  for (const auto& r : rows) {
    CHECK(std::abs(r[4]) < 1e-12 * unfixed);  // removed to rounding after every step
    // Semi-implicit Euler moves the nodes with the kicked velocity before the module removes
    // it: the centre creeps by dt^2 a m0/M per step, exactly (2e-9 m over the run). Tolerance:
    // the CSV's 12 digits of x (1.5e-15 m) and the rounding of the sums.
    const double steps = r[0];
    CHECK(std::abs(r[2] - (rows[0][2] + steps * dt * dt * a * share)) < 1e-14);
  }
}
