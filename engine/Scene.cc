// Scene construction: box and walls, explicit bubbles, or a saved state; fit checks.
#include "engine/Scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/FoamGenerator.h"
#include "engine/Geometry.h"
#include "engine/JsonFile.h"
#include "engine/Output.h"

namespace dysmal {

void read_materials(Params p, State& s) {
  auto& m = s.materials;
  m.surface_tension = p.real("surface_tension", 0.014, Bound::non_negative());
  m.viscosity = p.real("viscosity", 1.8e-3, Bound::non_negative());
  m.density = p.real("density", 1000.0, Bound::positive());
  m.p_out = p.real("p_out", 1e5, Bound::positive());
  m.mass_thickness = p.real("mass_thickness", 1e-5, Bound::positive());
  m.mass_current = p.choice("mass", "initial", {"initial", "current"}) == "current";
  p.finish();
}

namespace {

void read_box(Params p, State& s) {
  s.box.depth = p.real("depth", 2e-3, Bound::positive());
  s.box.periodic_x = p.flag("periodic_x", false);
  if (s.box.periodic_x) s.box.length_x = p.real("length_x", std::nullopt, Bound::positive());
  const bool walls = p.flag("walls", false);
  if (walls) {
    const double height = p.real("height_y", std::nullopt, Bound::positive());
    const auto v = p.reals("wall_velocity", std::vector<double>{0.0, 0.0}, 2);
    const auto vy = p.reals("wall_velocity_y", std::vector<double>{0.0, 0.0}, 2);
    Wall bottom{"bottom", 0.0, 1.0, v[0], vy[0]};
    Wall top{"top", height, -1.0, v[1], vy[1]};
    s.walls = {bottom, top};
  }
  p.finish();
}

void check_fits(const State& s, int b, const std::string& path) {
  const int first = s.bubbles.first[b], n = s.bubbles.count[b];
  const auto xs = s.nodes.x.begin() + first, ys = s.nodes.y.begin() + first;
  const double xlo = *std::min_element(xs, xs + n), xhi = *std::max_element(xs, xs + n);
  const double ylo = *std::min_element(ys, ys + n), yhi = *std::max_element(ys, ys + n);
  if (s.walls.size() == 2 && (ylo <= s.walls[0].y || yhi >= s.walls[1].y))
    throw ConfigError(path, fmt::format("bubble spans y = [{:.6g}, {:.6g}] m, outside the walls "
                                        "at y = {:.6g} and {:.6g} m",
                                        ylo, yhi, s.walls[0].y, s.walls[1].y));
  if (s.box.periodic_x && xhi - xlo >= s.box.length_x)
    throw ConfigError(path, fmt::format("bubble is {:.6g} m wide, not less than the periodic "
                                        "length {:.6g} m: it would overlap its own image",
                                        xhi - xlo, s.box.length_x));
}

void read_bubbles(std::vector<Params> list, State& s) {
  double nodes = 0;
  // Each bubble's count within its own bound (below), so that one bubble's absurd count is
  // reported at its own path rather than as the whole scene's memory.
  for (auto& p : list)
    nodes += p.has("nodes") && p.raw("nodes").is_number() ? std::clamp(p.raw("nodes").get<double>(), 3.0, 10000.0) : 40;
  if (!list.empty()) check_scene_size(nodes, "scene.bubbles");
  for (auto& p : list) {
    const auto c = p.reals("center", std::nullopt, 2);
    const double r = p.real("radius", std::nullopt, Bound::positive());
    const int n = static_cast<int>(p.integer("nodes", 40, Bound::closed(3, 10000)));
    const double aspect = p.real("aspect", 1.0, Bound::positive());
    const double angle = p.real("angle", 0.0);
    const auto v = p.reals("velocity", std::vector<double>{0.0, 0.0}, 2);
    const double nominal = p.real("nominal_radius", r, Bound::positive());
    p.finish();
    auto ring = ellipse_ring({c[0], c[1]}, r, n, aspect, angle);
    std::vector<Vec2> vel(n, Vec2{v[0], v[1]});
    const int b = s.add_bubble(ring, vel, nominal, nominal_gas_constant(s, nominal));
    check_fits(s, b, p.path());
  }
}

}  // namespace

void build_scene(Params p, State& s, const std::string& config_dir) {
  read_box(p.object("box"), s);
  const bool has_bubbles = p.has("bubbles"), has_state = p.has("state"), has_foam = p.has("foam");
  if (int(has_bubbles) + int(has_state) + int(has_foam) != 1)
    p.fail("", "give exactly one of \"bubbles\" (a list), \"foam\" (a generator) or \"state\" "
               "(a saved state file)");
  if (has_bubbles) read_bubbles(p.objects("bubbles"), s);
  if (has_foam) generate_foam(p.object("foam"), s);
  if (has_state) {
    std::string file = p.text("state", std::nullopt);
    if (std::filesystem::path(file).is_relative() && !config_dir.empty())
      file = (std::filesystem::path(config_dir) / file).string();
    // A state file of the largest scene allowed (5e7 nodes, ~100 B of text per node) is ~5 GB;
    // 1 GiB covers a million-node scene and still refuses a device or a runaway file.
    const json j = read_json_file(file, {"state file", p.path_of("state"), std::uintmax_t(1) << 30});
    const std::string where = fmt::format("{} (\"{}\")", p.path_of("state"), file);
    state_from_json(j, s, where, false);
    for (std::size_t b = 0; b < s.bubble_count(); ++b)
      check_fits(s, static_cast<int>(b), fmt::format("{} bubble {}", where, b));
  }
  if (s.bubble_count() == 0) p.fail("", "the scene has no bubbles");
  // Overlapping bubbles have no film between them: the contact laws would push a partly
  // overlapping pair apart violently, and two at one centre blow up at the first step.
  if (auto pair = first_overlapping_bubbles(s)) {
    const auto [a, b] = *pair;
    const std::string what = fmt::format(
        "bubbles {} and {} overlap (one's outline reaches inside the other); bubbles "
        "must start apart, with a film between them",
        a, b);
    if (has_bubbles) p.fail(fmt::format("bubbles[{}]", b), what);
    if (has_state) p.fail("state", what);
    throw std::logic_error("the foam generator placed overlapping bubbles: " + what);
  }
  p.finish();
}

}  // namespace dysmal
