// The blow-up guard (spec section 7): an unstable run stops with a message naming step, time,
// bubble and dt, writes the last valid state, and the CLI exits non-zero.
#include <doctest/doctest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <random>

#include "engine/Geometry.h"
#include "engine/Output.h"
#include "tests/Helpers.h"

using namespace dysmal;

namespace {
// The breathing mode has omega ~ 1.4e5 1/s (IdealGasPressure::max_frequency); dt = 5e-5 s gives
// omega*dt ~ 7, far past the symplectic limit 2, and a 3 % compressed start excites it.
json unstable(const std::string& dir) {
  json c = testing::single_bubble(16, 0.97e-3);
  c["scene"]["bubbles"][0]["nominal_radius"] = 1e-3;
  c["integrator"]["dt"] = 5e-5;
  c["run"] = {{"steps", 2000}};
  c["guard"] = {{"every", 1}, {"intersection_every", 5}, {"allow_unstable_dt", true}};  // run it to show the guard
  c["output"]["dir"] = dir;
  return c;
}
}  // namespace

TEST_CASE("an unstable run is stopped with a clear message and its last valid state") {
  const std::string dir = testing::fresh_dir("guard");
  auto lp = testing::load(unstable(dir));
  prepare_output_dir(dir, false);
  std::string message;
  try {
    lp.sim->start();
    lp.sim->run_steps(2000);
  } catch (const BlowUp& e) {
    message = e.what();
  }
  REQUIRE(message != "");
  MESSAGE(message);
  CHECK(message.find("run stopped at step") != std::string::npos);
  CHECK(message.find("bubble 0") != std::string::npos);
  CHECK(message.find("dt = 5e-05") != std::string::npos);
  CHECK(message.find("reduce dt") != std::string::npos);
  CHECK(lp.sim->state.step < 2000);
  // The saved state is valid: finite, positive area, not self-intersecting.
  std::ifstream in(dir + "/last_valid_state.json");
  REQUIRE(in);
  State saved;
  state_from_json(json::parse(in), saved, "last_valid_state.json");
  CHECK(saved.step < lp.sim->state.step);
  CHECK(saved.step % 5 == 0);
  for (double x : saved.nodes.x) CHECK(std::isfinite(x));
  CHECK(bubble_area(saved, 0) > 0);
  CHECK_FALSE(bubble_self_intersection(saved, 0).has_value());
  std::filesystem::remove_all(dir);
}

