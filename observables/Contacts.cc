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
    csv_.row({double(sim.state.step), sim.state.time, sim.quantity_total("bubble_pairs"),
              sim.quantity_total("wall_pairs"), sim.quantity_least("min_film_bubble"),
              sim.quantity_least("min_film_wall"), sim.quantity_total("power_dissipated_bubble"),
              sim.quantity_total("power_dissipated_wall")});
  }

 private:
};

DYSMAL_REGISTER_OBSERVABLE("contacts", Contacts,
                           "contact count, minimum film thickness, viscous power")

}  // namespace dysmal
