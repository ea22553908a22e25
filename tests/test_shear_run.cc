// The shear driver end to end through its CLI: a tiny sweep writes every documented output;
// N steps straight equal N/2 steps, checkpoint, resume, N/2 steps, bit for bit; damaged
// checkpoints are refused; every example passes --check.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/Checkpoint.h"
#include "engine/Geometry.h"
#include "engine/Output.h"
#include "tests/Helpers.h"

using namespace dysmal;
namespace fs = std::filesystem;

namespace {
std::string shear_exe() { return std::string(DYSMAL_SHEAR_PATH); }

json tiny_sweep() {
  return {{"scene", {{"box", {{"periodic_x", true}, {"length_x", 8e-3}, {"walls", true}, {"height_y", 6e-3}}},
                     {"foam", {{"count", 12}, {"packing_fraction", 0.85}, {"nodes", 24}, {"seed", 3}}}}},
          {"forces", {{{"type", "surface_tension"}}, {{"type", "ideal_gas_pressure"}},
                      {{"type", "segment_contact"}}, {{"type", "wall_contact"}}}},
          {"integrator", {{"type", "euler"}, {"dt", 1e-6}}},
          {"protocol", {{"rates", {20.0, 5.0}}, {"hold", 0.004}, {"transient", 0.25}, {"checkpoint_every", 0.001}}},
          {"foam_relaxation", {{"ramp", 0.01}, {"settle", 0.05}}},
          {"observables", {{{"type", "wall_stress"}, {"every", 50}},
                           {{"type", "velocity_profile"}, {"every", 50}, {"bins", 6}},
                           {{"type", "deformation"}, {"every", 50}},
                           {{"type", "snapshots"}, {"every", 2000}}}}};
}

std::string write_config(const std::string& dir, const json& c) {
  fs::create_directories(dir);
  const std::string path = dir + "/tiny.json";
  std::ofstream(path) << c.dump(1);
  return path;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

// The hold_end_time column of a summary.csv, one value per rate.
std::vector<double> hold_ends(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  const auto columns = split_csv(line);
  const auto end = std::find(columns.begin(), columns.end(), "hold_end_time") - columns.begin();
  std::vector<double> ends;
  while (std::getline(in, line)) ends.push_back(std::stod(split_csv(line).at(end)));
  return ends;
}

std::string header_of(const std::string& path) {  // the column line after the provenance line
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  return line;
}
}  // namespace

TEST_CASE("a tiny sweep through the CLI writes every output with the documented columns") {
  const std::string dir = testing::fresh_dir("shear_e2e");
  const std::string config = write_config(dir, tiny_sweep());
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir + "/run") == 0);
  const std::string run = dir + "/run/";
  const std::string summary = header_of(run + "summary.csv");
  // The rate, then each observable's results in pipeline order (here the shear study's defaults:
  // wall_stress, velocity_profile, deformation, layering, health), then the hold's end.
  CHECK(summary.rfind("wall_shear_rate,shear_stress,shear_stress_std,stress_dimless,", 0) == 0);
  for (const char* column :
       {",foam_shear_rate,", ",capillary_number,", ",deformation,", ",nematic_order,", ",power_in,",
        ",power_dissipated,", ",hold_end_time"})
    CHECK(summary.find(column) != std::string::npos);
  // Two rates: two data rows.
  const std::string text = read_text(run + "summary.csv");
  CHECK(std::count(text.begin(), text.end(), '\n') == 4);
  {
    // The dimensionless columns (spec 6), recomputed here from the run's own files: <d> from the
    // final state's nominal radii, sigma and mu from pipeline.json. Written with 10 digits.
    const json state = json::parse(read_text(run + "final_state.json"));
    const json materials = json::parse(read_text(run + "pipeline.json"))["materials"];
    double d = 0;
    for (const auto& b : state["bubbles"])
      d += 2 * b["nominal_radius"].get<double>() / double(state["bubbles"].size());
    const double sigma = materials["surface_tension"], mu = materials["viscosity"];
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);
    std::getline(lines, line);
    const auto names = split_csv(line);
    auto col = [&](const std::vector<std::string>& v, const char* name) {
      return std::stod(v.at(std::find(names.begin(), names.end(), name) - names.begin()));
    };
    int rows = 0;
    while (std::getline(lines, line)) {
      const auto v = split_csv(line);
      const double tau = col(v, "shear_stress"), rate = col(v, "foam_shear_rate");
      CHECK(std::abs(col(v, "stress_dimless") - tau * d / sigma) <=
            3e-9 * tau * d / sigma);  // two 10-digit roundings
      CHECK(std::abs(col(v, "capillary_number") - mu * rate * d / sigma) <=
            3e-9 * std::abs(mu * rate * d / sigma));
      ++rows;
    }
    CHECK(rows == 2);
  }
  CHECK(read_text(run + "summary.csv").rfind("# dysmal summary pipeline_hash=", 0) == 0);
  CHECK(header_of(run + "wall_stress.csv").rfind("step,time,stress_bottom,stress_top,stress_mean", 0) == 0);
  CHECK(header_of(run + "velocity_profile.csv") == "wall_shear_rate,y,vx_mean,samples");
  CHECK(header_of(run + "layering.csv") == "wall_shear_rate,y,fraction");
  CHECK(header_of(run + "deformation.csv") == "step,time,deformation,nematic_order,mean_orientation,roughness");
  CHECK(header_of(run + "health.csv").rfind("step,time,area_drift,min_film_bubble", 0) == 0);
  CHECK(header_of(run + "foam_shear_rate.csv") == "step,time,foam_shear_rate");
  for (const char* f : {"pipeline.json", "final_state.json", "relaxed_state.json", "checkpoint.dat", "snapshots.pvd"})
    CHECK_MESSAGE(fs::exists(run + f), f);
  const std::string pvd = read_text(run + "snapshots.pvd");
  CHECK(pvd.find("<DataSet timestep=") != std::string::npos);
  CHECK(fs::exists(run + "snapshots/snap_0000004000.vtp"));
  const std::string vtp = read_text(run + "snapshots/snap_0000004000.vtp");
  CHECK(vtp.find("NumberOfPolys=\"12\"") != std::string::npos);
  CHECK(vtp.find("NumberOfLines=\"2\"") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("hold_strain holds each rate for the same wall strain and excludes hold") {
  // Rates 20 and 5 1/s for a strain of 0.08: holds of 0.004 and 0.016 s, so the holds end at
  // t = 0.004 and 0.020 s (time restarts at zero after the relaxation).
  json c = tiny_sweep();
  c["protocol"] = {{"rates", {20.0, 5.0}}, {"hold_strain", 0.08}, {"checkpoint_every", 0}};
  const std::string dir = testing::fresh_dir("shear_hold_strain");
  const std::string config = write_config(dir, c);
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir + "/run") == 0);
  const std::vector<double> ends = hold_ends(dir + "/run/summary.csv");
  REQUIRE(ends.size() == 2);
  CHECK(ends[0] == doctest::Approx(0.004).epsilon(1e-9));
  CHECK(ends[1] == doctest::Approx(0.020).epsilon(1e-9));
  c["protocol"]["hold"] = 0.01;
  const std::string both = write_config(dir + "/both", c);
  CHECK(testing::run_command(shear_exe() + " --config " + both + " --out " + dir + "/both/run") == 2);
  fs::remove_all(dir);
}

