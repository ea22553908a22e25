// Per-bubble area, perimeter, gas pressure and second-moment ellipse, one CSV row per bubble
// per sample.
#include <cmath>

#include "engine/CsvObservable.h"
#include "engine/Geometry.h"
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"

namespace dysmal {

class BubbleShape : public CsvObservable {
 public:
  BubbleShape(Params& p, const BuildContext&) : CsvObservable(p, "bubble_shape") {}
  void start(const Simulation&, const std::string& dir, const std::string& hash) override {
    open_csv(dir, hash,
             {"step", "time", "bubble", "area", "perimeter", "pressure", "centroid_x", "centroid_y",
              "semi_major", "semi_minor", "orientation", "deformation"});
  }
  void sample(const Simulation& sim) override {
    if (!csv_.is_open()) return;
    const State& s = sim.state;
    for (std::size_t b = 0; b < s.bubble_count(); ++b) {
      const auto e = bubble_ellipse(s, static_cast<int>(b));
      const double pressure = s.bubbles.gas_constant[b] / (e.area * s.box.depth);
      csv_.row({double(s.step), s.time, double(b), e.area,
                bubble_perimeter(s, static_cast<int>(b)), pressure, e.centroid.x, e.centroid.y,
                e.semi_major, e.semi_minor, e.orientation, e.semi_major / e.semi_minor - 1});
    }
  }

 private:
};

DYSMAL_REGISTER_OBSERVABLE("bubble_shape", BubbleShape,
                           "per bubble: area, perimeter, pressure, second-moment ellipse")

}  // namespace dysmal
