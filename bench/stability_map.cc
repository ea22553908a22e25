// Stability map (not a test): the largest stable dt, found by bisection, for each integrator
// and contact modulus k_e, next to the estimate of spec section 4 (dt_max = 2 / omega with
// omega = sqrt(2 k_e / (rho d_m d_e)); forward Euler has none). The scene is two bubbles
// (40 nodes, seed parameters otherwise) meeting at 0.3 m/s and pressed together for 10 ms;
// "stable" means the guard never stops the run and no node exceeds 10 m/s.
//   dysmal-stability-map
#include <cmath>
#include <cstdio>

#include "engine/Pipeline.h"

using namespace dysmal;

namespace {
json scene(const std::string& integrator, const std::string& variant, double k_e, double dt,
           const std::string& law) {
  json c = {{"scene", {{"bubbles", {{{"center", {-1e-3 - 7.5e-6, 0.0}}, {"radius", 1e-3}, {"nodes", 40}, {"velocity", {0.3, 0.0}}},
                                    {{"center", {1e-3 + 7.5e-6, 0.0}}, {"radius", 1e-3}, {"nodes", 40}, {"angle", 0.05}, {"velocity", {-0.3, 0.0}}}}}}},
            {"forces", {{{"type", "surface_tension"}}, {{"type", "ideal_gas_pressure"}},
                        {{"type", "segment_contact"}, {"k_e", k_e}, {"elastic_law", law}},
                        {{"type", "body_force"}, {"acceleration", {100.0, 0.0}}, {"bubbles", {0}}},
                        {{"type", "body_force"}, {"acceleration", {-100.0, 0.0}}, {"bubbles", {1}}}}},
            {"integrator", {{"type", integrator}, {"dt", dt}}},
            {"guard", {{"every", 1}, {"intersection_every", 10}, {"allow_unstable_dt", true}}},
            {"run", {{"duration", 1e-2}}},
            {"output", {{"dir", ""}}}};
  if (!variant.empty()) c["integrator"]["variant"] = variant;
  return c;
}

bool stable(const std::string& integrator, const std::string& variant, double k_e, double dt,
            const std::string& law) {
  json resolved;
  const json c = scene(integrator, variant, k_e, dt, law);
  Params root(c, "", &resolved);
  auto lp = load_pipeline(root, {""});
  root.finish();
  try {
    lp.sim->start();
    lp.sim->run_steps(lp.steps);
  } catch (const BlowUp&) {
    return false;
  }
  const auto& n = lp.sim->state.nodes;
  for (std::size_t i = 0; i < n.size(); ++i)
    if (std::hypot(n.vx[i], n.vy[i]) > 10) return false;
  return true;
}
}  // namespace

int main() {
  std::printf("integrator, elastic law, k_e (Pa), estimate 2/omega (us), largest stable dt (us), ratio\n");
  struct Row {
    std::string integrator, variant, law;
  };
  for (const auto& row : {Row{"euler", "semi_implicit", "eq4"}, Row{"velocity_verlet", "", "eq4"},
                          Row{"euler", "forward", "eq4"}, Row{"euler", "semi_implicit", "gradient"},
                          Row{"euler", "semi_implicit", "film"}, Row{"velocity_verlet", "", "film"}})
    for (double k_e : {1e3, 1e4, 1e5}) {
      // The spec's estimate, omega = sqrt(2 k_e / (rho d_m d_e)), for every row (the engine's
      // own estimate for the gradient law is sqrt(2) higher).
      const double omega = std::sqrt(2 * k_e / (1000 * 1e-5 * 1e-5));
      const double estimate = 2 / omega;
      const std::string name = row.integrator + (row.variant.empty() ? "" : " ") + row.variant;
      double lo = 0, hi = 4 * estimate;
      if (!stable(row.integrator, row.variant, k_e, estimate / 64, row.law)) {
        std::printf("%s, %s, %g, %.3g, unstable even at %.3g, -\n", name.c_str(), row.law.c_str(), k_e,
                    estimate * 1e6, estimate / 64 * 1e6);
        continue;
      }
      lo = estimate / 64;
      while (hi / lo > 1.02) {
        const double mid = std::sqrt(lo * hi);
        (stable(row.integrator, row.variant, k_e, mid, row.law) ? lo : hi) = mid;
      }
      std::printf("%s, %s, %g, %.3g, %.3g, %.2f\n", name.c_str(), row.law.c_str(), k_e, estimate * 1e6, lo * 1e6,
                  lo / estimate);
    }
  return 0;
}