TEST_CASE(
    "holds gives each rate its own hold - snapshots at_hold_ends takes one at the end of each "
    "listed hold") {
  // Three rates held 0.003, 0.001 and 0.002 s: the holds end at t = 0.003, 0.004 and 0.006 s;
  // snapshots only at the ends of the 20 and 5 1/s holds: two, at steps 3000 and 6000.
  json c = tiny_sweep();
  c["protocol"] = {
      {"rates", {20.0, 10.0, 5.0}}, {"holds", {0.003, 0.001, 0.002}}, {"checkpoint_every", 0}};
  c["observables"][3] = {{"type", "snapshots"}, {"every", 0}, {"at_hold_ends", {20.0, 5.0}}};
  const std::string dir = testing::fresh_dir("shear_holds");
  const std::string config = write_config(dir, c);
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir + "/run") ==
          0);
  const std::vector<double> ends = hold_ends(dir + "/run/summary.csv");
  REQUIRE(ends.size() == 3);
  CHECK(ends[0] == doctest::Approx(0.003).epsilon(1e-9));
  CHECK(ends[1] == doctest::Approx(0.004).epsilon(1e-9));
  CHECK(ends[2] == doctest::Approx(0.006).epsilon(1e-9));
  std::vector<std::string> snaps;
  for (const auto& e : fs::directory_iterator(dir + "/run/snapshots"))
    snaps.push_back(e.path().filename().string());
  std::sort(snaps.begin(), snaps.end());
  REQUIRE(snaps.size() == 2);
  CHECK(snaps[0] == "snap_0000003000.vtp");
  CHECK(snaps[1] == "snap_0000006000.vtp");
  // A list of the wrong length, or beside hold, is refused before any work (exit 2).
  c["protocol"]["holds"] = {0.003, 0.001};
  CHECK(testing::run_command(shear_exe() + " --config " + write_config(dir + "/short", c) +
                             " --out " + dir + "/short/run") == 2);
  c["protocol"]["holds"] = {0.003, 0.001, 0.002};
  c["protocol"]["hold"] = 0.01;
  CHECK(testing::run_command(shear_exe() + " --config " + write_config(dir + "/both", c) +
                             " --out " + dir + "/both/run") == 2);
  fs::remove_all(dir);
}

