// The run loop with its health guard (spec section 7), timing and progress line.
#include "engine/Simulation.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "engine/Analysis.h"
#include "engine/Geometry.h"
#include "engine/Output.h"

namespace dysmal {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
// When a bubble's nodes have bunched up, the cause is rarely dt: say so.
std::string bunching_note(const State& s, int b) {
  const int first = s.bubbles.first[b], n = s.bubbles.count[b];
  double lo = INFINITY, hi = 0;
  for (int k = 0; k < n; ++k) {
    const int i = first + k, j = first + (k + 1) % n;
    const double l = length(s.nodes.x[j] - s.nodes.x[i], s.nodes.y[j] - s.nodes.y[i]);
    lo = std::min(lo, l), hi = std::max(hi, l);
  }
  if (hi < 10 * lo) return "";
  return fmt::format("; its nodes have bunched (segments from {:.3g} to {:.3g} m): the contact forces "
                     "outran the l_k/l_av tension that spreads the nodes (docs/model.md, 'Energy "
                     "growth'); a smaller dt does not help",
                     lo, hi);
}
}  // namespace

void evaluate_rings(RingForce* const* forces, std::size_t count, State& state, ThreadPool* pool,
                    bool zero) {
  const int parts = pool ? pool->size() : 1;
  for (std::size_t i = 0; i < count; ++i) forces[i]->begin_rings(state, parts);
  const bool masses = zero && state.materials.mass_current;
  auto pass = [&](int t) {
    const auto [b0, b1] = ThreadPool::block(state.bubble_count(), t, parts);
    for (std::size_t b = b0; b < b1; ++b) {
      if (zero) {
        const std::size_t first = state.bubbles.first[b], n = state.bubbles.count[b];
        std::fill_n(state.nodes.fx.begin() + first, n, 0.0);
        std::fill_n(state.nodes.fy.begin() + first, n, 0.0);
        if (masses) state.update_masses(b, b + 1);
      }
      for (std::size_t i = 0; i < count; ++i) forces[i]->add_ring(state, int(b), t);
    }
  };
  if (pool)
    pool->run(pass);
  else
    pass(0);
  for (std::size_t i = 0; i < count; ++i) forces[i]->end_rings();
}

void Simulation::group_ring_forces() {
  ring_.assign(forces.size(), nullptr);
  group_end_.assign(forces.size(), 0);
  for (std::size_t i = 0; i < forces.size(); ++i)
    ring_[i] = dynamic_cast<RingForce*>(forces[i].get());
  for (std::size_t i = 0; i < forces.size();) {
    std::size_t j = i + 1;
    if (ring_[i])
      while (j < forces.size() && ring_[j]) ++j;
    group_end_[i] = j;
    i = j;
  }
}

void Simulation::compute_forces() {
  const auto t0 = Clock::now();
  for (auto& w : state.walls) w.clear_forces();
  group_ring_forces();  // a few casts: the list is read afresh at every evaluation
  // A first run of ring-wise forces clears each ring's forces (and updates its masses) in its
  // own pass; otherwise the clearing is a pass of its own (evaluate_rings with no forces).
  if (forces.empty() || !ring_[0]) evaluate_rings(nullptr, 0, state, &pool, true);
  if (timing_.per_force.size() != forces.size()) timing_.per_force.assign(forces.size(), 0.0);
  // Each run of ring-wise forces in one pass (its time under its first force), the others one
  // by one.
  for (std::size_t i = 0; i < forces.size(); i = group_end_[i]) {
    const auto ti = Clock::now();
    if (ring_[i])
      evaluate_rings(&ring_[i], group_end_[i] - i, state, &pool, i == 0);
    else
      forces[i]->compute(state);
    timing_.per_force[i] += seconds_since(ti);
  }
  timing_.forces += seconds_since(t0);
}

void Simulation::start(bool resumed, bool with_observables) {
  if (!resumed) state.update_masses();
  forces_restored = resumed;
  StepContext run = context();
  integrator->start(run);
  forces_restored = false;
  check_health(true);
  started_ = true;
  if (with_observables) start_observables(resumed);
}

