// Checkpoint files: "dysmal-checkpoint-1 <length> <fnv1a>\n" then the JSON payload.
#include "engine/Checkpoint.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "engine/Output.h"

namespace dysmal {

namespace {
const char* kMagic = "dysmal-checkpoint-1";
}

namespace {
// A test hook (tests/soak.py): DYSMAL_TEST_CHECKPOINT_PAUSE="SECONDS:MARKER" makes every checkpoint
// write stop for SECONDS after its temporary file is complete and before the rename, with the
// file MARKER present meanwhile, so that a test can kill the run inside a checkpoint write.
void checkpoint_pause() {
  const char* spec = std::getenv("DYSMAL_TEST_CHECKPOINT_PAUSE");
  if (!spec) return;
  const char* colon = std::strchr(spec, ':');
  if (!colon) return;
  const double seconds = std::atof(spec);
  const std::string marker(colon + 1);
  std::ofstream(marker) << "in a checkpoint write\n";
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  std::remove(marker.c_str());
}
}  // namespace

void write_checkpoint(const std::string& path, const json& payload) {
  const std::string body = payload.dump();
  write_file_atomic(
      path, fmt::format("{} {} {}\n{}", kMagic, body.size(), fnv1a_hex(body), body),
      std::getenv("DYSMAL_TEST_CHECKPOINT_PAUSE") ? checkpoint_pause : std::function<void()>{});
}

json read_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read checkpoint {}", path));
  std::string magic, hash;
  std::size_t length = 0;
  std::string header;
  std::getline(in, header);
  std::istringstream h(header);
  h >> magic >> length >> hash;
  if (magic != kMagic)
    throw std::runtime_error(fmt::format("{} is not a dysmal checkpoint (bad header)", path));
  std::stringstream rest;
  rest << in.rdbuf();
  const std::string body = rest.str();
  if (body.size() != length)
    throw std::runtime_error(fmt::format("checkpoint {} is truncated or padded: {} bytes of payload, "
                                         "header says {}; use an earlier checkpoint or start again",
                                         path, body.size(), length));
  if (fnv1a_hex(body) != hash)
    throw std::runtime_error(fmt::format("checkpoint {} is corrupt: checksum {} does not match the "
                                         "header's {}", path, fnv1a_hex(body), hash));
  return json::parse(body);
}

}  // namespace dysmal
