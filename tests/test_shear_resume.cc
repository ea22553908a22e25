// The shear driver's checkpoints through its CLI: N steps straight equal N/2 steps, checkpoint,
// resume, N/2 steps, bit for bit (at 1 and 2 threads, with a preset, with break-up); damaged
// checkpoints are refused; --perturb and --keep-previous-checkpoint.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/Checkpoint.h"
#include "engine/Geometry.h"
#include "engine/Output.h"
#include "tests/Helpers.h"
#include "tests/ShearRunHelpers.h"

using namespace dysmal;
using namespace dysmal::testing::shear_run;
namespace fs = std::filesystem;

TEST_CASE("checkpoint and resume reproduce the straight run bit for bit") {
  const std::string dir = testing::fresh_dir("shear_resume");
  const std::string config = write_config(dir, tiny_sweep());
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                               "/straight") == 0);
  // Stop in the middle of the second rate's averaging window, then continue.
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                               "/split --stop-at-step 5500") == 0);
  CHECK_FALSE(fs::exists(dir + "/split/final_state.json"));
  REQUIRE(testing::run_command(shear_exe() + " --resume " + dir + "/split") == 0);
  const json a = json::parse(read_text(dir + "/straight/final_state.json"));
  const json b = json::parse(read_text(dir + "/split/final_state.json"));
  CHECK(a["step"] == b["step"]);
  CHECK(a["bubbles"] == b["bubbles"]);  // every coordinate and velocity, exactly
  CHECK(read_text(dir + "/straight/summary.csv") == read_text(dir + "/split/summary.csv"));
  CHECK(read_text(dir + "/straight/wall_stress.csv") == read_text(dir + "/split/wall_stress.csv"));
  CHECK(read_text(dir + "/straight/velocity_profile.csv") ==
        read_text(dir + "/split/velocity_profile.csv"));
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
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                               "/straight") == 0);
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                               "/split --stop-at-step 5500") == 0);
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
  REQUIRE(testing::run_command(shear_exe() + " --config " + config + " --out " + dir +
                               "/run --stop-at-step 3000") == 0);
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