TEST_CASE("checkpoint and resume reproduce the straight run bit for bit") {
  const std::string dir = testing::fresh_dir("shear_resume");
  const std::string config = write_config(dir, tiny_sweep());
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir + "/straight") == 0);
  // Stop in the middle of the second rate's averaging window, then continue.
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir + "/split --stop-at-step 5500") == 0);
  CHECK_FALSE(fs::exists(dir + "/split/final_state.json"));
  REQUIRE(testing::run_command(shear_exe() + " --resume " + dir + "/split") == 0);
  const json a = json::parse(read_text(dir + "/straight/final_state.json"));
  const json b = json::parse(read_text(dir + "/split/final_state.json"));
  CHECK(a["step"] == b["step"]);
  CHECK(a["bubbles"] == b["bubbles"]);  // every coordinate and velocity, exactly
  CHECK(read_text(dir + "/straight/summary.csv") == read_text(dir + "/split/summary.csv"));
  CHECK(read_text(dir + "/straight/wall_stress.csv") == read_text(dir + "/split/wall_stress.csv"));
  CHECK(read_text(dir + "/straight/velocity_profile.csv") == read_text(dir + "/split/velocity_profile.csv"));
  // The finished run has nothing left to resume, and says so (exit 2) instead of "rate 4/3".
  CHECK(testing::run_command(shear_exe() + " --resume " + dir + "/split") == 2);
  // Killed after its last checkpoint but before its final state (summary.csv is written,
  // atomically, as each rate closes): --resume writes it, the same as the straight run's.
  fs::remove(dir + "/split/final_state.json");
  REQUIRE(testing::run_command(shear_exe() + " --resume " + dir + "/split") == 0);
  CHECK(read_text(dir + "/straight/final_state.json") ==
        read_text(dir + "/split/final_state.json"));
  CHECK(read_text(dir + "/straight/summary.csv") == read_text(dir + "/split/summary.csv"));
  CHECK(read_text(dir + "/straight/wall_stress.csv") == read_text(dir + "/split/wall_stress.csv"));
  fs::remove_all(dir);
}

TEST_CASE(
    "a run of a preset pipeline resumes (its pipeline.json records the preset's values as its "
    "own)") {
  // Found by the study workflow's SLURM test: the resumed pipeline's preset record ("already in
  // the pipeline" instead of "set") changed the pipeline hash, and every resume was refused.
  const std::string dir = testing::fresh_dir("shear_resume_preset");
  json c = tiny_sweep();
  c.erase("integrator");
  c["preset"] = "fast";
  c["protocol"]["hold"] = 0.008;  // 4000 steps at the preset's dt = 2 us
  const std::string config = write_config(dir, c);
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                               "/straight") == 0);
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                               "/split --stop-at-step 5000") == 0);
  REQUIRE(testing::run_command(shear_exe() + " --resume " + dir + "/split") == 0);
  CHECK(read_text(dir + "/straight/summary.csv") == read_text(dir + "/split/summary.csv"));
  CHECK(read_text(dir + "/straight/final_state.json") ==
        read_text(dir + "/split/final_state.json"));
  fs::remove_all(dir);
}

