// Bubble-wall contacts (spec section 3): the same force laws with the wall as the second body;
// each wall accumulates the elastic and viscous force it receives.
#include <cmath>
#include <fmt/format.h>
#include <optional>

#include "engine/Registry.h"
#include "engine/Simulation.h"
#include "forces/ContactParams.h"

namespace dysmal {

class WallContact : public Force, public HealthCheck {
 public:
  WallContact(Params& p, const BuildContext& ctx) : c_(read_contact_params(p, ctx.state)) {
    // "nearest" (the spec): the segment's elastic force from its nearer node's distance, split
    // by halves. "per_node" (a variant for study, docs/model.md): each node carries half the
    // projected length at its own distance, k_e (l_con/2) dz (1 - h_i/d_e), the gradient of
    // sum_i k_e (l_con/2) dz (d_e - h_i)^2 / (2 d_e) at fixed l_con.
    per_node_ = p.choice("elastic_law", "nearest", {"nearest", "per_node"}) == "per_node";
    if (ctx.state.walls.empty())
      p.fail("type", "wall_contact needs walls: set scene.box.walls to true");
  }

  void compute(State& s) override {
    auto& n = s.nodes;
    long long contacts = 0;
    double min_film = INFINITY, dissipated = 0;
    for (auto& wall : s.walls) {
      const Vec2 v_wall{wall.velocity_x, wall.velocity_y};
      const double reach = c_.range();
      for (std::size_t b = 0; b < s.bubble_count(); ++b) {
        const int first = s.bubbles.first[b], count = s.bubbles.count[b];
        for (int k = 0; k < count; ++k) {
          const int i = first + k, j = (k + 1 == count) ? first : i + 1;
          const double hi = (n.y[i] - wall.y) * wall.normal_y, hj = (n.y[j] - wall.y) * wall.normal_y;
          if (std::min(hi, hj) >= reach) continue;
          const ContactGeometry g = wall_geometry({n.x[i], n.y[i]}, {n.x[j], n.y[j]}, wall.y, wall.normal_y);
          if (g.crossing) {
            if (!crossing_)
              crossing_ = fmt::format("node {} of bubble {} is through the {} wall (y = {:.6g} m)",
                                      (hi <= hj ? i : j) - first, b, wall.name, wall.y);
            continue;
          }
          const Vec2 va{0.5 * (n.vx[i] + n.vx[j]), 0.5 * (n.vy[i] + n.vy[j])};
          const ContactForce f = contact_force(g, va, v_wall, c_);
          if (!f.active) continue;
          ++contacts;
          min_film = std::min(min_film, g.distance);
          dissipated += f.dissipated;
          Vec2 ei{0.5 * f.elastic.x, 0.5 * f.elastic.y}, ej = ei;
          if (per_node_) {
            const double push = c_.k_e * 0.5 * g.overlap * c_.depth * wall.normal_y;
            ei = {0, hi < c_.d_e ? push * (1 - hi / c_.d_e) : 0.0};
            ej = {0, hj < c_.d_e ? push * (1 - hj / c_.d_e) : 0.0};
          }
          n.fx[i] += ei.x + 0.5 * f.viscous.x, n.fy[i] += ei.y + 0.5 * f.viscous.y;
          n.fx[j] += ej.x + 0.5 * f.viscous.x, n.fy[j] += ej.y + 0.5 * f.viscous.y;
          wall.elastic_fx -= ei.x + ej.x, wall.elastic_fy -= ei.y + ej.y;
          wall.viscous_fx -= f.viscous.x, wall.viscous_fy -= f.viscous.y;
        }
      }
    }
    s.contacts.wall_pairs = contacts;
    s.contacts.min_film_wall = min_film;
    s.contacts.dissipated_wall = dissipated;
    dissipated_ = dissipated;
  }

  std::optional<std::string> check(const State&) override { return crossing_; }
  // A wall contact is a single-sided spring: omega = sqrt(k_e / (rho d_m d_e)).
  double max_frequency(const State& s) const override { return contact_frequency(c_, s) / std::sqrt(2.0); }
  double dissipated_power() const override { return dissipated_; }

 private:
  ContactParams c_;
  bool per_node_ = false;
  std::optional<std::string> crossing_;
  double dissipated_ = 0;
};

DYSMAL_REGISTER_FORCE("wall_contact", WallContact,
                      "Eq. 3 and 4 between bubble segments and the walls; walls record forces")

}  // namespace dysmal
