// Checkpoint files: "dysmal-checkpoint-1 <length> <fnv1a>\n" then the JSON payload.
#include "engine/Checkpoint.h"

#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/Output.h"

namespace dysmal {

namespace {
const char* kMagic = "dysmal-checkpoint-1";
}

void write_checkpoint(const std::string& path, const json& payload) {
  const std::string body = payload.dump();
  write_file_atomic(path, fmt::format("{} {} {}\n{}", kMagic, body.size(), fnv1a_hex(body), body));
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
