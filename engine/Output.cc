// Output directories (never silently overwritten, one run each by a lock) and state files; the
// CSV series are in engine/CsvWriter.cc.
#include "engine/Output.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace dysmal {

namespace fs = std::filesystem;

namespace {
constexpr const char* kLockName = ".dysmal.lock";

// The pid that holds an flock on the file with this inode, from /proc/locks; 0 if not found.
long lock_holder(ino_t inode) {
  std::ifstream locks("/proc/locks");
  std::string line;
  while (std::getline(locks, line)) {
    // "1: FLOCK  ADVISORY  WRITE 12345 08:01:1234567 0 EOF"
    char kind[16] = {}, mode[16] = {}, access[16] = {}, dev_ino[64] = {};
    long pid = 0;
    int n = 0;
    if (std::sscanf(line.c_str(), "%*d: %15s %15s %15s %ld %63s%n", kind, mode, access, &pid,
                    dev_ino, &n) < 5)
      continue;
    const char* last = std::strrchr(dev_ino, ':');
    if (std::strcmp(kind, "FLOCK") == 0 && last && std::strtoull(last + 1, nullptr, 10) == inode)
      return pid;
  }
  return 0;
}

bool empty_but_lock(const std::string& dir) {
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename() != kLockName) return false;
  return true;
}
}  // namespace

void lock_output_dir(const std::string& dir) {
  // One lock per folder for the life of the process (held by an open descriptor, which the
  // kernel releases when the process ends, however it ends: a SIGKILL leaves no stale lock).
  static std::map<std::string, int> held;
  std::error_code ec;
  const std::string key = fs::weakly_canonical(dir, ec).string();
  if (held.count(key)) return;
  const std::string path = (fs::path(dir) / kLockName).string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw ConfigError("output.dir",
                      fmt::format("cannot create the lock {}: {}", path, std::strerror(errno)));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    struct stat st {};
    const long pid = ::fstat(fd, &st) == 0 ? lock_holder(st.st_ino) : 0;
    ::close(fd);
    if (err == EWOULDBLOCK)
      throw ConfigError("output.dir",
                        fmt::format("\"{}\" is in use by another run{}: one run per folder (its "
                                    "lock {} goes when that process ends)",
                                    dir, pid > 0 ? fmt::format(" (pid {})", pid) : "", kLockName));
    throw ConfigError("output.dir", fmt::format("cannot lock {}: {}", path, std::strerror(err)));
  }
  held[key] = fd;
}

void prepare_output_dir(const std::string& dir, bool overwrite) {
  if (dir.empty()) return;
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw ConfigError("output.dir", fmt::format("\"{}\" exists and is not a directory", dir));
  fs::create_directories(dir);
  // Locked before anything is looked at or removed: of two runs started together into one
  // folder, the second stops here, before it has touched the first one's files.
  lock_output_dir(dir);
  {
    if (!empty_but_lock(dir) && !overwrite)
      throw ConfigError("output.dir",
                        fmt::format("\"{}\" already exists and is not empty; choose another "
                                    "directory or set output.overwrite (--overwrite)",
                                    dir));
    // Overwriting a previous run: its outputs go first, so none is left stale beside the new
    // ones. Only the engine's own kinds of file (CSV, checkpoints, snapshots, figures, its own
    // JSON files by name) are removed, and only from a run directory (one with a pipeline.json);
    // anything else there, a user's pipeline included, is kept.
    if (overwrite && fs::exists(fs::path(dir) / "pipeline.json")) {
      static const std::vector<std::string> kinds = {".csv", ".gz", ".dat", ".tmp", ".pvd", ".png"};
      static const std::vector<std::string> own_json = {
          "pipeline.json", "final_state.json", "last_valid_state.json", "relaxed_state.json",
          "unsettled_state.json"};
      int removed = 0;
      for (const auto& entry : fs::directory_iterator(dir)) {
        if (!entry.is_regular_file()) continue;
        const auto ext = entry.path().extension().string(), name = entry.path().filename().string();
        if (std::find(kinds.begin(), kinds.end(), ext) != kinds.end() ||
            std::find(own_json.begin(), own_json.end(), name) != own_json.end())
          removed += fs::remove(entry.path()) ? 1 : 0;
      }
      if (fs::is_directory(fs::path(dir) / "snapshots")) removed += int(fs::remove_all(fs::path(dir) / "snapshots"));
      spdlog::info("--overwrite: removed {} files of the previous run in {}", removed, dir);
    }
  }
}

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

