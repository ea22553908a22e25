// The shear driver: see ShearDriver.h and docs/shear.md.
#include "studies/shear/ShearDriver.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/Geometry.h"
#include "engine/Lifecycle.h"
#include "engine/Output.h"
#include "engine/Registry.h"

namespace dysmal {

ShearProtocol read_protocol(Params p) {
  ShearProtocol pr;
  if (p.has("rates") && p.raw("rates").is_array()) {
    pr.rates = p.reals("rates", std::nullopt, 0, Bound::positive());
    if (pr.rates.empty()) p.fail("rates", "the list of wall shear rates is empty");
  } else {
    Params r = p.object("rates");
    const double from = r.real("from", 116.0, Bound::positive());
    const double to = r.real("to", 1.16, Bound::positive());
    const double per_decade = r.real("per_decade", 10.0, {0.0, 1000.0, true, false});
    r.finish();
    const long long n = std::llround(std::abs(std::log10(from / to)) * per_decade);
    if (n > 10000)
      p.fail("rates", fmt::format("{} rates from {:g} to {:g} 1/s: more than the limit of 10000",
                                  n + 1, from, to));
    const double sign = to < from ? -1 : 1;
    for (long long k = 0; k <= n; ++k)
      pr.rates.push_back(from * std::pow(10.0, sign * k / per_decade));
  }
  if (p.has("hold") && p.has("hold_strain"))
    p.fail("hold_strain", "give either hold (s) or hold_strain (wall strain per rate), not both");
  if (p.has("holds") && (p.has("hold") || p.has("hold_strain")))
    p.fail("holds", "give one of holds (a list, s per rate), hold (s) or hold_strain, not two");
  if (p.has("holds")) {
    pr.holds = p.reals("holds", std::nullopt, 0, Bound::positive());
    if (pr.holds.size() != pr.rates.size())
      p.fail("holds", fmt::format("{} holds for {} rates: give one hold per rate", pr.holds.size(),
                                  pr.rates.size()));
    for (const char* k : {"hold_min", "hold_max"})
      if (p.has(k))
        p.fail(k, "a floor or cap on the hold goes with hold_strain (a hold set by strain)");
  } else if (p.has("hold_strain")) {
    pr.hold_strain = p.real("hold_strain", std::nullopt, Bound::positive());
    pr.hold_min = p.real("hold_min", 0.0, Bound::non_negative());
    pr.hold_max = p.real("hold_max", 0.0, Bound::non_negative());
    if (pr.hold_min > 0 && pr.hold_max > 0 && pr.hold_max < pr.hold_min)
      p.fail("hold_max", fmt::format("the cap {:g} s is below the floor hold_min = {:g} s",
                                     pr.hold_max, pr.hold_min));
  } else {
    for (const char* k : {"hold_min", "hold_max"})
      if (p.has(k))
        p.fail(k, "a floor or cap on the hold goes with hold_strain (a hold set by strain)");
    pr.hold = p.real("hold", 2.0, Bound::positive());
  }
  pr.transient = p.real("transient", 0.25, {0.0, 1.0, false, true});
  pr.checkpoint_every = p.real("checkpoint_every", 0.1, Bound::non_negative());
  p.finish();
  return pr;
}

ShearDriver::ShearDriver(Simulation& sim, ShearProtocol protocol)
    : sim_(sim), protocol_(std::move(protocol)) {}

long long ShearDriver::steps_per_hold(std::size_t i) const {
  return std::llround(protocol_.hold_for(i) / sim_.dt());
}

void ShearDriver::set_rate(double rate) {
  auto& w = sim_.state.walls;
  const double u = rate * (w[1].y - w[0].y);
  w[0].velocity_x = -0.5 * u;
  w[1].velocity_x = 0.5 * u;
}

void ShearDriver::run() {
  if (!sim_.started()) sim_.start();
  sim_.start_observables();
  run_from(0, 0, false);
}

void ShearDriver::resume(const json& d) {
  summary_.clear();
  for (const auto& row : d.at("summary")) {
    std::vector<std::pair<std::string, double>> r;
    for (const auto& kv : row)
      r.emplace_back(kv[0].get<std::string>(), kv[1].is_number() ? kv[1].get<double>() : NAN);
    summary_.push_back(r);
  }
  write_summary();  // a resumed run whose summary.csv went missing (a workflow removes a failed
                    // job's outputs)
  run_from(d.at("rate_index").get<std::size_t>(), d.at("done").get<long long>(),
           d.at("averaging").get<bool>());
}

json ShearDriver::driver_state(std::size_t rate_index, long long done) const {
  json rows = json::array();
  for (const auto& r : summary_) {
    json row = json::array();
    for (const auto& [k, v] : r) row.push_back({k, v});
    rows.push_back(row);
  }
  return {{"program", "shear"},
          {"rate_index", rate_index},
          {"done", done},
          {"averaging", sim_.averaging},
          {"summary", rows}};
}

void ShearDriver::save(std::size_t rate_index, long long done) {
  if (sim_.output_dir.empty()) return;
  write_run_checkpoint(sim_, driver_state(rate_index, done), checkpoint_path(), keep_previous_);
}

void ShearDriver::run_from(std::size_t rate_index, long long done, bool averaging) {
  const long long ckpt =
      protocol_.checkpoint_every > 0
          ? std::max<long long>(1, std::llround(protocol_.checkpoint_every / sim_.dt()))
          : 0;
  sim_.averaging = averaging;
  for (std::size_t i = rate_index; i < protocol_.rates.size(); ++i) {
    const double rate = protocol_.rates[i];
    const long long hold = steps_per_hold(i);
    const long long transient = std::llround(protocol_.transient * hold);
    set_rate(rate);
    const double hold_start = sim_.state.time - done * sim_.dt();
    sim_.progress_extra = [this, rate, hold_start] {
      return fmt::format("  strain {:.3g}", rate * (sim_.state.time - hold_start));
    };
    long long end_step = sim_.state.step - done;
    for (std::size_t k = i; k < protocol_.rates.size(); ++k) end_step += steps_per_hold(k);
    sim_.progress_remaining = [this, end_step] { return end_step - sim_.state.step; };
    if (done == 0) {
      for (auto& o : sim_.observables) o->begin_window();
      sim_.averaging = false;
      spdlog::info("rate {}/{}: wall shear rate {:.4g} 1/s for {:g} s ({} steps, strain {:.3g})",
                   i + 1, protocol_.rates.size(), rate, protocol_.hold_for(i), hold,
                   rate * protocol_.hold_for(i));
    }
    // The hold in two pieces, the transient and then the window, through the engine's run:
    // checkpoints on the multiples of ckpt (and at the window's start when it falls on one), at a
    // stop step and at a stop signal; the hold's end saves after its window closes, below.
    const long long start = sim_.state.step - done;
    CheckpointPolicy policy;
    policy.path = sim_.output_dir.empty() ? "" : checkpoint_path();
    policy.every = ckpt, policy.stop_at_step = stop_step_, policy.keep_previous = keep_previous_;
    policy.at_end = false;
    policy.label = fmt::format("rate {}/{} ({:.3g} 1/s)", i + 1, protocol_.rates.size(), rate);
    auto state = [this, i, start] { return driver_state(i, sim_.state.step - start); };
    RunEnd end = RunEnd::kFinished;
    if (done < transient) {
      sim_.averaging = false;
      end = run_to_step(sim_, start + transient, policy, state);
      if (end == RunEnd::kFinished) {
        sim_.averaging = true;
        if (ckpt && sim_.state.step % ckpt == 0 && transient < hold) save(i, transient);
      }
    }
    sim_.averaging = true;
    if (end == RunEnd::kFinished) end = run_to_step(sim_, start + hold, policy, state);
    if (end != RunEnd::kFinished) {
      if (end == RunEnd::kSignal) stop_signal_ = *sim_.stop_flag;
      stopped_early_ = true;
      return;
    }
    close_window(i);
    done = 0;
    save(i + 1, 0);
  }
  sim_.averaging = false;
}

void ShearDriver::close_window(std::size_t i) {
  // The row is the rate, then every observable's window results in pipeline order (each names
  // its own columns, dimensionless ones included), then the hold's end time.
  const double rate = protocol_.rates[i];
  std::vector<std::pair<std::string, double>> row = {{"wall_shear_rate", rate}};
  std::string brief;
  for (const auto& o : sim_.observables) {
    const auto results = o->window_results();
    for (const auto& kv : results) row.push_back(kv);
    if (!results.empty()) brief += fmt::format(", {} {:.4g}", results[0].first, results[0].second);
  }
  row.push_back({"hold_end_time", sim_.state.time});
  summary_.push_back(row);
  for (auto& o : sim_.observables) o->end_window(sim_, rate);
  write_summary();
  spdlog::info("rate {:.4g} 1/s{}", rate, brief);
}

void ShearDriver::write_summary() const {
  if (sim_.output_dir.empty() || summary_.empty()) return;
  std::string text = fmt::format("# dysmal summary pipeline_hash={}\n", sim_.pipeline_hash);
  for (std::size_t k = 0; k < summary_[0].size(); ++k)
    text += (k ? "," : "") + summary_[0][k].first;
  text += "\n";
  for (const auto& row : summary_) {
    for (std::size_t k = 0; k < row.size(); ++k)
      text += fmt::format("{}{:.10g}", k ? "," : "", row[k].second);
    text += "\n";
  }
  write_file_atomic(sim_.output_dir + "/summary.csv", text);
}

}  // namespace dysmal
