// The kinds of pluggable module: forces, integrators, post-step corrections and observables.
// A module is built from its own JSON object (Params) and sees only the State.
#pragma once

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/Params.h"
#include "engine/State.h"

namespace dysmal {

class Simulation;
class ThreadPool;

// A check a force module adds to the guard (e.g. crossing segments of different bubbles): the
// run loop finds it by dynamic_cast on the force and calls it at each guard check.
// Returns a description of the problem, or nullopt when all is well.
class HealthCheck {
 public:
  virtual ~HealthCheck() = default;
  virtual std::optional<std::string> check(const State& state) = 0;
};

// A force that acts ring by ring: bubble b's forces come from bubble b's own nodes and are added
// to them alone. The run loop evaluates a run of such forces, listed one after another, in one
// pass over the bubbles (evaluate_rings), so that each ring's arrays are read once per step
// while they sit in cache, in one parallel section for all of them. Found by dynamic_cast on the
// force, as HealthCheck is.
class RingForce {
 public:
  virtual ~RingForce() = default;
  // Before a pass in `parts` parts (the pool's threads): per-part scratch and sums.
  virtual void begin_rings(const State& state, int parts) = 0;
  // Adds bubble b's forces; called for each part's bubbles in increasing order.
  virtual void add_ring(State& state, int b, int part) = 0;
  // After the pass: what the parts summed, added in part order.
  virtual void end_rings() {}
};

// One pass over the bubbles, part t taking ThreadPool::block(bubbles, t, parts): for each bubble,
// its forces zeroed first when `zero` (and its node masses remade when the materials' masses are
// "current"), then forces[0 .. count) add theirs in list order. Each node gets the same
// additions, in the same order, as from the forces evaluated one after another. pool may be
// null (one part, on the calling thread).
void evaluate_rings(RingForce* const* forces, std::size_t count, State& state, ThreadPool* pool,
                    bool zero);

// What a module may know when it is built: the initial state (materials, box) and the run set-up.
struct BuildContext {
  const State& state;
  ThreadPool* pool = nullptr;  // worker threads shared by the run, never null inside a Simulation
};

// A number a module measured at its last evaluation, under a name that observables, the budget
// and the benchmarks look up across modules (Simulation::quantity_total, quantity_least). The
// contact forces report "bubble_pairs" / "wall_pairs" (films within range), "min_film_bubble" /
// "min_film_wall" (m), "power_dissipated_bubble" / "power_dissipated_wall" (W); segment_contact
// also "listed_pairs", "neighbour_rebuilds" and "neighbour_seconds" (cumulative), and with the
// film law "film_candidates", "film_candidates_near" and "film_filters" (cumulative).
struct Quantity {
  const char* name;
  double value;
};

class Force {
 public:
  virtual ~Force();
  // Adds this module's forces to state.nodes.fx/fy (and to walls it acts on).
  virtual void compute(State& state) = 0;
  // Potential energy of this force (J), NaN when it has none (dissipative forces).
  virtual double potential_energy(const State&) const { return std::nan(""); }
  // Highest angular frequency (1/s) this force gives the node masses, for the dt check.
  virtual double max_frequency(const State&) const { return 0; }
  // Power dissipated (W, >= 0) in the last compute(), NaN when not tracked.
  virtual double dissipated_power() const { return std::nan(""); }
  // The energy this force stores in the power budget (spec 6), J: its potential energy by
  // default (NaN counts as none); surface_tension stores sigma*dz*P.
  virtual double stored_energy(const State& s) const { return potential_energy(s); }
  // Power (W) the last compute()'s forces put into the foam beyond minus the rate of change of
  // stored_energy(): sum F.v + d/dt stored_energy, at the velocities the forces were computed
  // with. 0 for a conservative force; dissipative forces report dissipated_power() instead.
  virtual double nonconservative_power() const { return 0; }
  // An accuracy advice on dt beyond the stability limit (which max_frequency sets): the largest
  // dt the module's documentation measured as adequate, and why; 0 when there is none. The
  // loader warns above it and runs (the limit is measured, not a stability bound).
  struct DtAdvice {
    double dt = 0;
    std::string why;
  };
  virtual DtAdvice dt_advice() const { return {}; }
  // The gap (m) this force keeps between two surfaces at rest, the film it makes (a contact
  // force's d_e); 0 when it keeps none. The loader bounds a generated foam's packing fraction by
  // the room these films take.
  virtual double film_thickness() const { return 0; }
  // The parameters this force shares with other modules, by name and unit: the two contact
  // forces both make the liquid films ("film k_e", "film d_e", "film d_int", "film viscosity").
  // The loader warns where two forces give one name two values (a --set on one module's copy
  // leaves the other's as it was). Empty for a force that shares none.
  struct SharedParameter {
    std::string name, key, unit;  // key: the module's own JSON key
    double value = 0;
  };
  virtual std::vector<SharedParameter> shared_parameters() const { return {}; }
  // What this force measured at its last compute(), by name (see Quantity); appended to out.
  virtual void quantities(std::vector<Quantity>& /*out*/) const {}
  // What this module must carry over a checkpoint to continue bit for bit (engine/Lifecycle.h),
  // as an object keyed by field name; empty for a module whose state is all in the State.
  virtual json save() const { return json::object(); }
  virtual void restore(const json&) {}
  std::string type;  // the registered name, set by the registry
};

// What an integrator sees of the run: the state, the worker threads, and the force evaluation
// (clear, update masses, every force module in order), not the whole Simulation.
class ForceEvaluation {
 public:
  virtual ~ForceEvaluation() = default;
  virtual void compute_forces() = 0;
  // True when state.nodes.fx/fy already hold the forces of the current state (a resume).
  virtual bool forces_valid() const = 0;
};
struct StepContext {
  State& state;
  ThreadPool& pool;
  ForceEvaluation& forces;
  double dt;  // the run's time step (Simulation::dt()), s
};

class Integrator {
 public:
  virtual ~Integrator();
  // Called once before the first step, after forces exist.
  virtual void start(StepContext&) {}
  // Advances the state by dt, calling forces.compute_forces() as the scheme needs.
  virtual void step(StepContext& run) = 0;
  // The scheme's stability bound on omega*dt for an undamped oscillator: 2 for the symplectic
  // schemes (semi-implicit Euler, velocity Verlet), 0 where no omega*dt is stable (forward Euler,
  // the explicit Runge-Kutta schemes of order 1 and 2). Every scheme states it (no default: a
  // guessed 2 would let "dt": "auto" pick an unstable step silently).
  virtual double stability_bound() const = 0;
  // The time step belongs to the run: the loader reads the integrator object's "dt" (seconds,
  // or "auto": safety * stability_bound() / the largest force frequency) before the module is
  // made, and step() gets it in its StepContext; a scheme never reads it.
  // What this module must carry over a checkpoint to continue bit for bit (engine/Lifecycle.h),
  // as an object keyed by field name; empty for a module whose state is all in the State.
  virtual json save() const { return json::object(); }
  virtual void restore(const json&) {}
  std::string type;
};

// A correction run after each integration step (LAMMPS's "fix ... end_of_step"): the place for
// any step-wise change of the state that is not a force, such as outline redistribution. A
// module that moves nodes bumps state.version so that caches built on positions rebuild.
class PostStep {
 public:
  virtual ~PostStep();
  // Called after the integrator's step at every `every`-th step; dt is the time step.
  virtual void apply(State& state, double dt) = 0;
  // Power (W) this module put into the foam as kinetic energy at its last application,
  // averaged over `every` steps (the kinetic energy after minus before, over dt * every). The
  // change of the stored energies it causes is measured by the run loop (Simulation,
  // "budget_every"), which knows every force.
  virtual double power() const { return 0; }
  // true where this application may be a rare event that changes the rings' layout (a split:
  // State::topology). The run loop then measures the stored energy just before and after it
  // and, if the topology changed, counts that jump once, instead of extrapolating it over
  // budget_every steps as it does for the smooth modules. Called just before apply().
  virtual bool event_due(const State&) const { return false; }
  // What this module must carry over a checkpoint to continue bit for bit (engine/Lifecycle.h),
  // as an object keyed by field name; empty for a module whose state is all in the State.
  virtual json save() const { return json::object(); }
  virtual void restore(const json&) {}
  long long every = 1;
  std::string type;
};

class Observable {
 public:
  virtual ~Observable();
  // Opens outputs; dir is the run's output directory, hash the pipeline hash for file headers.
  virtual void start(const Simulation& sim, const std::string& dir, const std::string& hash) = 0;
  virtual void sample(const Simulation& sim) = 0;
  virtual void finish(const Simulation&) {}
  // Averaging windows, opened and closed by whoever drives the run (a study: the shear driver
  // opens one per hold, studies/shear/ShearDriver.h). Samples taken while sim.averaging is set
  // go into the window; results are named scalars for the driver's summary.
  virtual void begin_window() {}
  virtual std::vector<std::pair<std::string, double>> window_results() const { return {}; }
  // Called when a window closes, with the driver's label for it (a number; the shear driver's
  // is the hold's wall shear rate).
  virtual void end_window(const Simulation&, double /*label*/) {}
  // Accumulators, for checkpoints taken inside a window (engine/Lifecycle.h): save() keys its
  // fields by name (engine/WindowStats.h keeps window statistics so); restore() reads what
  // save() wrote. restore_format1() reads what this observable saved in checkpoint format 1
  // (before the keys), where that differed.
  virtual json save() const { return json::object(); }
  virtual void restore(const json&) {}
  virtual void restore_format1(const json& j) { restore(j); }
  // Puts everything sampled so far into the files: called before each checkpoint, so that a
  // run killed after it resumes with complete files. CsvWriter members are flushed by the
  // driver already; an observable writing through its own streams overrides this.
  virtual void flush() {}
  long long every = 100;  // steps between samples
  std::string type;
  // The files (plain names in the output directory) this observable writes; the loader refuses
  // two observables writing the same one and any of the engine's own files.
  std::vector<std::string> files;
  // Those of files whose rows are keyed by window (first column: the window's label) rather
  // than by step: a resumed run keeps their rows of finished windows only.
  std::vector<std::string> window_files;
};

}  // namespace dysmal
