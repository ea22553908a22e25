// The entity-component store: adding bubbles, node masses, periodic wrapping.
#include "engine/State.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace dysmal {

namespace {
// Appends nodes [first, first + n) of `from` to `to`, every component, as bubble `id`'s.
void append_nodes(NodeArrays& to, const NodeArrays& from, int first, int n, int id) {
  for (int k = first; k < first + n; ++k) {
    to.x.push_back(from.x[k]), to.y.push_back(from.y[k]);
    to.vx.push_back(from.vx[k]), to.vy.push_back(from.vy[k]);
    to.fx.push_back(from.fx[k]), to.fy.push_back(from.fy[k]);
    to.mass.push_back(from.mass[k]);
    to.segment_weight.push_back(from.segment_weight[k]);
    to.bubble.push_back(id);
  }
}
}  // namespace

int State::add_bubble(const std::vector<Vec2>& ring, const std::vector<Vec2>& velocity,
                      double nominal_radius, double gas_constant) {
  if (ring.size() < 3) throw std::invalid_argument("a bubble needs at least 3 nodes");
  const int id = static_cast<int>(bubbles.size());
  bubbles.first.push_back(static_cast<int>(nodes.size()));
  bubbles.count.push_back(static_cast<int>(ring.size()));
  bubbles.nominal_radius.push_back(nominal_radius);
  bubbles.gas_constant.push_back(gas_constant);
  bubbles.born.push_back(BubbleArrays::kNotBorn);
  for (std::size_t k = 0; k < ring.size(); ++k) {
    nodes.x.push_back(ring[k].x);
    nodes.y.push_back(ring[k].y);
    nodes.vx.push_back(velocity.empty() ? 0.0 : velocity[k].x);
    nodes.vy.push_back(velocity.empty() ? 0.0 : velocity[k].y);
    nodes.fx.push_back(0);
    nodes.fy.push_back(0);
    nodes.mass.push_back(0);
    nodes.segment_weight.push_back(1);
    nodes.bubble.push_back(id);
  }
  ++topology;
  return id;
}

void State::replace_bubble(int b, const std::vector<BubbleSpec>& parts) {
  if (b < 0 || std::size_t(b) >= bubbles.size())
    throw std::out_of_range("replace_bubble: no such bubble");
  if (parts.empty())
    throw std::invalid_argument("replace_bubble: no parts (removing a bubble is not supported)");
  for (const BubbleSpec& p : parts) {
    if (p.ring.size() < 3) throw std::invalid_argument("a bubble needs at least 3 nodes");
    if ((!p.velocity.empty() && p.velocity.size() != p.ring.size()) ||
        (!p.mass.empty() && p.mass.size() != p.ring.size()) ||
        (!p.weight.empty() && p.weight.size() != p.ring.size()))
      throw std::invalid_argument(
          "replace_bubble: velocities, masses and weights need one entry per node");
  }
  NodeArrays old = std::move(nodes);
  nodes = NodeArrays{};
  const std::size_t total = old.size() - bubbles.count[b] + [&] {
    std::size_t n = 0;
    for (const BubbleSpec& p : parts) n += p.ring.size();
    return n;
  }();
  for (auto* v : {&nodes.x, &nodes.y, &nodes.vx, &nodes.vy, &nodes.fx, &nodes.fy, &nodes.mass,
                  &nodes.segment_weight})
    v->reserve(total);
  nodes.bubble.reserve(total);
  std::vector<int> need_masses;  // parts given without masses
  auto put = [&](int id, const BubbleSpec& p) {
    bubbles.first[id] = static_cast<int>(nodes.size());
    bubbles.count[id] = static_cast<int>(p.ring.size());
    bubbles.nominal_radius[id] = p.nominal_radius;
    bubbles.gas_constant[id] = p.gas_constant;
    bubbles.born[id] = p.born;
    for (std::size_t k = 0; k < p.ring.size(); ++k) {
      nodes.x.push_back(p.ring[k].x), nodes.y.push_back(p.ring[k].y);
      nodes.vx.push_back(p.velocity.empty() ? 0.0 : p.velocity[k].x);
      nodes.vy.push_back(p.velocity.empty() ? 0.0 : p.velocity[k].y);
      nodes.fx.push_back(0), nodes.fy.push_back(0);
      nodes.mass.push_back(p.mass.empty() ? 0.0 : p.mass[k]);
      nodes.segment_weight.push_back(p.weight.empty() ? 1.0 : p.weight[k]);
      nodes.bubble.push_back(id);
    }
    if (p.mass.empty()) need_masses.push_back(id);
  };
  const std::size_t before = bubbles.size();
  for (std::size_t id = 0; id < before; ++id) {
    if (int(id) == b) {
      put(b, parts[0]);
      continue;
    }
    const int first = bubbles.first[id], n = bubbles.count[id];
    bubbles.first[id] = static_cast<int>(nodes.size());
    append_nodes(nodes, old, first, n, static_cast<int>(id));
  }
  for (std::size_t k = 1; k < parts.size(); ++k) {
    const int id = static_cast<int>(bubbles.size());
    bubbles.first.push_back(0), bubbles.count.push_back(0);
    bubbles.nominal_radius.push_back(0), bubbles.gas_constant.push_back(0);
    bubbles.born.push_back(BubbleArrays::kNotBorn);
    put(id, parts[k]);
  }
  for (const int id : need_masses) update_masses(id, id + 1);
  ++topology;
  ++version;
}