TEST_CASE("dysmal-run exits with status 3 on a blow-up") {
  const std::string dir = testing::fresh_dir("guard_cli");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/unstable.json") << unstable(dir + "/out").dump();
  CHECK(testing::run_command(std::string(DYSMAL_RUN_PATH) + " --config " + dir + "/unstable.json") == 3);
  CHECK(std::filesystem::exists(dir + "/out/last_valid_state.json"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("self-intersection and inverted bubbles are detected") {
  State s;
  // A bow tie: segments 0 and 2 cross.
  s.add_bubble({{0, 0}, {1e-3, 1e-3}, {1e-3, 0}, {0, 1e-3}}, {}, 1e-3, 1);
  CHECK(bubble_self_intersection(s, 0).has_value());
  State t;
  t.add_bubble({{0, 0}, {0, 1e-3}, {1e-3, 1e-3}, {1e-3, 0}}, {}, 1e-3, 1);  // clockwise
  CHECK(bubble_area(t, 0) < 0);
  CHECK_FALSE(bubble_self_intersection(t, 0).has_value());
}

TEST_CASE("a dt well above the stability limit is refused before any work unless allowed") {
  // omega*dt ~ 7 for the breathing mode at dt = 5e-5 s: more than twice the limit of 2.
  json c = testing::single_bubble(20);
  c["integrator"]["dt"] = 5e-5;
  const std::string e = testing::load_error(c);
  CHECK(e.find("integrator.dt") != std::string::npos);
  CHECK(e.find("allow_unstable_dt") != std::string::npos);
  c["guard"] = {{"allow_unstable_dt", true}};
  CHECK(testing::load_error(c).empty());
}

TEST_CASE("run lengths are whole numbers of steps within stated limits") {
  json c = testing::single_bubble(20);
  c["run"] = {{"duration", 1e-300}};
  CHECK(testing::load_error(c).find("run.duration") != std::string::npos);
  c["run"] = {{"duration", 1e300}};
  CHECK(testing::load_error(c).find("1e12") != std::string::npos);
  c["run"] = {{"duration", 1e-5}};
  CHECK(testing::load(c).steps == 10);
  c["run"] = {{"steps", 0}};
  CHECK(testing::load_error(c).find("run.steps") != std::string::npos);
}

TEST_CASE("malformed overrides are refused naming them") {
  json c = testing::single_bubble(20);
  for (const std::string bad : {"integrator.dt.=1", "forces[2.k_e=1", ".integrator.dt=1", "forces[x].k_e=1",
                                "forces]1[.k_e=1", "forces..k_e=1", "forces[99999999999999999999].k_e=1"}) {
    CAPTURE(bad);
    json copy = c;
    CHECK_THROWS_AS(apply_override(copy, bad), ConfigError);
  }
  json copy = c;
  apply_override(copy, "forces[1].type=\"ideal_gas_pressure\"");
  CHECK(copy["forces"][1]["type"] == "ideal_gas_pressure");
}

TEST_CASE("thread counts below 1 and negative stop steps are refused on the command line") {
  const std::string config = std::string(DYSMAL_SOURCE_DIR) + "/examples/shear_small.json";
  CHECK(testing::run_command(std::string(DYSMAL_SHEAR_PATH) + " --config " + config + " --check --threads 0") == 2);
  CHECK(testing::run_command(std::string(DYSMAL_SHEAR_PATH) + " --config " + config + " --check --stop-at-step -1") == 2);
  const std::string bubble = std::string(DYSMAL_SOURCE_DIR) + "/examples/single_bubble.json";
  CHECK(testing::run_command(std::string(DYSMAL_RUN_PATH) + " --config " + bubble + " --check --threads -1") == 2);
  CHECK(testing::run_command(std::string(DYSMAL_RUN_PATH) + " --config " + bubble + " --check --threads 1") == 0);
  CHECK(testing::run_command(std::string(DYSMAL_SHEAR_PATH) + " --config " + config + " --check --threads 1") == 0);
}

TEST_CASE("a key given twice in one JSON object is refused naming its path and both values") {
  const std::string dir = testing::fresh_dir("duplicate");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/p.json";
  {
    std::ofstream out(file);
    out << R"({"forces": [{"type": "surface_tension"}, {"type": "segment_contact", "k_e": 1e5, "k_e": -3}],)"
        << R"( "integrator": {"type": "euler"}})";
  }
  try {
    read_json_file(file);
    FAIL("no error");
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    CHECK(e.path() == "forces[1].k_e");
    CHECK(m.find("1e5") != std::string::npos);
    CHECK(m.find("-3") != std::string::npos);
  }
  {
    std::ofstream out(file);  // the same key in two different objects is fine
    out << R"({"a": {"k": 1}, "b": {"k": 2}, "c": [{"k": 1}, {"k": 2}]})";
  }
  CHECK_NOTHROW(read_json_file(file));
  std::filesystem::remove_all(dir);
}

TEST_CASE("a gzip-compressed JSON file reads as its text; a cut one is an error naming it") {
  const std::string dir = testing::fresh_dir("json_gz");
  std::filesystem::create_directories(dir);
  const std::string text = R"({"bubbles": [{"x": [1.5, 2.25]}], "time": 0.125})";
  const std::string file = dir + "/state.json.gz";
  gzFile g = gzopen(file.c_str(), "wb6");
  REQUIRE(g);
  REQUIRE(gzwrite(g, text.data(), unsigned(text.size())) == int(text.size()));
  REQUIRE(gzclose(g) == Z_OK);
  const json j = read_json_file(file, {"state file", "scene.state", std::uintmax_t(1) << 30});
  CHECK(j == json::parse(text));
  // the cap is on the decoded text: 20 bytes of cap refuse it
  CHECK_THROWS_AS(read_json_file(file, {"state file", "scene.state", 20}), ConfigError);
  // a stream cut short (as by a full disk): an error naming the file, not a partial state
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(dir + "/cut.json.gz", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    read_json_file(dir + "/cut.json.gz", {"state file", "scene.state", std::uintmax_t(1) << 30});
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(e.path() == "scene.state");
    CHECK(std::string(e.what()).find("cut.json.gz") != std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("observable outputs are plain unique names that are not the engine's own files") {
  json c = testing::single_bubble(20);
  c["observables"] = {{{"type", "energy"}, {"file", "../x.csv"}}};
  CHECK(testing::load_error(c).find("observables[0].file") != std::string::npos);
  c["observables"] = {{{"type", "energy"}, {"file", "pipeline.json"}}};
  CHECK(testing::load_error(c).find("engine's own") != std::string::npos);
  c["observables"] = {{{"type", "energy"}, {"file", "a.csv"}}, {{"type", "bubble_shape"}, {"file", "a.csv"}}};
  const std::string e = testing::load_error(c);
  CHECK(e.find("observables[1].file") != std::string::npos);
  CHECK(e.find("observables[0]") != std::string::npos);
  c["observables"] = {{{"type", "energy"}, {"file", "a.csv"}}, {{"type", "bubble_shape"}, {"file", "b.csv"}}};
  CHECK(testing::load_error(c).empty());
  // A driver's own files (the shear study's summary.csv) are refused where that driver runs it,
  // and free where another does.
  c["observables"] = {{{"type", "energy"}, {"file", "summary.csv"}}};
  CHECK(testing::load_error(c).empty());
  PipelineOptions shear_like;
  shear_like.driver_files = {"summary.csv"};
  Params root(c, "", nullptr);
  CHECK_THROWS_WITH(load_pipeline(root, shear_like),
                    doctest::Contains("a file this program writes itself"));
}

TEST_CASE("bad inputs are named: a top-level list, a misspelled section, a device as config, sizes past the limits") {
  const std::string dir = testing::fresh_dir("bad_inputs");
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const std::string shear = std::string(DYSMAL_SHEAR_PATH), run = std::string(DYSMAL_RUN_PATH);
  CHECK(testing::run_command(shear + " --check --config " + write("list.json", "[1, 2]")) == 2);
  CHECK(testing::run_command(shear + " --check --config /dev/zero") == 2);
  CHECK_THROWS_AS(read_json_file("/dev/zero"), ConfigError);
  // "integratr": reported as the unknown key with its suggestion, not as a missing integrator.
  json c = testing::single_bubble(20);
  c["integratr"] = c["integrator"];
  c.erase("integrator");
  const std::string e = testing::load_error(c);
  CHECK(e.find("integratr") != std::string::npos);
  CHECK(e.find("did you mean \"integrator\"") != std::string::npos);
  json foam = {{"scene", {{"box", {{"periodic_x", true}, {"length_x", 0.01}, {"walls", true}, {"height_y", 0.01}}},
                          {"foam", {{"count", 1e9}}}}},
               {"forces", {{{"type", "surface_tension"}}}},
               {"integrator", {{"type", "euler"}}},
               {"run", {{"steps", 1}}},
               {"output", {{"dir", ""}}}};
  CHECK(testing::load_error(foam).find("scene.foam.count") != std::string::npos);
  // Within each cap but too many nodes together: refused by the memory estimate, naming count.
  foam["scene"]["foam"] = {{"count", 100000}, {"nodes", 10000}};
  CHECK(testing::load_error(foam).find("GB") != std::string::npos);
  // A state file whose coordinates are not numbers names the entry.
  json state = {{"format", "dysmal-state-1"},
                {"bubbles", {{{"nominal_radius", 1e-3}, {"gas_constant", 1.0}, {"x", {0.0, 1e-3, nullptr}},
                              {"y", {0.0, 0.0, 1e-3}}, {"vx", {0, 0, 0}}, {"vy", {0, 0, 0}}}}}};
  State s;
  try {
    state_from_json(state, s, "scene.state", false);
    FAIL("no error");
  } catch (const ConfigError& err) {
    CHECK(std::string(err.what()).find("bubbles[0].x[2]") != std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("the guard names a fold as a fold and a crossing without one as a squeezed film") {
  // A regular 20-gon with nodes 3 and 4 swapped: the path 2 -> 4 -> 3 -> 5 turns back on itself
  // (|turning angle| near pi at nodes 3 and 4), and segments 2 and 4 cross. The guard must say
  // that the bubble folded, at which node, with the angle and the material there.
  {
    std::vector<Vec2> ring;
    for (int k = 0; k < 20; ++k)
      ring.push_back({1e-3 * std::cos(2 * M_PI * k / 20), 1e-3 * std::sin(2 * M_PI * k / 20)});
    std::swap(ring[3], ring[4]);
    State s;
    s.add_bubble(ring, {}, 1e-3, 1);
    const auto fold = fold_at(s, 0);
    REQUIRE(fold.has_value());
    CHECK(fold->by_angle);
    CHECK((fold->node == 3 || fold->node == 4));
    CHECK(fold->angle > kFoldAngle);
    CHECK(describe_fold(s, 0).find("bubble 0 folded at its node") != std::string::npos);
    // Through the run's guard: the self-intersection message carries the fold.
    json c = testing::single_bubble(20);
    c["guard"] = {{"every", 1}, {"intersection_every", 1}};
    auto lp = testing::load(c);
    for (int k = 0; k < 20; ++k)
      lp.sim->state.nodes.x[k] = ring[k].x, lp.sim->state.nodes.y[k] = ring[k].y;
    std::string message;
    try {
      lp.sim->start();
    } catch (const BlowUp& e) {
      message = e.what();
    }
    MESSAGE(message);
    CHECK(message.find("intersects itself") != std::string::npos);
    CHECK(message.find("folded at its node") != std::string::npos);
  }
  // A regular outline with one segment holding 5 times its material is a fold by weight; an
  // even one is none.
  {
    State s;
    std::vector<Vec2> ring;
    for (int k = 0; k < 20; ++k)
      ring.push_back({1e-3 * std::cos(2 * M_PI * k / 20), 1e-3 * std::sin(2 * M_PI * k / 20)});
    s.add_bubble(ring, {}, 1e-3, 1);
    CHECK_FALSE(fold_at(s, 0).has_value());
    CHECK(describe_fold(s, 0) == "");
    s.nodes.segment_weight[7] = 5;
    const auto fold = fold_at(s, 0);
    REQUIRE(fold.has_value());
    CHECK_FALSE(fold->by_angle);
    CHECK(fold->weight == 5);
  }
}

TEST_CASE("self-intersection: the first crossing pair is the one every pair's test finds") {
  // Crumpled rings of 3 to 60 nodes (random radii and angles, many crossing themselves): the
  // guard's answer must be the first pair (i, j), in the order i, then j > i + 1, whose segments
  // intersect by segments_intersect alone, without the bounding boxes the guard tests first.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  int crossing = 0, clean = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 3 + trial % 58;
    const double crumple = trial % 4 == 0 ? 0.0 : u(rng);
    std::vector<Vec2> ring;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * (k + crumple * 3 * (u(rng) - 0.5)) / n;
      const double r = 1e-3 * (1 + crumple * (u(rng) - 0.5));
      ring.push_back({r * std::cos(a), r * std::sin(a)});
    }
    State s;
    s.add_bubble(ring, {}, 1e-3, 1);
    std::optional<std::pair<int, int>> want;
    for (int i = 0; i < n && !want; ++i)
      for (int j = i + 2; j < n && !want; ++j) {
        if (i == 0 && j == n - 1) continue;
        if (segments_intersect(ring[i], ring[(i + 1) % n], ring[j], ring[(j + 1) % n]))
          want = std::make_pair(i, j);
      }
    const auto got = bubble_self_intersection(s, 0);
    CHECK(got == want);
    (want ? crossing : clean) += 1;
  }
  CHECK(crossing > 50);  // the trials exercise both answers
  CHECK(clean > 50);
}
