// The run loop: a State, the modules a pipeline listed, the health guard, timing and progress.
#pragma once

#include <chrono>
#include <csignal>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "engine/Module.h"
#include "engine/State.h"
#include "engine/ThreadPool.h"

namespace dysmal {

// A run that went wrong (NaN, inverted or self-intersecting bubble, crossing films). The message
// names step, time, bubble and a likely cause; the last valid state has been written.
class BlowUp : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GuardSettings {
  long long every = 10;                // steps between NaN/area checks
  long long intersection_every = 100;  // steps between self-intersection checks (and snapshots)
};

// The power budget (spec 6): how often the run loop measures what the post-step modules do to
// the stored energies (every force's stored_energy before and after their application; two
// evaluations of the film energy), counting each measurement for the `every` steps it stands
// for. 1 measures every step (exact); 0 never (the post-step channel then has only the kinetic
// part the modules report themselves).
struct BudgetSettings {
  long long every = 50;
};

struct Timing {
  double total = 0, forces = 0, observables = 0, guard = 0, post_step = 0;
  std::vector<double> per_force;
};

class Simulation : public ForceEvaluation {
  using Clock = std::chrono::steady_clock;

 public:
  explicit Simulation(int threads = 1) : pool(threads) {}
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  State state;
  std::vector<std::unique_ptr<Force>> forces;
  std::unique_ptr<Integrator> integrator;
  std::vector<std::unique_ptr<PostStep>> post_steps;  // run after each step, in order
  std::vector<std::unique_ptr<Observable>> observables;
  std::vector<HealthCheck*> health_checks;  // owned by the forces that registered them
  GuardSettings guard;
  BudgetSettings budget;
  ThreadPool pool;
  std::string output_dir;  // empty: no files
  std::string pipeline_hash = "0000000000000000";
  bool progress = false;   // progress line on stderr
  bool progress_tty = true;  // rewritten in place twice a second; false: a full line every 60 s
  std::function<std::string()> progress_extra;  // more text for the progress line (shear: strain)
  std::function<long long()> progress_remaining;  // steps left in the whole job, for "time left"
  bool averaging = false;  // observables accumulate into their window (shear driver)
  bool forces_restored = false;  // state.nodes.fx/fy hold the forces of the current state (resume)
  // When set and non-zero (engine/StopSignal.h), run_steps returns at the next step boundary.
  const volatile std::sig_atomic_t* stop_flag = nullptr;

  // Clears forces, updates masses (mass "current") and runs every force module in order.
  void compute_forces() override;
  bool forces_valid() const override { return forces_restored; }
  // Lets the integrator prime itself, takes the first valid snapshot, opens the observables
  // and samples them. A resumed run keeps the restored masses and forces and does not sample
  // the step it resumes at (it was sampled before the checkpoint).
  void start(bool resumed = false, bool with_observables = true);
  // Opens and samples the observables (start() does it; relaxation stages call it later).
  void start_observables(bool resumed = false);
  // Runs n steps (sampling observables and checking health); throws BlowUp. Returns the steps
  // run: fewer than n only when stop_flag was raised (the state is then at a step boundary).
  long long run_steps(long long n, const std::string& label = "");
  bool stop_requested() const { return stop_flag && *stop_flag != 0; }
  void finish();

  // The run's time step (s): set once by the loader, before the first step.
  double dt() const { return dt_; }
  void set_time_step(double dt);
  // A quantity the forces report by name (Quantity, engine/Module.h): the sum over the forces
  // that report it (0 where none does), or the least (infinity where none does).
  double quantity_total(std::string_view name) const;
  double quantity_least(std::string_view name) const;
  // The energy the budget stores (J): kinetic energy plus every force's stored_energy().
  double stored_energy() const;
  // The largest angular frequency (1/s) any force module estimates, for the dt check against
  // the integrator's bound on omega*dt.
  double stiffest_frequency() const;
  std::string stability_hint() const;
  const Timing& timing() const { return timing_; }
  std::string performance_line(long long steps, double seconds) const;
  bool started() const { return started_; }

 private:
  StepContext context() { return StepContext{state, pool, *this, dt_}; }
  // ring_[i]: forces[i] as a RingForce, or null; group_end_[i]: for the first force of a run of
  // ring-wise forces, the index after the run (1 past i for any other force); remade at every
  // force evaluation.
  void group_ring_forces();
  std::vector<RingForce*> ring_;
  std::vector<std::size_t> group_end_;
  void check_health(bool full);
  [[noreturn]] void blow_up(const std::string& what);
  void sample_observables();
  void account_step(bool measure, double stored_before, double event_jump);
  void print_progress(const std::string& label, long long left_in_call);
  Clock::time_point progress_clock_{};
  long long progress_steps_ = -1;
  State last_valid_;
  std::vector<std::pair<int, std::pair<int, int>>> self_hits_;  // the guard scan, per thread
  Timing timing_;
  double dt_ = 0;
  bool started_ = false;
  bool observables_started_ = false;
};

}  // namespace dysmal