void State::reorder_bubbles(const std::vector<int>& order) {
  const std::size_t nb = bubbles.size();
  if (order.size() != nb)
    throw std::invalid_argument("reorder_bubbles: the order names " + std::to_string(order.size()) +
                                " bubbles, the state has " + std::to_string(nb));
  std::vector<char> seen(nb, 0);
  for (const int b : order) {
    if (b < 0 || std::size_t(b) >= nb || seen[std::size_t(b)])
      throw std::invalid_argument("reorder_bubbles: the order is not a permutation of the bubbles");
    seen[std::size_t(b)] = 1;
  }
  const NodeArrays old = std::move(nodes);
  const BubbleArrays old_b = std::move(bubbles);
  nodes = NodeArrays{};
  bubbles = BubbleArrays{};
  for (auto* v : {&nodes.x, &nodes.y, &nodes.vx, &nodes.vy, &nodes.fx, &nodes.fy, &nodes.mass,
                  &nodes.segment_weight})
    v->reserve(old.size());
  nodes.bubble.reserve(old.size());
  for (std::size_t id = 0; id < nb; ++id) {
    const int from = order[id], first = old_b.first[from], n = old_b.count[from];
    bubbles.first.push_back(static_cast<int>(nodes.size()));
    bubbles.count.push_back(n);
    bubbles.nominal_radius.push_back(old_b.nominal_radius[from]);
    bubbles.gas_constant.push_back(old_b.gas_constant[from]);
    bubbles.born.push_back(old_b.born[from]);
    append_nodes(nodes, old, first, n, static_cast<int>(id));
  }
  ++topology;
  ++version;
}

void State::update_masses() { update_masses(0, bubbles.size()); }

void State::update_masses(std::size_t b_begin, std::size_t b_end) {
  const double per_length = materials.density * materials.mass_thickness * box.depth;
  double* m = nodes.mass.data();
  const double* x = nodes.x.data();
  const double* y = nodes.y.data();
  for (std::size_t b = b_begin; b < b_end; ++b) {
    const int first = bubbles.first[b], n = bubbles.count[b];
    for (int k = 0; k < n; ++k) m[first + k] = 0;
    for (int k = 0; k < n; ++k) {
      const int i = first + k, j = first + (k + 1) % n;
      const double half = 0.5 * per_length * length(x[j] - x[i], y[j] - y[i]);
      m[i] += half;
      m[j] += half;
    }
  }
}

void State::clear_forces() {
  std::fill(nodes.fx.begin(), nodes.fx.end(), 0.0);
  std::fill(nodes.fy.begin(), nodes.fy.end(), 0.0);
  for (auto& w : walls) w.clear_forces();
}

void State::wrap_bubbles() {
  if (!box.periodic_x) return;
  for (std::size_t b = 0; b < bubbles.size(); ++b) {
    // The mean node x decides (cheap, every step); a whole bubble moves, never a single node.
    double cx = 0;
    for (int k = 0; k < bubbles.count[b]; ++k) cx += nodes.x[bubbles.first[b] + k];
    cx /= bubbles.count[b];
    double shift = 0;
    if (cx < 0) shift = box.length_x;
    if (cx >= box.length_x) shift = -box.length_x;
    if (shift == 0) continue;
    const int first = bubbles.first[b], n = bubbles.count[b];
    for (int k = 0; k < n; ++k) nodes.x[first + k] += shift;
  }
}

double perturb_node_positions(State& s, std::uint64_t seed, double size) {
  std::mt19937_64 rng(seed);  // the engine is specified to give the same sequence everywhere
  auto unit = [&] { return double(rng() >> 11) * 0x1.0p-53; };  // in [0, 1), 53 random bits
  double largest = 0;
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    const double r = size * std::sqrt(unit()), a = 2 * M_PI * unit();
    s.nodes.x[i] += r * std::cos(a);
    s.nodes.y[i] += r * std::sin(a);
    largest = std::max(largest, r);
  }
  ++s.version;  // the nodes moved outside the integrator
  return largest;
}

}  // namespace dysmal
