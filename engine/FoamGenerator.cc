// Foam generator: triangular lattice of sites, bubbles of nominal radius R_b drawn uniformly
// and scaled to the packing fraction, placed as rings small enough not to touch.
#include "engine/FoamGenerator.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/Geometry.h"

namespace dysmal {

double next_uniform(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

void generate_foam(Params p, State& s) {
  FoamSpec f;
  f.count = static_cast<int>(p.integer("count", 240, Bound::closed(1, 100000)));
  f.packing_fraction = p.real("packing_fraction", 0.93, Bound::above_below(0, 1));
  // The size distribution (docs/polydisperse.md): each takes only its own keys.
  const std::string sizes = p.choice("sizes", "uniform", {"uniform", "lognormal", "bidisperse"});
  if (sizes == "uniform") {
    f.sizes = FoamSpec::Sizes::uniform;
    f.radius_spread = p.real("radius_spread", 0.05, {0.0, 1.0, false, true});
  } else if (sizes == "lognormal") {
    f.sizes = FoamSpec::Sizes::lognormal;
    f.polydispersity = p.real("polydispersity", std::nullopt, Bound::above_below(0, 2));
  } else {
    f.sizes = FoamSpec::Sizes::bidisperse;
    f.radius_ratio = p.real("radius_ratio", std::nullopt, Bound::closed(1.0, 100.0));
    f.large_fraction = p.real("large_fraction", 0.5, Bound::closed(0, 1));
  }
  const std::vector<std::string> own =
      sizes == "uniform"     ? std::vector<std::string>{"radius_spread"}
      : sizes == "lognormal" ? std::vector<std::string>{"polydispersity"}
                             : std::vector<std::string>{"radius_ratio", "large_fraction"};
  for (const char* other : {"radius_spread", "polydispersity", "radius_ratio", "large_fraction"})
    if (p.has(other) && std::find(own.begin(), own.end(), other) == own.end())
      p.fail(other,
             fmt::format("is not a key of the \"{}\" size distribution (scene.foam.sizes)", sizes));
  f.nodes = static_cast<int>(p.integer("nodes", 40, Bound::closed(3, 10000)));
  f.nodes_by_size = p.flag("nodes_by_size", false);
  if (f.nodes_by_size)
    f.min_nodes = static_cast<int>(p.integer("min_nodes", 12, Bound::closed(3, 10000)));
  f.seed = static_cast<std::uint64_t>(p.integer("seed", 1, Bound::non_negative()));
  f.initial_scale = p.real("initial_scale", 0.9, {0.0, 1.0, true, false});
  p.finish();
  check_scene_size(double(f.count) * f.nodes, p.path_of("count"));
  generate_foam(f, s, p.path());
}

namespace {
double g_node_limit = 5e7;
}

void set_scene_node_limit(double nodes) { g_node_limit = nodes; }

void check_scene_size(double nodes, const std::string& path) {
  // About 400 B per node in a run (state, forces, neighbour lists, buffers; docs/performance.md),
  // and at most half the machine's memory: refused before anything is allocated.
  const double per_node = 400, pages = double(sysconf(_SC_PHYS_PAGES)), page = double(sysconf(_SC_PAGESIZE));
  const double memory = pages > 0 && page > 0 ? pages * page : 8e9;
  const double limit = std::min(g_node_limit, 0.5 * memory / per_node);
  if (nodes > limit)
    throw ConfigError(path, fmt::format("{:.3g} nodes would need about {:.3g} GB; the limit here is {:.3g} nodes "
                                        "(half of this machine's {:.3g} GB at 400 B per node, at most 5e7)",
                                        nodes, nodes * per_node / 1e9, limit, memory / 1e9));
}

std::vector<double> foam_radii(const FoamSpec& f) {
  std::uint64_t rng = f.seed;
  std::vector<double> radius(f.count);
  switch (f.sizes) {
    case FoamSpec::Sizes::uniform:  // the seed's: +-spread about 1
      for (auto& r : radius) r = 1 + f.radius_spread * (2 * next_uniform(rng) - 1);
      break;
    case FoamSpec::Sizes::lognormal: {
      // ln r normal with variance s2 = ln(1 + p^2) and mean -s2/2: then mean(r) = 1 and
      // std(r)/mean(r) = p exactly for the distribution. Normals by Box-Muller, one per pair
      // of uniforms (1 - u keeps the logarithm finite).
      const double s2 = std::log1p(f.polydispersity * f.polydispersity), sd = std::sqrt(s2);
      const double two_pi = 2 * std::acos(-1.0);
      for (auto& r : radius) {
        const double u1 = 1 - next_uniform(rng), u2 = next_uniform(rng);
        const double z = std::sqrt(-2 * std::log(u1)) * std::cos(two_pi * u2);
        r = std::exp(-0.5 * s2 + sd * z);
      }
      break;
    }
    case FoamSpec::Sizes::bidisperse: {
      // Exactly round(fraction * count) large bubbles, at places drawn from the seed.
      const int large = static_cast<int>(std::lround(f.large_fraction * f.count));
      for (int b = 0; b < f.count; ++b) radius[b] = b < large ? f.radius_ratio : 1.0;
      for (std::size_t i = radius.size(); i > 1; --i)
        std::swap(radius[i - 1], radius[static_cast<std::size_t>(next_uniform(rng) * i)]);
      break;
    }
  }
  return radius;
}

double polydispersity(const std::vector<double>& r) {
  double mean = 0, sq = 0;
  for (double v : r) mean += v;
  mean /= double(r.size());
  for (double v : r) sq += (v - mean) * (v - mean);
  return std::sqrt(sq / double(r.size())) / mean;
}

void generate_foam(const FoamSpec& f, State& s, const std::string& path) {
  const double pi = std::acos(-1.0);
  if (!s.box.periodic_x || s.walls.size() != 2)
    throw ConfigError(path, "the foam generator needs a sheared box: scene.box.periodic_x and scene.box.walls true, with height_y");
  if (!(f.packing_fraction > 0 && f.packing_fraction < 1))
    throw ConfigError(path + ".packing_fraction",
                      fmt::format("must be in (0, 1), got {}", f.packing_fraction));
  const double lx = s.box.length_x, ly = s.walls[1].y - s.walls[0].y;
  std::vector<double> radius = foam_radii(f);
  // The lattice and ring phases draw from their own stream, after the sizes' (so that the
  // uniform sizes and everything after them keep the draws they had before the other
  // distributions existed: the seed's foams are unchanged).
  std::uint64_t rng = f.seed;
  if (f.sizes == FoamSpec::Sizes::uniform)
    for (int b = 0; b < f.count; ++b) next_uniform(rng);
  else
    rng ^= 0x5bd1e9955bd1e995ull;
  double sum_sq = 0;
  for (double r : radius) sum_sq += r * r;
  const double scale = std::sqrt(f.packing_fraction * lx * ly / (pi * sum_sq));
  for (auto& r : radius) r *= scale;
  for (double r : radius)
    if (!(r > 0 && std::isfinite(r)))
      throw ConfigError(
          path,
          fmt::format("the size distribution gives a bubble of radius {} m: choose a narrower one",
                      r));
  const double r_mean = std::accumulate(radius.begin(), radius.end(), 0.0) / f.count;
  auto nodes_of = [&](double r) {
    return f.nodes_by_size
               ? std::max(f.min_nodes,
                          static_cast<int>(std::lround(std::min(1e6, f.nodes * r / r_mean))))
               : f.nodes;
  };
  if (f.nodes_by_size) {  // the count by size, checked before any ring is made
    double total = 0;
    for (double r : radius) total += nodes_of(r);
    check_scene_size(total, path + ".nodes");
  }
  const double r_max = *std::max_element(radius.begin(), radius.end());
  if (2 * r_max >= ly)
    throw ConfigError(path, fmt::format("the largest bubble (radius {:.4g} m) is wider than the "
                                        "gap {:.4g} m; use more bubbles or a wider gap",
                                        r_max, ly));
  if (2 * r_max >= lx)
    throw ConfigError(path, fmt::format("the largest bubble (radius {:.4g} m) is wider than the "
                                        "period {:.4g} m; use more bubbles or a longer box",
                                        r_max, lx));
  // Triangular lattice with about count sites; rows fill the gap, columns the period.
  const double spacing = std::sqrt(lx * ly / (f.count * std::sqrt(3.0) / 2));
  // Rows as a double first: a gap far taller than the period would overflow an int; more rows
  // than bubbles is never useful.
  const double rows_fit = std::floor(ly / (spacing * std::sqrt(3.0) / 2));
  int rows = rows_fit >= 1 ? static_cast<int>(std::min<double>(rows_fit, f.count)) : 1;
  int cols = (f.count + rows - 1) / rows;
  while (rows > 1 && static_cast<double>(cols) / rows < 0.5 * lx / ly) {
    --rows;
    cols = (f.count + rows - 1) / rows;
  }
  const double ax = lx / cols, ay = ly / rows;
  const double nearest = rows > 1 ? std::min(ax, std::hypot(0.5 * ax, ay)) : ax;
  const double fit = std::min(0.5 * nearest, 0.5 * ay);  // ring radius that touches nothing
  std::vector<int> order(static_cast<std::size_t>(rows) * cols);
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t i = order.size(); i > 1; --i)  // Fisher-Yates: which sites stay empty
    std::swap(order[i - 1], order[static_cast<std::size_t>(next_uniform(rng) * i)]);
  std::sort(order.begin(), order.begin() + f.count);
  for (int b = 0; b < f.count; ++b) {
    const int site = order[b], r = site / cols, c = site % cols;
    const Vec2 center{(c + 0.5 + 0.5 * (r % 2)) * ax, s.walls[0].y + (r + 0.5) * ay};
    const double ring_radius = f.initial_scale * fit * radius[b] / r_max;
    const int nodes = nodes_of(radius[b]);
    const double phase = 2 * pi * next_uniform(rng) / nodes;
    auto ring = ellipse_ring(center, ring_radius, nodes, 1.0, phase);
    s.add_bubble(ring, {}, radius[b], nominal_gas_constant(s, radius[b]));
  }
  s.wrap_bubbles();
}

}  // namespace dysmal
