// libFuzzer target: the state reader (scene.state files, the state inside checkpoints). Any
// input must give a state or a ConfigError naming the place, never a crash or a sanitizer
// report.
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/Output.h"
#include "engine/Params.h"
#include "engine/State.h"

using namespace dysmal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const json j = json::parse(text);
    State s;
    s.box.periodic_x = true;
    s.box.length_x = 0.01;
    s.walls.push_back({});
    s.walls.back().name = "bottom";
    s.walls.push_back({});
    s.walls.back().name = "top";
    s.walls.back().y = 0.004;
    state_from_json(j, s, "fuzz", true);
  } catch (const std::exception&) {
  }
  return 0;
}
