// Contact health figures: pairs in range, minimum film thickness and viscous power, for
// bubble-bubble and bubble-wall contacts (as the contact modules last found them).
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"

namespace dysmal {

class Contacts : public Observable {
 public:
  Contacts(Params& p, const BuildContext&) {
    every = p.integer("every", 100, Bound::at_least(1));
    file_ = p.file_name("file", "contacts.csv");
    files = {file_};
  }
  void start(const Simulation&, const std::string& dir, const std::string& hash) override {
    if (dir.empty()) return;
    csv_.open(dir + "/" + file_, "contacts", hash,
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
  std::string file_;
  CsvWriter csv_;
};

DYSMAL_REGISTER_OBSERVABLE("contacts", Contacts,
                           "contact count, minimum film thickness, viscous power")

}  // namespace dysmal