TEST_CASE("checkpoint and resume reproduce the straight run bit for bit at 2 threads") {
  // The contact loops split their work by fixed node ranges, not by the length of a neighbour
  // list that a restart rebuilds at another moment, so 2 threads reproduce themselves too. (The
  // difference issue 12 reported was not reproduced with this session's builds, before or after
  // that change: tiny sweep stopped at 3000, 5500, 7000, 9000 steps; a 48-bubble foam, film law
  // and eq4. This test keeps the identity.)
  const std::string dir = testing::fresh_dir("shear_resume2");
  json c = tiny_sweep();
  c["threads"] = 2;
  const std::string config = write_config(dir, c);
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir + "/straight") == 0);
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir + "/split --stop-at-step 5500") == 0);
  REQUIRE(testing::run_command(shear_exe() + " --resume " + dir + "/split") == 0);
  const json a = json::parse(read_text(dir + "/straight/final_state.json"));
  const json b = json::parse(read_text(dir + "/split/final_state.json"));
  CHECK(a["bubbles"] == b["bubbles"]);
  CHECK(read_text(dir + "/straight/summary.csv") == read_text(dir + "/split/summary.csv"));
  CHECK(read_text(dir + "/straight/wall_stress.csv") == read_text(dir + "/split/wall_stress.csv"));
  fs::remove_all(dir);
}

TEST_CASE("a corrupted or truncated checkpoint is refused with a clear message") {
  const std::string dir = testing::fresh_dir("shear_corrupt");
  const std::string config = write_config(dir, tiny_sweep());
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir + "/run --stop-at-step 3000") == 0);
  const std::string path = dir + "/run/checkpoint.dat";
  const std::string good = read_text(path);
  CHECK_NOTHROW(read_checkpoint(path));
  std::string bad = good;
  bad[bad.size() / 2] = bad[bad.size() / 2] == '1' ? '2' : '1';
  std::ofstream(path, std::ios::binary) << bad;
  CHECK_THROWS_WITH(read_checkpoint(path), doctest::Contains("is corrupt: checksum"));
  CHECK(testing::run_command(shear_exe() + " --resume " + dir + "/run") == 2);
  std::ofstream(path, std::ios::binary) << good.substr(0, good.size() - 100);
  CHECK_THROWS_WITH(read_checkpoint(path), doctest::Contains("is truncated"));
  CHECK(testing::run_command(shear_exe() + " --resume " + dir + "/run") == 2);
  fs::remove_all(dir);
}

TEST_CASE("every example pipeline passes --check") {
  int checked = 0;
  for (const std::string sub : {"", "/runs", "/breakup", "/breakup_control", "/polydisperse"}) {
    const std::string folder = std::string(DYSMAL_SOURCE_DIR) + "/examples" + sub;
    if (!fs::exists(folder)) continue;
    for (const auto& e : fs::directory_iterator(folder)) {
      if (e.path().extension() != ".json") continue;
      const bool shear = read_text(e.path().string()).find("\"protocol\"") != std::string::npos;
      const std::string exe = shear ? shear_exe() : std::string(DYSMAL_RUN_PATH);
      CHECK_MESSAGE(testing::run_command(exe + " --check --config " + e.path().string()) == 0, e.path().string());
      ++checked;
    }
  }
  CHECK(checked >= 3);
}

