// Contact health figures: pairs in range, minimum film thickness and viscous power, for
// bubble-bubble and bubble-wall contacts (as the contact modules last found them).
#include "engine/CsvObservable.h"
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"

namespace dysmal {

class Contacts : public CsvObservable {
 public:
  Contacts(Params& p, const BuildContext&) : CsvObservable(p, "contacts") {}
  void start(const Simulation&, const std::string& dir, const std::string& hash) override {
    open_csv(dir, hash,
             {"step", "time", "bubble_pairs", "wall_pairs", "min_film_bubble", "min_film_wall",
              "power_dissipated_bubble", "power_dissipated_wall"});
  }
  void sample(const Simulation& sim) override {
    if (!csv_.is_open()) return;
    const auto& c = sim.state.contacts;
    csv_.row({double(sim.state.step), sim.state.time, double(c.bubble_pairs), double(c.wall_pairs),
              c.min_film_bubble, c.min_film_wall, c.dissipated_bubble, c.dissipated_wall});
  }

 private:
};

DYSMAL_REGISTER_OBSERVABLE("contacts", Contacts,
                           "contact count, minimum film thickness, viscous power")

}  // namespace dysmal
