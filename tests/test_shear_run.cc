// The shear driver end to end through its CLI: a tiny sweep writes every documented output; the
// holds' lengths; every example passes --check; a fast shear is run clean or stopped; overwrite;
// a relaxation that does not settle. Checkpoints, resumes and perturbed starts:
// test_shear_resume.cc.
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
