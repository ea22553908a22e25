// Builds the initial State from the pipeline's "scene" and "materials" objects.
#pragma once

#include <string>

#include "engine/Params.h"
#include "engine/State.h"

namespace dysmal {

void read_materials(Params p, State& s);
// config_dir resolves relative file names (scene.state).
void build_scene(Params p, State& s, const std::string& config_dir);

// The seed's gas constant choice: w_b = (p_out + sigma/R_b) * pi R_b^2 * dz.
double nominal_gas_constant(const State& s, double nominal_radius);
// A CCW ellipse ring of n nodes with semi-axes radius*sqrt(aspect), radius/sqrt(aspect).
std::vector<Vec2> ellipse_ring(Vec2 center, double radius, int n, double aspect, double angle);

}  // namespace dysmal