TEST_CASE("a sheared pack at 1000 1/s for 3 ms: runs clean or is stopped and never passes bad states") {
  const std::string dir = testing::fresh_dir("shear_1000");
  json c = tiny_sweep();
  c["protocol"] = {{"rates", {1000.0}}, {"hold", 0.003}, {"checkpoint_every", 0}};
  c["guard"] = {{"every", 1}, {"intersection_every", 10}};
  const std::string config = write_config(dir, c);
  const int rc = testing::run_command(shear_exe() + " --config " + config + " --out " + dir + "/run");
  MESSAGE("exit status " << rc);
  REQUIRE((rc == 0 || rc == 3));
  // Whatever ended the run, the state it leaves is checked here independently of the guard:
  // finite, positive areas, no bubble crossing itself or another (brute force, minimum image).
  const std::string file = dir + (rc == 0 ? "/run/final_state.json" : "/run/last_valid_state.json");
  State s;
  s.box.periodic_x = true;
  s.box.length_x = 8e-3;
  state_from_json(json::parse(read_text(file)), s, file);
  for (double x : s.nodes.x) REQUIRE(std::isfinite(x));
  int crossings = 0;
  for (std::size_t b = 0; b < s.bubble_count(); ++b) {
    CHECK(bubble_area(s, int(b)) > 0);
    CHECK_FALSE(bubble_self_intersection(s, int(b)).has_value());
  }
  auto at = [&](int i) { return Vec2{s.nodes.x[i], s.nodes.y[i]}; };
  auto next = [&](int i) {
    const int b = s.nodes.bubble[i];
    return s.bubbles.first[b] + (i - s.bubbles.first[b] + 1) % s.bubbles.count[b];
  };
  for (int i = 0; i < int(s.node_count()); ++i)
    for (int j = i + 1; j < int(s.node_count()); ++j) {
      if (s.nodes.bubble[i] == s.nodes.bubble[j]) continue;
      const double shift = s.box.wrap_dx(s.nodes.x[j] - s.nodes.x[i]) - (s.nodes.x[j] - s.nodes.x[i]);
      Vec2 q0 = at(j), q1 = at(next(j));
      q0.x += shift, q1.x += shift;
      crossings += segments_intersect(at(i), at(next(i)), q0, q1);
    }
  CHECK(crossings == 0);
  fs::remove_all(dir);
}

TEST_CASE("overwrite removes the previous run's outputs and keeps other files - resume refuses a finished run") {
  const std::string dir = testing::fresh_dir("overwrite");
  std::filesystem::create_directories(dir);
  const std::string config = std::string(DYSMAL_SOURCE_DIR) + "/examples/single_bubble.json";
  const std::string run = std::string(DYSMAL_RUN_PATH) + " --config " + config + " --out " + dir;
  REQUIRE(testing::run_command(run + " --set 'run={\"steps\": 20}'") == 0);
  std::ofstream(dir + "/stale_observable.csv") << "x\n";
  std::ofstream(dir + "/my_notes.txt") << "keep\n";
  std::ofstream(dir + "/my_pipeline.json") << "{}\n";
  REQUIRE(testing::run_command(run + " --overwrite --set 'run={\"steps\": 20}'") == 0);
  CHECK_FALSE(std::filesystem::exists(dir + "/stale_observable.csv"));
  CHECK(std::filesystem::exists(dir + "/my_notes.txt"));
  CHECK(std::filesystem::exists(dir + "/my_pipeline.json"));
  CHECK(std::filesystem::exists(dir + "/final_state.json"));
  // A directory without a checkpoint cannot be resumed, and says so.
  CHECK(testing::run_command(std::string(DYSMAL_SHEAR_PATH) + " --resume " + dir) == 2);
  std::filesystem::remove_all(dir);
}

TEST_CASE(
    "a sweep whose bubbles break resumes bit for bit (swirl.csv too), and health.csv counts the "
    "bubbles") {
  // The tiny sweep at 200 and 100 1/s with break-up at an outline stress of 1.5 Pa: 12 bubbles
  // become 24 over the first rate (measured), the splits between 1149 and 2299 steps. Stopped at
  // step 1800 (after 8 splits, some daughters inside their cooldown, whose birth times the
  // checkpoint must carry) and resumed: every output equals the straight run's.
  json c = tiny_sweep();
  c["protocol"]["rates"] = {200.0, 100.0};
  c["post_step"] = {{{"type", "redistribute"}},
                    {{"type", "breakup"},
                     {"criterion", "stress"},
                     {"critical_stress", 1.5},
                     {"check_every", 50}}};
  c["observables"].push_back({{"type", "health"}, {"every", 50}});
  // The swirl observable too: its D2min reference positions cross the checkpoint and the splits.
  c["observables"].push_back({{"type", "swirl"}, {"every", 50}, {"lag", 4}});
  const std::string dir = testing::fresh_dir("shear_breakup");
  const std::string config = write_config(dir, c);
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                               "/straight") == 0);
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                               "/split --stop-at-step 1800") == 0);
  REQUIRE(testing::run_command(shear_exe() + " --resume " + dir + "/split") == 0);
  const json a = json::parse(read_text(dir + "/straight/final_state.json"));
  CHECK(a["bubbles"].size() > 12);
  CHECK(fs::file_size(dir + "/straight/swirl.csv") >
        1000);  // written, so the comparison below means something
  for (const char* f : {"final_state.json", "summary.csv", "wall_stress.csv", "health.csv",
                        "deformation.csv", "velocity_profile.csv", "swirl.csv"})
    CHECK_MESSAGE(read_text(dir + "/straight/" + f) == read_text(dir + "/split/" + f), f);
  // health.csv's last two columns: the bubbles and nodes at each sample, from 12 up.
  std::ifstream in(dir + "/straight/health.csv");
  std::string line;
  std::getline(in, line), std::getline(in, line);
  const auto columns = split_csv(line);
  REQUIRE(columns.size() >= 2);
  CHECK(columns[columns.size() - 2] == "bubbles");
  CHECK(columns.back() == "nodes");
  double first = -1, last = -1;
  while (std::getline(in, line)) {
    const double n = std::stod(split_csv(line).at(columns.size() - 2));
    if (first < 0) first = n;
    CHECK(n >= last);  // no coalescence: the count only grows
    last = n;
  }
  CHECK(first == 12);
  CHECK(last == double(a["bubbles"].size()));
  fs::remove_all(dir);
}

