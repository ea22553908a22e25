// Builds the initial State from the pipeline's "scene" and "materials" objects.
#pragma once

#include <string>

#include "engine/Params.h"
#include "engine/State.h"

namespace dysmal {

void read_materials(Params p, State& s);
// config_dir resolves relative file names (scene.state).
void build_scene(Params p, State& s, const std::string& config_dir);

}  // namespace dysmal