void Simulation::start_observables(bool resumed) {
  if (observables_started_) return;
  for (auto& o : observables) o->start(*this, output_dir, pipeline_hash);
  observables_started_ = true;
  if (!resumed) sample_observables();
}

void Simulation::sample_observables() {
  if (!observables_started_) return;
  const auto t0 = Clock::now();
  for (auto& o : observables)
    if (o->every > 0 && state.step % o->every == 0) o->sample(*this);
  timing_.observables += seconds_since(t0);
}

double Simulation::stiffest_frequency() const {
  double w = 0;
  for (const auto& f : forces) w = std::max(w, f->max_frequency(state));
  return w;
}

std::string Simulation::stability_hint() const {
  const double w = stiffest_frequency();
  const double bound = integrator->stability_bound();
  if (w <= 0) return "no force module gave a stiffness estimate";
  std::string hint = fmt::format(
      "dt = {:.3g} s against the stiffest force's estimate omega = {:.3g} 1/s: omega*dt = {:.3g}",
      dt(), w, w * dt());
  if (bound <= 0)
    hint += fmt::format(" ({} is unstable on undamped oscillations at any dt)", integrator->type);
  else
    hint += fmt::format(" (the {} limit is {:g}{})", integrator->type, bound,
                        w * dt() >= 0.8 * bound ? "; reduce dt" : "");
  return hint;
}

void Simulation::blow_up(const std::string& what) {
  std::string where;
  if (!output_dir.empty()) {
    const std::string path = output_dir + "/last_valid_state.json";
    write_state_file(last_valid_, path);
    where = fmt::format(" The last valid state (step {}, t = {:.9g} s) is in {}.", last_valid_.step,
                        last_valid_.time, path);
  }
  // The forces' estimates take the model's mass per length, rho d_e dz; a node lighter than that
  // for its segments (a split that shared out its parent's mass, masses from initial lengths on a
  // stretched outline) rings faster, by 1 / sqrt of its share: say so where it matters.
  const double lightest = lightest_mass_share(state);
  std::string mass_note;
  double w = stiffest_frequency();
  if (lightest < 0.95 && w > 0) {
    w /= std::sqrt(lightest);
    mass_note = fmt::format(
        "; but the lightest node carries {:.3g} of the model's mass for its segments' length, "
        "which raises omega to {:.3g} 1/s: omega*dt = {:.3g}",
        lightest, w, w * dt());
  }
  // Blame the time step only where it is near or past its limit.
  const double bound = integrator->stability_bound();
  const bool dt_suspect = w <= 0 || bound <= 0 || w * dt() >= 0.8 * bound;
  throw BlowUp(fmt::format("run stopped at step {}, t = {:.9g} s: {}. {}: {}{}.{}", state.step,
                           state.time, what,
                           dt_suspect ? "Likely cause" : "Time step (within its limit)",
                           stability_hint(), mass_note, where));
}

void Simulation::check_health(bool full) {
  const auto t0 = Clock::now();
  const auto& n = state.nodes;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!std::isfinite(n.x[i]) || !std::isfinite(n.y[i]) || !std::isfinite(n.vx[i]) ||
        !std::isfinite(n.vy[i]))
      blow_up(fmt::format("bubble {} node {} has a non-finite position or velocity", n.bubble[i],
                          i - state.bubbles.first[n.bubble[i]]));
  }
  for (std::size_t b = 0; b < state.bubble_count(); ++b) {
    const double a = bubble_area(state, static_cast<int>(b));
    if (!(a > 0)) blow_up(fmt::format("bubble {} has non-positive area {:.3g} m^2", b, a));
  }
  for (auto* c : health_checks)
    if (auto problem = c->check(state)) blow_up(*problem);
  if (full) {
    // The scan by bubble blocks on the pool; the first bubble (by index) that intersects itself
    // is reported, whichever thread found it.
    const int threads = pool.size();
    auto& found = self_hits_;  // kept: no allocation once warm
    found.assign(threads, {-1, {0, 0}});
    pool.run([&](int t) {
      const auto [b0, b1] = ThreadPool::block(state.bubble_count(), t, threads);
      for (std::size_t b = b0; b < b1; ++b)
        if (auto hit = bubble_self_intersection(state, static_cast<int>(b))) {
          found[t] = {static_cast<int>(b), *hit};
          return;
        }
    });
    for (const auto& [b, hit] : found)
      if (b >= 0) {
        const std::string fold = describe_fold(state, b);
        blow_up(fmt::format("bubble {} intersects itself (segments {} and {}){}{}", b, hit.first,
                            hit.second, fold.empty() ? "" : ": " + fold, bunching_note(state, b)));
      }
    last_valid_ = state;
  }
  timing_.guard += seconds_since(t0);
}

