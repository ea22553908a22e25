// The entity-component store: nodes, bubbles and walls as structure-of-arrays components.
// Modules read and write these arrays; they never see each other.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace dysmal {

struct Vec2 {
  double x = 0, y = 0;
};

// Length of (x, y). std::hypot guards against overflow at 1e154 and costs several times more;
// lengths here are micrometres to centimetres.
inline double length(double x, double y) { return std::sqrt(x * x + y * y); }

// Node components: one entry per polygon node, bubble by bubble, contiguous.
struct NodeArrays {
  std::vector<double> x, y;    // position (m); a bubble's nodes are never wrapped individually
  std::vector<double> vx, vy;  // velocity (m/s)
  std::vector<double> fx, fy;  // force accumulated this evaluation (N)
  std::vector<double> mass;    // kg
  // Material weight of the segment that starts at this node: N times the fraction of its
  // bubble's surface material the segment carries (spec 4b). 1 for every segment until outline
  // redistribution hands material from one segment to the next; Eq. 1's tension reads it.
  std::vector<double> segment_weight;
  std::vector<int> bubble;     // owning bubble entity
  std::size_t size() const { return x.size(); }
};

// Bubble entities: each owns the node range [first, first + count); segment k of a bubble joins
// its node k to node (k + 1) mod count, so segments are implicit in the ring.
struct BubbleArrays {
  std::vector<int> first, count;
  std::vector<double> nominal_radius;  // R_b (m)
  std::vector<double> gas_constant;    // w_b = p_in * V (J)
  // The time (s) of the break-up that made the bubble; kNotBorn for a bubble of the scene.
  std::vector<double> born;
  static constexpr double kNotBorn = -1e300;
  std::size_t size() const { return first.size(); }
};

// A flat rigid wall y = position, moving along x; it accumulates the force it receives.
struct Wall {
  std::string name;      // "bottom" or "top"
  double y = 0;          // m
  double normal_y = 1;   // unit normal pointing into the fluid (+1 bottom, -1 top)
  double velocity_x = 0; // m/s
  double velocity_y = 0; // m/s (a closing or opening gap); the wall moves with it
  double elastic_fx = 0, elastic_fy = 0, viscous_fx = 0, viscous_fy = 0;  // N, this evaluation
  void clear_forces() { elastic_fx = elastic_fy = viscous_fx = viscous_fy = 0; }
};

struct Box {
  bool periodic_x = false;
  double length_x = 0;  // m, period in x when periodic_x
  double depth = 2e-3;  // dz (m)
  // Minimum-image x difference.
  double wrap_dx(double dx) const {
    if (!periodic_x) return dx;
    // Within half a length nearbyint(dx / length_x) is 0 (ties round to even): the same value
    // without the library call, which the contact loops make once per candidate.
    const double half = 0.5 * length_x;
    if (dx >= -half && dx <= half) return dx;
    return dx - length_x * std::nearbyint(dx / length_x);
  }
};

struct Materials {
  double surface_tension = 0.014;  // sigma (N/m)
  double viscosity = 1.8e-3;       // mu (Pa s)
  double density = 1000;           // rho (kg/m^3)
  double p_out = 1e5;              // carrier pressure (Pa)
  double mass_thickness = 1e-5;    // film thickness in the node mass rho*d_e*l*dz (m)
  bool mass_current = false;       // masses from current lengths every step, else initial (default)
};

// What the contact modules found in their last evaluation, for observables and health checks.

// The power budget's channels (spec 6), as energies (J) summed step by step since the run
// began: the health observable reports their rates over its sampling interval. Each is energy
// put into the foam, except `films` (energy the films dissipate, >= 0).
struct EnergyLedger {
  double walls = 0;            // the walls' work on the foam
  double films = 0;            // dissipated in the films between bubbles and against the walls
  double nonconservative = 0;  // the forces' work beyond the change of their stored energies
                               // (the surface tension's, spec 6)
  double post_kinetic = 0;     // post-step modules: the kinetic energy they changed
  double post_stored = 0;      // post-step modules: the stored energies they changed, measured
                               // every `budget_every` steps and counted for the steps between
  bool any() const {
    return walls != 0 || films != 0 || nonconservative != 0 || post_kinetic != 0 ||
           post_stored != 0;
  }
};