TEST_CASE("perturb_node_positions moves every node by at most its size, the same way for a seed") {
  LoadedPipeline lp = testing::load(testing::single_bubble(40));
  State& s = lp.sim->state;
  const State before = s;
  const std::uint64_t v = s.version;
  const double size = 1e-9;
  const double largest = perturb_node_positions(s, 7, size);
  double most = 0, least = 1;
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    const double d = length(s.nodes.x[i] - before.nodes.x[i], s.nodes.y[i] - before.nodes.y[i]);
    most = std::max(most, d), least = std::min(least, d);
  }
  // Uniform in the disc: no node beyond the size (to the rounding of positions near 1e-3 m,
  // 1e-19 m), every node moved (a zero draw has probability 2^-53 per node), and the largest
  // displacement as reported.
  CHECK(most <= size * (1 + 1e-6));
  CHECK(least > 0);
  CHECK(std::abs(most - largest) < 1e-15);
  CHECK(s.version == v + 1);  // moved outside the integrator: position caches rebuild
  State again = before, other = before;
  perturb_node_positions(again, 7, size);
  perturb_node_positions(other, 8, size);
  CHECK(again.nodes.x == s.nodes.x);
  CHECK(again.nodes.y == s.nodes.y);
  CHECK(other.nodes.x != s.nodes.x);
}

TEST_CASE("--perturb starts or resumes a sweep on a neighbouring trajectory and records it") {
  const std::string dir = testing::fresh_dir("shear_perturb");
  const std::string config = write_config(dir, tiny_sweep());
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir + "/plain") ==
          0);
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                               "/p --perturb 1") == 0);
  // The perturbed run differs from the plain one, and says where it was perturbed.
  CHECK(read_text(dir + "/plain/final_state.json") != read_text(dir + "/p/final_state.json"));
  const std::string record = read_text(dir + "/p/perturbations.csv");
  CHECK(record.find("step,time,seed,size,largest\n0,0,1,") != std::string::npos);
  // A resumed run perturbed at its checkpoint: a second row, at the checkpoint's step.
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                               "/r --stop-at-step 5500") == 0);
  REQUIRE(testing::run_command(shear_exe() + " --resume " + dir +
                               "/r --perturb 2 --perturb-size 1e-8") == 0);
  const std::string rows = read_text(dir + "/r/perturbations.csv");
  CHECK(rows.find("\n5500,") != std::string::npos);
  CHECK(rows.find(",2,1e-08,") != std::string::npos);
  // Bad values are refused before any work (exit 2).
  CHECK(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                             "/bad --perturb 0") == 2);
  CHECK(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                             "/bad --perturb 1 --perturb-size 1e-3") == 2);
  CHECK(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                             "/bad --perturb-size 1e-9") == 2);
  CHECK(testing::run_command(shear_exe() + " --config " + config + " --check --perturb 1") == 2);
  CHECK_FALSE(fs::exists(dir + "/bad/pipeline.json"));
  fs::remove_all(dir);
}