void Simulation::set_time_step(double dt) {
  if (started_) throw std::logic_error("the time step is set before the run starts");
  if (!(dt > 0) || !std::isfinite(dt))
    throw std::logic_error(fmt::format("a time step must be positive and finite, got {}", dt));
  dt_ = dt;
}

long long Simulation::run_steps(long long steps, const std::string& label) {
  if (!started_) start();
  const auto t0 = Clock::now();
  StepContext run = context();
  long long i = 0;
  for (; i < steps; ++i) {
    if (stop_requested()) break;
    integrator->step(run);
    bool applied = false;
    for (auto& m : post_steps) applied |= (state.step + 1) % m->every == 0;
    const bool measure = applied && budget.every > 0 && (state.step + 1) % budget.every == 0;
    const double before = measure ? stored_energy() : 0.0;
    double event_jump = 0;  // the stored energy that event modules' applications changed
    if (applied) {
      const auto tp = Clock::now();
      for (auto& m : post_steps) {
        if ((state.step + 1) % m->every != 0) continue;
        if (budget.every <= 0 || !m->event_due(state)) {
          m->apply(state, dt_);
          continue;
        }
        const auto layout = state.topology;
        const double e0 = stored_energy();
        m->apply(state, dt_);
        if (state.topology != layout) event_jump += stored_energy() - e0;
      }
      timing_.post_step += seconds_since(tp);
    }
    account_step(measure, before, event_jump);
    state.step += 1;
    state.time += dt_;
    for (auto& w : state.walls) w.y += dt_ * w.velocity_y;
    const bool full = guard.intersection_every > 0 && state.step % guard.intersection_every == 0;
    if (full || (guard.every > 0 && state.step % guard.every == 0)) {
      // Bubbles move far less than a period between checks; every distance between bubbles
      // uses the minimum image anyway, so wrapping them this often is enough.
      state.wrap_bubbles();
      check_health(full);
    }
    sample_observables();
    if (progress && (state.step & 255) == 0) print_progress(label, steps - i - 1);
  }
  timing_.total += seconds_since(t0);
  return i;
}

double Simulation::stored_energy() const {
  double e = kinetic_energy(state);
  for (const auto& f : forces) {
    const double u = f->stored_energy(state);
    if (std::isfinite(u)) e += u;
  }
  return e;
}

// The step's channels (spec 6) into state.ledger: the forces' powers at the evaluation this
// step used, times dt; the post-step modules' kinetic energy as they report it; the stored
// energies they changed where measured (stored_before: the energy before they ran), counted for
// budget.every steps; and the event modules' jumps (event_jump, measured around each
// application that changed the topology), counted once, in post_stored too.
void Simulation::account_step(bool measure, double stored_before, double event_jump) {
  const double dt = dt_;
  EnergyLedger& e = state.ledger;
  e.walls += dt * wall_power_in(state);
  // The films' channel: every dissipative force's power (the contact forces', and any other's).
  double dissipated = 0;
  for (const auto& f : forces)
    if (const double p = f->dissipated_power(); std::isfinite(p)) dissipated += p;
  e.films += dt * dissipated;
  double nc = 0;
  for (const auto& f : forces) nc += f->nonconservative_power();
  e.nonconservative += dt * nc;
  double kinetic = 0;
  for (const auto& m : post_steps)
    if ((state.step + 1) % m->every == 0) kinetic += m->power() * dt * double(m->every);
  // (power() is the kinetic energy of one application over dt * every.)
  e.post_kinetic += kinetic;
  e.post_stored += event_jump;
  if (measure) {
    const auto tp = Clock::now();
    // Every post-step module runs every post_steps[0]->every steps (checked by the loader).
    const double stands_for = double(budget.every) / double(post_steps[0]->every);
    e.post_stored += (stored_energy() - stored_before - kinetic - event_jump) * stands_for;
    timing_.post_step += seconds_since(tp);
  }
}

