// A uniform acceleration on chosen bubbles (every node gets m*a): gravity, buoyancy, or a known
// force pressing bubbles together in a test. Total force on bubble b is M_b * a.
#include <fmt/format.h>

#include "engine/Registry.h"

namespace dysmal {

class BodyForce : public Force {
 public:
  BodyForce(Params& p, const BuildContext& ctx) {
    const auto a = p.reals("acceleration", std::nullopt, 2);
    ax_ = a[0], ay_ = a[1];
    const int nb = static_cast<int>(ctx.state.bubble_count());
    if (p.has("bubbles")) {
      const auto list = p.reals("bubbles", std::nullopt, 0, Bound::closed(0, nb - 1));
      for (double b : list) bubbles_.push_back(static_cast<int>(b));
    } else {
      for (int b = 0; b < nb; ++b) bubbles_.push_back(b);
    }
  }
  void compute(State& s) override {
    for (int b : bubbles_) {
      const int first = s.bubbles.first[b], n = s.bubbles.count[b];
      for (int i = first; i < first + n; ++i) {
        s.nodes.fx[i] += s.nodes.mass[i] * ax_;
        s.nodes.fy[i] += s.nodes.mass[i] * ay_;
      }
    }
  }

 private:
  double ax_, ay_;
  std::vector<int> bubbles_;
};

DYSMAL_REGISTER_FORCE("body_force", BodyForce,
                      "uniform acceleration [ax, ay] (m/s^2) on the listed bubbles (all if none)")

}  // namespace dysmal
