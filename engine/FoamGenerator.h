// Places a foam of polydisperse bubbles in the box: lattice sites, shrunk rings that inflate to
// their nominal areas once forces act (see docs/shear.md, "Foam generator").
#pragma once

#include <cstdint>

#include "engine/Params.h"
#include "engine/State.h"

namespace dysmal {

struct FoamSpec {
  int count = 240;
  double packing_fraction = 0.93;
  double radius_spread = 0.05;  // radii uniform in mean * [1 - spread, 1 + spread]
  int nodes = 40;
  std::uint64_t seed = 1;
  double initial_scale = 0.9;   // ring radius / largest radius that fits its lattice cell
};

// Refuses a scene of more nodes than this machine can hold (about 400 B per node, half the
// memory, at most 5e7 nodes), naming path.
void check_scene_size(double nodes, const std::string& path);
// Lowers the node limit of check_scene_size below the machine's (the fuzz targets: 2e5).
void set_scene_node_limit(double nodes);
// Reads the "foam" object; fails naming the path when the foam cannot fit the box.
void generate_foam(Params p, State& s);
void generate_foam(const FoamSpec& spec, State& s, const std::string& path = "scene.foam");

// A reproducible uniform number in [0, 1) from a 64-bit state (splitmix64).
double next_uniform(std::uint64_t& state);

}  // namespace dysmal
