// Energy terms: kinetic energy, each force's potential energy, their total, and the power each
// dissipative force removes.
#include <cmath>

#include "engine/CsvObservable.h"
#include "engine/Geometry.h"
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"

namespace dysmal {

class Energy : public CsvObservable {
 public:
  Energy(Params& p, const BuildContext&) : CsvObservable(p, "energy") {}
  void start(const Simulation& sim, const std::string& dir, const std::string& hash) override {
    if (dir.empty()) return;
    std::vector<std::string> cols{"step", "time", "kinetic"};
    for (const auto& f : sim.forces) {
      if (!std::isnan(f->potential_energy(sim.state))) cols.push_back("potential_" + f->type);
      if (!std::isnan(f->dissipated_power())) cols.push_back("power_dissipated_" + f->type);
    }
    cols.push_back("total");
    open_csv(dir, hash, cols);
  }
  void sample(const Simulation& sim) override {
    if (!csv_.is_open()) return;
    const State& s = sim.state;
    const double kin = kinetic_energy(s);
    std::vector<double> row{double(s.step), s.time, kin};
    double total = kin;
    for (const auto& f : sim.forces) {
      const double u = f->potential_energy(s);
      if (!std::isnan(u)) row.push_back(u), total += u;
      const double pw = f->dissipated_power();
      if (!std::isnan(pw)) row.push_back(pw);
    }
    row.push_back(total);
    csv_.row(row);
  }

 private:
};

DYSMAL_REGISTER_OBSERVABLE("energy", Energy,
                           "kinetic and potential energy terms, dissipated power, total")

}  // namespace dysmal
