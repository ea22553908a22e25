// Checkpoints: a JSON payload behind a header line with its length and FNV-1a checksum, written
// atomically (temporary file, then rename). A truncated or corrupted file is refused.
#pragma once

#include <string>

#include "engine/Params.h"

namespace dysmal {

void write_checkpoint(const std::string& path, const json& payload);
// Throws std::runtime_error naming the file and what is wrong with it.
json read_checkpoint(const std::string& path);

}  // namespace dysmal