json state_to_json(const State& s, bool with_dynamics) {
  json j;
  j["format"] = "dysmal-state-1";
  j["time"] = s.time;
  j["step"] = s.step;
  if (with_dynamics && s.ledger.any())
    j["energy_ledger"] = {s.ledger.walls, s.ledger.films, s.ledger.nonconservative,
                          s.ledger.post_kinetic, s.ledger.post_stored};
  j["bubbles"] = json::array();
  for (std::size_t b = 0; b < s.bubble_count(); ++b) {
    const int first = s.bubbles.first[b], n = s.bubbles.count[b];
    json jb;
    jb["nominal_radius"] = s.bubbles.nominal_radius[b];
    jb["gas_constant"] = s.bubbles.gas_constant[b];
    if (s.bubbles.born[b] != BubbleArrays::kNotBorn) jb["born"] = s.bubbles.born[b];
    auto range = [&](const std::vector<double>& v) { return std::vector<double>(v.begin() + first, v.begin() + first + n); };
    jb["x"] = range(s.nodes.x);
    jb["y"] = range(s.nodes.y);
    jb["vx"] = range(s.nodes.vx);
    jb["vy"] = range(s.nodes.vy);
    // Written only once redistribution has moved material (a plain state stays as it was).
    const auto w = range(s.nodes.segment_weight);
    if (std::any_of(w.begin(), w.end(), [](double v) { return v != 1.0; })) jb["segment_weight"] = w;
    if (with_dynamics) {
      jb["fx"] = range(s.nodes.fx);
      jb["fy"] = range(s.nodes.fy);
      jb["mass"] = range(s.nodes.mass);
    }
    j["bubbles"].push_back(jb);
  }
  j["walls"] = json::array();
  for (const auto& w : s.walls)
    j["walls"].push_back(
        {{"name", w.name}, {"y", w.y}, {"velocity_x", w.velocity_x}, {"velocity_y", w.velocity_y}});
  return j;
}

namespace {

// The typed reads of a state file: a value of the wrong type is a message naming its place in
// the state, never a raw library exception.
struct StateReader {
  const std::string& path;

  [[noreturn]] void fail(const std::string& what) const { throw ConfigError(path, what); }

  double number(const json& v, const std::string& where) const {
    if (!v.is_number()) fail(fmt::format("state {}: expected a number, got {}", where, v.dump()));
    return v.get<double>();
  }

  const json& list_of(const json& owner, const char* key, std::size_t n,
                      const std::string& where) const {
    const json& v = owner[key];
    if (!v.is_array() || v.size() != n)
      fail(fmt::format("state {}.{}: expected a list of {} numbers, got {}", where, key, n,
                       v.is_array() ? fmt::format("a list of {}", v.size()) : std::string(v.type_name())));
    return v;
  }

  // The format, time, step and energy ledger.
  void header(const json& j, State& s) const {
    if (!j.is_object() || !j.contains("format") || j["format"] != "dysmal-state-1")
      fail(fmt::format("not a dysmal state (expected \"format\": \"dysmal-state-1\", found {})",
                       !j.is_object()         ? std::string("a JSON ") + j.type_name()
                       : j.contains("format") ? j["format"].dump()
                                              : std::string("no \"format\"")));
    if (!j.contains("bubbles") || !j["bubbles"].is_array()) fail("state has no \"bubbles\" list");
    s.time = j.contains("time") ? number(j["time"], "time") : 0.0;
    if (j.contains("step")) {
      const double step = number(j["step"], "step");
      if (!(step >= 0 && step <= 1e15 && step == std::floor(step)))
        fail(fmt::format("state step: expected a whole number of steps >= 0, got {}",
                         j["step"].dump()));
      s.step = static_cast<long long>(step);
    } else {
      s.step = 0;
    }
    s.ledger = EnergyLedger{};
    if (j.contains("energy_ledger")) {
      const json& e = j["energy_ledger"];
      if (!e.is_array() || e.size() != 5)
        fail(
            "state energy_ledger: expected a list of 5 numbers (walls, films, nonconservative, "
            "post_kinetic, post_stored)");
      s.ledger.walls = number(e[0], "energy_ledger[0]");
      s.ledger.films = number(e[1], "energy_ledger[1]");
      s.ledger.nonconservative = number(e[2], "energy_ledger[2]");
      s.ledger.post_kinetic = number(e[3], "energy_ledger[3]");
      s.ledger.post_stored = number(e[4], "energy_ledger[4]");
    }
  }

