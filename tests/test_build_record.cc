// A checkpoint names the build that wrote it, and a resume by a build of other sources is refused
// (engine/Lifecycle.h): the run's holds would otherwise mix two builds without a trace. The other
// build is made here by editing the checkpoint's record, which is what another build would have
// written; the code that resumes is the same, so a resume that goes on must still give the
// straight run's bytes.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/BuildInfo.h"
#include "engine/Checkpoint.h"
#include "tests/Helpers.h"

using namespace dysmal;
namespace fs = std::filesystem;

namespace {
std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// exit status of cmd; its stderr in *err
int run_with_stderr(const std::string& cmd, const std::string& dir, std::string* err) {
  const std::string file = dir + "/stderr.txt";
  const int rc = std::system((cmd + " > /dev/null 2> " + file).c_str());
  *err = text_of(file);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// A copy of the stopped run `from` at `to`, its checkpoint's build record changed by `edit`.
template <class Edit>
void copy_with_record(const std::string& from, const std::string& to, Edit edit) {
  fs::copy(from, to, fs::copy_options::recursive);
  fs::remove(to + "/.dysmal.lock");
  json c = read_checkpoint(to + "/checkpoint.dat");
  edit(c);
  write_checkpoint(to + "/checkpoint.dat", c);
}
}  // namespace

TEST_CASE("a checkpoint names its build - a resume by a build of other sources is refused") {
  const std::string dir = testing::fresh_dir("build_record");
  fs::create_directories(dir);
  const std::string run = std::string(DYSMAL_RUN_PATH);
  const std::string config = " --config " + std::string(DYSMAL_SOURCE_DIR) +
                             "/examples/two_bubbles.json --set 'run={\"steps\": 400}' --set "
                             "output.checkpoint_every=100 --out ";
  REQUIRE(testing::run_command(run + config + dir + "/straight") == 0);
  REQUIRE(testing::run_command(run + config + dir + "/stopped --stop-at-step 200") == 0);

  // The record: this build's commit and the digest of its sources (16 hex digits).
  const json c = read_checkpoint(dir + "/stopped/checkpoint.dat");
  REQUIRE(c.contains("engine"));
  CHECK(c["engine"]["commit"] == engine_commit());
  const std::string sources = c["engine"]["sources"].get<std::string>();
  CHECK(sources == engine_sources());
  CHECK(sources.size() == 16);
  CHECK(sources.find_first_not_of("0123456789abcdef") == std::string::npos);

  std::string err;
  SUBCASE("other sources: refused before any work, naming both builds; allowed, it goes on") {
    const std::string other = dir + "/other";
    copy_with_record(dir + "/stopped", other,
                     [](json& p) { p["engine"]["sources"] = "0123456789abcdef"; });
    const std::string before = text_of(other + "/checkpoint.dat");
    CHECK(run_with_stderr(run + " --resume " + other, dir, &err) == 2);
    CHECK(err.find("--resume") != std::string::npos);
    CHECK(err.find("sources 0123456789abcdef") != std::string::npos);
    CHECK(err.find("sources " + sources) != std::string::npos);
    CHECK(err.find("--allow-other-build") != std::string::npos);
    CHECK(text_of(other + "/checkpoint.dat") == before);  // nothing was written
    CHECK_FALSE(fs::exists(other + "/final_state.json"));
    CHECK(run_with_stderr(run + " --resume " + other + " --allow-other-build", dir, &err) == 0);
    CHECK(err.find("would mix two builds") != std::string::npos);  // the warning stays
    CHECK(text_of(other + "/final_state.json") == text_of(dir + "/straight/final_state.json"));
  }
  SUBCASE("the same sources under another commit resume without a word") {
    const std::string other = dir + "/commit";
    copy_with_record(dir + "/stopped", other, [](json& p) {
      p["engine"]["commit"] = "feedfacefeedfacefeedfacefeedfacefeedface";
    });
    CHECK(run_with_stderr(run + " --resume " + other, dir, &err) == 0);
    CHECK(err.find("build") == std::string::npos);
    CHECK(text_of(other + "/final_state.json") == text_of(dir + "/straight/final_state.json"));
  }
  SUBCASE("a checkpoint from before the record resumes with a warning") {
    const std::string other = dir + "/old";
    copy_with_record(dir + "/stopped", other, [](json& p) { p.erase("engine"); });
    CHECK(run_with_stderr(run + " --resume " + other, dir, &err) == 0);
    CHECK(err.find("does not name the build") != std::string::npos);
    CHECK(text_of(other + "/final_state.json") == text_of(dir + "/straight/final_state.json"));
  }
  SUBCASE("--allow-other-build without --resume is refused, by both programs") {
    CHECK(run_with_stderr(run + config + dir + "/x --allow-other-build", dir, &err) == 2);
    CHECK(err.find("--allow-other-build") != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/x"));
    CHECK(run_with_stderr(std::string(DYSMAL_SHEAR_PATH) + " --allow-other-build", dir, &err) == 2);
    CHECK(err.find("--allow-other-build") != std::string::npos);
  }
  fs::remove_all(dir);
}

TEST_CASE("shear refuses a checkpoint of other sources and goes on with --allow-other-build") {
  const std::string dir = testing::fresh_dir("build_record_shear");
  fs::create_directories(dir);
  json c = {
      {"scene",
       {{"box", testing::tiny_box()},
        {"foam", {{"count", 12}, {"packing_fraction", 0.85}, {"nodes", 24}, {"seed", 3}}}}},
      {"forces", testing::foam_forces()},
      {"integrator", {{"type", "euler"}, {"dt", 1e-6}}},
      {"protocol",
       {{"rates", {20.0}}, {"hold", 0.002}, {"transient", 0.25}, {"checkpoint_every", 0.001}}},
      {"foam_relaxation", {{"ramp", 0.01}, {"settle", 0.05}}}};  // as the tiny sweep's
  std::ofstream(dir + "/tiny.json") << c.dump(1);
  const std::string shear = std::string(DYSMAL_SHEAR_PATH);
  REQUIRE(testing::run_command(shear + " --config " + dir + "/tiny.json --out " + dir +
                               "/straight") == 0);
  // stopped in the hold, after its first checkpoint (the steps count from the sweep's start)
  REQUIRE(testing::run_command(shear + " --config " + dir + "/tiny.json --out " + dir +
                               "/stopped --stop-at-step 1500") == 0);
  copy_with_record(dir + "/stopped", dir + "/other",
                   [](json& p) { p["engine"]["sources"] = "fedcba9876543210"; });
  std::string err;
  CHECK(run_with_stderr(shear + " --resume " + dir + "/other", dir, &err) == 2);
  CHECK(err.find("sources fedcba9876543210") != std::string::npos);
  CHECK(err.find("--allow-other-build") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/other/summary.csv"));
  CHECK(run_with_stderr(shear + " --resume " + dir + "/other --allow-other-build", dir, &err) == 0);
  CHECK(text_of(dir + "/other/summary.csv") == text_of(dir + "/straight/summary.csv"));
  fs::remove_all(dir);
}