class State {
 public:
  NodeArrays nodes;
  BubbleArrays bubbles;
  std::vector<Wall> walls;
  Box box;
  Materials materials;
  EnergyLedger ledger;
  double time = 0;
  std::int64_t step = 0;
  // Bumped by any module that moves nodes or changes their count outside the integrator (a
  // post-step module, a restore): caches that depend on positions (an integrator's forces of
  // the last evaluation) compare it with the version they were built at.
  std::uint64_t version = 0;
  // Bumped whenever the count or the order of bubbles or nodes changes (add_bubble,
  // replace_bubble: a break-up, a restore). Every cache built on the rings' layout (neighbour
  // lists, film candidates, wall lists, ring links, scratch sized per ring) keeps the topology it
  // was built at and rebuilds when it differs, even where the node count happens to be the same.
  std::uint64_t topology = 0;

  // Appends a bubble entity with the given counter-clockwise ring of nodes; returns its id.
  int add_bubble(const std::vector<Vec2>& ring, const std::vector<Vec2>& velocity,
                 double nominal_radius, double gas_constant);
  // One bubble as replace_bubble takes it: its ring, velocities, node masses and segment weights
  // (one per node; empty velocities are zero, empty masses are set by update_masses from the
  // lengths, empty weights are 1).
  struct BubbleSpec {
    std::vector<Vec2> ring, velocity;
    std::vector<double> mass, weight;
    double nominal_radius = 0, gas_constant = 0;
    double born = BubbleArrays::kNotBorn;
  };
  // Replaces bubble b by parts: parts[0] takes b's id and its place in the node arrays, the
  // others are appended as new bubbles (ids bubble_count(), ...). Nodes after b move; forces of
  // the new nodes are zero and their segment weights the parts' own (1 where not given). Bumps
  // topology and version.
  void replace_bubble(int b, const std::vector<BubbleSpec>& parts);
  // Renumbers the bubbles: bubble k afterwards is bubble order[k] before (order must be a
  // permutation of 0 .. bubble_count()-1). Every node and bubble component moves with its
  // bubble, each ring keeps its node order, and nodes are numbered bubble by bubble as always.
  // Bumps topology and version.
  void reorder_bubbles(const std::vector<int>& order);
  // Node masses from segment lengths: m_k = rho d_e l_k dz, half of each segment to each node.
  void update_masses();
  // The same for bubbles [b0, b1) only (a thread's share).
  void update_masses(std::size_t b0, std::size_t b1);
  void clear_forces();
  std::size_t node_count() const { return nodes.size(); }
  std::size_t bubble_count() const { return bubbles.size(); }
  // Moves every bubble whose centroid left [0, Lx) back by one period (periodic boxes only).
  void wrap_bubbles();
  // Node before / after node i in its bubble's ring.
  int prev_node(int i) const {
    const int b = nodes.bubble[i], first = bubbles.first[b];
    return i == first ? first + bubbles.count[b] - 1 : i - 1;
  }
  int next_node(int i) const {
    const int b = nodes.bubble[i], first = bubbles.first[b];
    return i + 1 == first + bubbles.count[b] ? first : i + 1;
  }
};

// Moves every node by a pseudo-random vector, uniform in the disc of radius `size` (m), drawn from
// a generator seeded with `seed` (the same displacements on every platform for a seed). For
// restarting a run on a neighbouring trajectory, e.g. after a rare fold (docs/breakup.md,
// "Retrying a fold"); positions only, so area and gas amount change by about size / R.
// Returns the largest displacement made.
double perturb_node_positions(State& s, std::uint64_t seed, double size);

}  // namespace dysmal
