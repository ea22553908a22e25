// Places a foam of polydisperse bubbles in the box: lattice sites, shrunk rings that inflate to
// their nominal areas once forces act (see docs/shear.md, "Foam generator").
#pragma once

#include <cstdint>
#include <vector>

#include "engine/Params.h"
#include "engine/State.h"

namespace dysmal {

struct FoamSpec {
  enum class Sizes { uniform, lognormal, bidisperse };
  int count = 240;
  double packing_fraction = 0.93;
  Sizes sizes = Sizes::uniform;
  double radius_spread = 0.05;  // uniform: radii in mean * [1 - spread, 1 + spread]
  double polydispersity = 0.2;  // lognormal: std / mean of the radius
  double radius_ratio = 1.4;    // bidisperse: large / small radius
  double large_fraction = 0.5;  // bidisperse: number fraction of large bubbles
  int nodes = 40;               // per bubble, or for a bubble of the mean radius (nodes_by_size)
  bool nodes_by_size = false;   // node count in proportion to the nominal radius (perimeter)
  int min_nodes = 12;           // with nodes_by_size: no bubble with fewer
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
// The nominal radii of a foam spec before scaling to the packing fraction (mean about 1), drawn
// from spec.seed: what generate_foam places, in bubble order.
std::vector<double> foam_radii(const FoamSpec& spec);
// std / mean of the values (population form): the polydispersity of a list of radii.
double polydispersity(const std::vector<double>& radii);

}  // namespace dysmal