  // One bubble: its ring, velocities and constants, then what a state may add to them.
  void bubble(const json& jb, const std::string& where, State& s) const {
    if (!jb.is_object()) fail(fmt::format("state {}: expected an object, got a JSON {}", where, jb.type_name()));
    for (const char* key : {"x", "y", "vx", "vy", "nominal_radius", "gas_constant"})
      if (!jb.contains(key)) fail(fmt::format("state {} lacks \"{}\"", where, key));
    if (!jb["x"].is_array()) fail(fmt::format("state {}.x: expected a list of numbers", where));
    const std::size_t n = jb["x"].size();
    if (n < 3) fail(fmt::format("state {}: a bubble needs at least 3 nodes, it has {}", where, n));
    for (const char* key : {"y", "vx", "vy"}) list_of(jb, key, n, where);
    std::vector<Vec2> ring(n), vel(n);
    for (std::size_t k = 0; k < n; ++k) {
      ring[k] = {at(jb, where, "x", k), at(jb, where, "y", k)};
      vel[k] = {at(jb, where, "vx", k), at(jb, where, "vy", k)};
    }
    const double radius = number(jb["nominal_radius"], where + ".nominal_radius");
    const double gas = number(jb["gas_constant"], where + ".gas_constant");
    const int id = s.add_bubble(ring, vel, radius, gas);
    if (jb.contains("born")) s.bubbles.born[id] = number(jb["born"], where + ".born");
    if (jb.contains("segment_weight"))
      segment_weights(jb["segment_weight"], where, n, s.bubbles.first[id], s);
    if (jb.contains("fx") && jb.contains("fy") && jb.contains("mass")) {
      const int f0 = s.bubbles.first[id];
      for (const char* key : {"fx", "fy", "mass"}) list_of(jb, key, n, where);
      for (std::size_t k = 0; k < n; ++k) {
        s.nodes.fx[f0 + k] = at(jb, where, "fx", k);
        s.nodes.fy[f0 + k] = at(jb, where, "fy", k);
        s.nodes.mass[f0 + k] = at(jb, where, "mass", k);
      }
    }
  }

  double at(const json& jb, const std::string& where, const char* key, std::size_t k) const {
    return number(jb[key][k], fmt::format("{}.{}[{}]", where, key, k));
  }

  void segment_weights(const json& w, const std::string& where, std::size_t n, int first,
                       State& s) const {
    if (!w.is_array() || w.size() != n)
      fail(fmt::format("state {}: \"segment_weight\" must list one number per node", where));
    double sum = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (!w[k].is_number() || !(w[k].get<double>() > 0))
        fail(fmt::format("state {}.segment_weight[{}]: expected a positive number, got {}", where,
                         k, w[k].dump()));
      s.nodes.segment_weight[first + k] = w[k].get<double>();
      sum += w[k].get<double>();
    }
    if (std::abs(sum / double(n) - 1) > 1e-9)
      fail(fmt::format("state {}.segment_weight: the weights must average 1, they average {:.12g}",
                       where, sum / n));
  }

  // The walls' places, and their velocities where the state's motion is wanted.
  void walls(const json& list, State& s, bool wall_motion) const {
    if (!list.is_array()) fail("state walls: expected a list");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const json& jw = list[k];
      const std::string where = fmt::format("walls[{}]", k);
      if (!jw.is_object() || !jw.contains("name") || !jw["name"].is_string())
        fail(fmt::format("state {}: expected an object with a \"name\"", where));
      for (auto& w : s.walls)
        if (w.name == jw["name"].get<std::string>()) {
          if (jw.contains("y")) w.y = number(jw["y"], where + ".y");
          if (!wall_motion) continue;
          if (jw.contains("velocity_x")) w.velocity_x = number(jw["velocity_x"], where + ".velocity_x");
          if (jw.contains("velocity_y")) w.velocity_y = number(jw["velocity_y"], where + ".velocity_y");
        }
    }
  }
};

}  // namespace

void state_from_json(const json& j, State& s, const std::string& path, bool wall_motion) {
  const StateReader read{path};
  read.header(j, s);
  s.nodes = NodeArrays{};
  s.bubbles = BubbleArrays{};
  for (std::size_t b = 0; b < j["bubbles"].size(); ++b)
    read.bubble(j["bubbles"][b], fmt::format("bubbles[{}]", b), s);
  if (j.contains("walls")) read.walls(j["walls"], s, wall_motion);
}

void write_file_atomic(const std::string& path, const std::string& text,
                       const std::function<void()>& before_rename) {
  // POSIX calls rather than a stream, so that a failure names the system's reason (errno: "No
  // space left on device", "Permission denied"); the previous file at `path` is kept.
  const std::string tmp = path + ".tmp";
  auto fail = [&](const char* what, int err) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(
        fmt::format("cannot {} {}: {}; {} is left as it was", what, tmp, std::strerror(err), path));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("create", errno);
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      fail("write", err);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) fail("write", errno);
  if (before_rename) before_rename();
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec)
    throw std::runtime_error(fmt::format("cannot rename {} to {}: {}", tmp, path, ec.message()));
}

void write_state_file(const State& s, const std::string& path) {
  write_file_atomic(path, state_to_json(s).dump(1) + "\n");
}

}  // namespace dysmal