void Simulation::print_progress(const std::string& label, long long left_in_call) {
  const auto now = Clock::now();
  if (progress_steps_ < 0) {  // first call: start the clock
    progress_clock_ = now, progress_steps_ = state.step;
    return;
  }
  const double elapsed = std::chrono::duration<double>(now - progress_clock_).count();
  if (elapsed < (progress_tty ? 0.5 : 60.0)) return;
  const double rate = (state.step - progress_steps_) / elapsed;
  progress_clock_ = now, progress_steps_ = state.step;
  const long long left = progress_remaining ? progress_remaining() : left_in_call;
  const std::string extra = progress_extra ? progress_extra() : "";
  std::fprintf(stderr,
               progress_tty ? "\r%s step %lld  t = %.6g s%s  %.0f steps/s  %.0f s left   "
                            : "progress: %s step %lld  t = %.6g s%s  %.0f steps/s  %.0f s left\n",
               label.c_str(), static_cast<long long>(state.step), state.time, extra.c_str(), rate,
               left / std::max(rate, 1e-9));
  std::fflush(stderr);
}

void Simulation::finish() {
  if (progress && progress_tty) std::fprintf(stderr, "\r%100s\r", "");
  // The last steps since a guard check are checked before anything is written.
  if (started_) check_health(true);
  for (auto& o : observables) o->finish(*this);
  if (!output_dir.empty()) write_state_file(state, output_dir + "/final_state.json");
}

double Simulation::quantity_total(std::string_view name) const {
  std::vector<Quantity> q;
  for (const auto& f : forces) f->quantities(q);
  double sum = 0;
  for (const auto& [n, v] : q)
    if (name == n) sum += v;
  return sum;
}

double Simulation::quantity_least(std::string_view name) const {
  std::vector<Quantity> q;
  for (const auto& f : forces) f->quantities(q);
  double least = INFINITY;
  for (const auto& [n, v] : q)
    if (name == n) least = std::min(least, v);
  return least;
}

std::string Simulation::performance_line(long long steps, double seconds) const {
  const double sps = steps / std::max(seconds, 1e-12);
  std::string line = fmt::format(
      "performance: {} steps in {:.3f} s: {:.4g} steps/s, {:.4g} node-steps/s, {:.4g} simulated "
      "s per wall hour, threads={}",
      steps, seconds, sps, sps * state.node_count(), sps * dt() * 3600, pool.size());
  // The parts are timed on their own (the first force evaluation before the loop included), so
  // the loop's total can fall short of their sum on a tiny run: integration never below zero.
  const double parts = timing_.forces + timing_.observables + timing_.guard + timing_.post_step;
  const double total = std::max({timing_.total, parts, 1e-12});
  line += fmt::format(" | time: forces {:.1f}%", 100 * timing_.forces / total);
  // A run of ring-wise forces evaluated in one pass is timed as one: "(a+b x%)".
  for (std::size_t i = 0; i < forces.size() && i < timing_.per_force.size();) {
    const std::size_t end =
        group_end_.size() == forces.size() && group_end_[i] > i ? group_end_[i] : i + 1;
    std::string names = forces[i]->type;
    for (std::size_t j = i + 1; j < end; ++j) names += "+" + forces[j]->type;
    line += fmt::format(" ({} {:.1f}%)", names, 100 * timing_.per_force[i] / total);
    i = end;
  }
  if (!post_steps.empty()) line += fmt::format(", post-step {:.1f}%", 100 * timing_.post_step / total);
  line += fmt::format(", integration {:.1f}%, observables {:.1f}%, guard {:.1f}%",
                      100 * (total - timing_.forces - timing_.observables - timing_.guard - timing_.post_step) / total,
                      100 * timing_.observables / total, 100 * timing_.guard / total);
  return line;
}

}  // namespace dysmal