TEST_CASE("dysmal-run --perturb: the engine's service, the same record as shear's") {
  const std::string dir = testing::fresh_dir("run_perturb");
  const std::string run = std::string(DYSMAL_RUN_PATH) + " --config " +
                          std::string(DYSMAL_SOURCE_DIR) +
                          "/examples/two_bubbles.json --set 'run={\"steps\": 200}' --out " + dir;
  REQUIRE(testing::run_command(run + "/plain") == 0);
  REQUIRE(testing::run_command(run + "/p --perturb 3 --perturb-size 1e-8") == 0);
  CHECK(read_text(dir + "/plain/final_state.json") != read_text(dir + "/p/final_state.json"));
  const std::string record = read_text(dir + "/p/perturbations.csv");
  CHECK(record.find("step,time,seed,size,largest\n0,0,3,1e-08,") != std::string::npos);
  // Refused before any work, as by shear.
  CHECK(testing::run_command(run + "/bad --perturb 0") == 2);
  CHECK(testing::run_command(run + "/bad --perturb-size 1e-9") == 2);
  CHECK_FALSE(fs::exists(dir + "/bad/pipeline.json"));
  fs::remove_all(dir);
}

TEST_CASE(
    "--keep-previous-checkpoint keeps the checkpoint each new one replaces, and a run resumes from "
    "it") {
  const std::string dir = testing::fresh_dir("shear_prev_checkpoint");
  const std::string config = write_config(dir, tiny_sweep());  // a checkpoint every 1000 steps
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                               "/straight") == 0);
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                               "/r --stop-at-step 5500 --keep-previous-checkpoint") == 0);
  REQUIRE(fs::exists(dir + "/r/checkpoint.prev.dat"));
  const auto last = read_checkpoint(dir + "/r/checkpoint.dat");
  const auto prev = read_checkpoint(dir + "/r/checkpoint.prev.dat");
  CHECK(last.at("state").at("step").get<long long>() == 5500);
  CHECK(prev.at("state").at("step").get<long long>() == 5000);  // the one before: every 1000 steps
  // Going back to it, as sweep.sh's retry does, resumes there and ends as the straight run.
  fs::rename(dir + "/r/checkpoint.prev.dat", dir + "/r/checkpoint.dat");
  REQUIRE(testing::run_command(shear_exe() + " --resume " + dir + "/r") == 0);
  CHECK(read_text(dir + "/straight/final_state.json") == read_text(dir + "/r/final_state.json"));
  CHECK(read_text(dir + "/straight/wall_stress.csv") == read_text(dir + "/r/wall_stress.csv"));
  CHECK(read_text(dir + "/straight/summary.csv") == read_text(dir + "/r/summary.csv"));
  fs::remove_all(dir);
}

TEST_CASE(
    "a relaxation that does not settle says where the motion is and writes the state it reached") {
  const std::string dir = testing::fresh_dir("shear_unsettled");
  json c = tiny_sweep();
  // 1 ms of settling cannot bring the kinetic energy under 1e-15 of the surface energy
  c["foam_relaxation"] = {{"ramp", 0.01}, {"settle", 0.001}, {"kinetic_fraction", 1e-15}};
  const std::string config = write_config(dir, c);
  const std::string err = dir + "/stderr.txt";
  const int rc = testing::run_command("sh -c '" + shear_exe() + " --config " + config + " --out " +
                                      dir + "/run --relax-only 2> " + err + "'");
  CHECK(rc != 0);
  const std::string text = read_text(err);
  CHECK(text.find("foam relaxation did not settle") != std::string::npos);
  CHECK(text.find("% of it and the five largest") != std::string::npos);
  CHECK(text.find("unsettled_state.json") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/run/relaxed_state.json"));
  REQUIRE(fs::exists(dir + "/run/unsettled_state.json"));
  // the velocities are kept (a relaxed state's are zeroed): the state shows the motion
  const json state = json::parse(read_text(dir + "/run/unsettled_state.json"));
  double fastest = 0;
  for (const auto& b : state["bubbles"])
    for (std::size_t k = 0; k < b["vx"].size(); ++k)
      fastest = std::max(fastest, std::hypot(b["vx"][k].get<double>(), b["vy"][k].get<double>()));
  CHECK(fastest > 0);
  fs::remove_all(dir);
}
