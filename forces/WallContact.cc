// Bubble-wall contacts (spec section 3): the same force laws with the wall as the second body;
// each wall accumulates the elastic and viscous force it receives.
#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <vector>

#include "engine/Module.h"
#include "engine/Registry.h"
#include "engine/ThreadPool.h"
#include "forces/ContactParams.h"
#include "forces/laws/FilmLaw.h"
#include "forces/laws/WallSegmentLaw.h"

namespace dysmal {

class WallContact : public Force, public HealthCheck {
 public:
  WallContact(Params& p, const BuildContext& ctx)
      : c_(read_contact_params(p, ctx.state)), pool_(ctx.pool) {
    // "film" (spec 3a, the default): each node at its own gap over its share of the outline,
    // the viscous part against the wall's velocity at the same node. The segment-mode laws of
    // version 1 (forces/laws/WallSegmentLaw.h) are a table keyed by name.
    std::vector<std::string> names{"film"};
    for (const SegmentLaw& l : kSegmentLaws) names.push_back(l.name);
    const std::string law = p.choice("elastic_law", "film", names);
    film_ = law == "film";
    for (const SegmentLaw& l : kSegmentLaws)
      if (law == l.name) split_ = l.split;
    if (ctx.state.walls.empty())
      p.fail("type", "wall_contact needs walls: set scene.box.walls to true");
  }

  // Bubbles in blocks, one per thread: a segment's two nodes belong to its bubble, so threads
  // write disjoint nodes; the walls' forces and the tallies are summed per thread and then in
  // thread order (the same thread count reproduces itself bit for bit).
  void compute(State& s) override {
    const int threads = pool_ ? pool_->size() : 1;
    tallies_.resize(threads);
    const std::size_t walls = s.walls.size();
    const bool refresh = film_ && near_walls_stale(s, threads);
    if (refresh) prepare_near_walls(s, threads);
    auto work = [&](int t) {
      Tally& tally = tallies_[t];
      tally.contacts = 0, tally.min_film = INFINITY, tally.dissipated = 0;
      tally.crossing.reset();
      tally.wall.assign(walls, WallSum{});  // allocates on the first step only
      auto& n = s.nodes;
      const double reach = c_.range();
      const auto [b0, b1] = ThreadPool::block(s.bubble_count(), t, threads);
      if (film_ && refresh) list_near_walls(s, t, b0, b1);
      for (std::size_t w = 0; w < walls; ++w) {
        const Wall& wall = s.walls[w];
        WallSum& sum = tally.wall[w];
        const Vec2 v_wall{wall.velocity_x, wall.velocity_y};
        if (film_) {
          film_wall(s, wall, near_[t][w], tally, sum);
          continue;
        }
        for (std::size_t b = b0; b < b1; ++b) {
          const int first = s.bubbles.first[b], count = s.bubbles.count[b];
          for (int k = 0; k < count; ++k) {
            const int i = first + k, j = (k + 1 == count) ? first : i + 1;
            const double hi = (n.y[i] - wall.y) * wall.normal_y, hj = (n.y[j] - wall.y) * wall.normal_y;
            if (std::min(hi, hj) >= reach) continue;
            if (std::min(hi, hj) <= 0) {
              if (!tally.crossing)
                tally.crossing = fmt::format("node {} of bubble {} is through the {} wall (y = {:.6g} m)",
                                             (hi <= hj ? i : j) - first, b, wall.name, wall.y);
              continue;
            }
            const Vec2 va{0.5 * (n.vx[i] + n.vx[j]), 0.5 * (n.vy[i] + n.vy[j])};
            const double overlap = std::abs(n.x[j] - n.x[i]);
            const WallSegmentForce f =
                wall_segment_law(hi, hj, overlap, wall.normal_y, va, v_wall, c_);
            if (!f.active) continue;
            ++tally.contacts;
            tally.min_film = std::min(tally.min_film, std::min(hi, hj));
            tally.dissipated += f.dissipated;
            const WallSplit e = split_(f, hi, hj, overlap, wall.normal_y, c_);
            const Eigen::Vector2d half_viscous = 0.5 * f.viscous;
            n.fx[i] += e.on_i.x() + half_viscous.x(), n.fy[i] += e.on_i.y() + half_viscous.y();
            n.fx[j] += e.on_j.x() + half_viscous.x(), n.fy[j] += e.on_j.y() + half_viscous.y();
            sum.elastic_x -= e.on_i.x() + e.on_j.x(), sum.elastic_y -= e.on_i.y() + e.on_j.y();
            sum.viscous_x -= f.viscous.x(), sum.viscous_y -= f.viscous.y();
          }
        }
      }
    };
    if (pool_ && threads > 1) pool_->run(work);
    else work(0);
    long long contacts = 0;
    double min_film = INFINITY, dissipated = 0;
    for (const Tally& t : tallies_) {
      contacts += t.contacts;
      min_film = std::min(min_film, t.min_film);
      dissipated += t.dissipated;
      if (!crossing_ && t.crossing) crossing_ = t.crossing;
      for (std::size_t w = 0; w < walls; ++w) {
        Wall& wall = s.walls[w];
        wall.elastic_fx += t.wall[w].elastic_x, wall.elastic_fy += t.wall[w].elastic_y;
        wall.viscous_fx += t.wall[w].viscous_x, wall.viscous_fy += t.wall[w].viscous_y;
      }
    }
    pairs_ = contacts, min_film_ = min_film;
    dissipated_ = dissipated;
  }

  std::optional<std::string> check(const State&) override { return crossing_; }
  // A wall contact is a single-sided spring: omega = sqrt(k_e / (rho d_m d_e)).
  double max_frequency(const State& s) const override { return contact_frequency(c_, s) / std::sqrt(2.0); }
  double dissipated_power() const override { return dissipated_; }
  double film_thickness() const override { return c_.d_e; }
  std::vector<SharedParameter> shared_parameters() const override { return film_parameters(c_); }
  void quantities(std::vector<Quantity>& out) const override {
    out.insert(out.end(), {{"wall_pairs", double(pairs_)},
                           {"min_film_wall", min_film_},
                           {"power_dissipated_wall", dissipated_}});
  }
  // The film energy against the walls (the film law's potential; the other laws store none that
  // their forces conserve, and report none).
  double potential_energy(const State& s) const override {
    if (!film_) return std::nan("");
    double u = 0;
    for (const Wall& wall : s.walls)
      for (std::size_t b = 0; b < s.bubble_count(); ++b) {
        const int first = s.bubbles.first[b], count = s.bubbles.count[b];
        for (int k = 0; k < count; ++k) {
          const int i = first + k;
          const double h = (s.nodes.y[i] - wall.y) * wall.normal_y;
          if (h >= c_.d_e || h <= 0) continue;
          const int ip = s.prev_node(i), in = s.next_node(i);
          NodeGap g;
          g.gap = h, g.ny = wall.normal_y;
          const double share = node_share({s.nodes.x[ip], s.nodes.y[ip]}, {s.nodes.x[i], s.nodes.y[i]},
                                          {s.nodes.x[in], s.nodes.y[in]});
          u += film_force(g, share, 1.0, {0, 0}, {0, 0}, c_).energy;
        }
      }
    return u;
  }

 private:
  // The segment-mode laws (forces/laws/WallSegmentLaw.h), by name.
  using Split = WallSplit (*)(const WallSegmentForce&, double, double, double, double,
                              const ContactParams&);
  struct SegmentLaw {
    const char* name;
    Split split;
  };
  static constexpr SegmentLaw kSegmentLaws[] = {{NearestWallLaw::name, &NearestWallLaw::split},
                                                {PerNodeWallLaw::name, &PerNodeWallLaw::split}};

  struct WallSum {
    double elastic_x = 0, elastic_y = 0, viscous_x = 0, viscous_y = 0;
  };
  struct Tally {
    long long contacts = 0;
    double min_film = INFINITY, dissipated = 0;
    std::optional<std::string> crossing;
    std::vector<WallSum> wall;
  };

  // The nodes near the walls, listed so that the film law does not visit every node on every
  // step (it cost 6.5 % of the standard scene's step, docs/performance.md): per thread and wall, in
  // node order, the nodes of the thread's bubbles within range + kWallSkin of the wall. Exact: a
  // node left out was range + skin away, and the list is remade before any node or wall has moved
  // skin / 2 in y since it was made, so it is still beyond range. The same nodes in the same
  // order as the full scan: the same bits.
  static constexpr double kWallSkin = 1e-4;  // m: 5 ranges of the seed's films
  bool near_walls_stale(const State& s, int threads) {
    const std::size_t n = s.node_count();
    if (near_threads_ != threads || near_topology_ != s.topology || ref_y_.size() != n ||
        ref_wall_y_.size() != s.walls.size())
      return true;
    const double half = 0.5 * kWallSkin;
    for (std::size_t w = 0; w < s.walls.size(); ++w)
      if (std::abs(s.walls[w].y - ref_wall_y_[w]) > half) return true;
    const double* y = s.nodes.y.data();
    const double* r = ref_y_.data();
    std::size_t moved = 0;  // a count, so that GCC vectorises it
    for (std::size_t i = 0; i < n; ++i) moved += std::abs(y[i] - r[i]) > half;
    return moved > 0;
  }
  void list_near_walls(const State& s, int t, std::size_t b0, std::size_t b1) {
    const double reach = c_.range() + kWallSkin;
    for (std::size_t w = 0; w < s.walls.size(); ++w) {
      std::vector<int>& list = near_[t][w];
      list.clear();
      const Wall& wall = s.walls[w];
      for (std::size_t b = b0; b < b1; ++b)
        for (int i = s.bubbles.first[b], end = i + s.bubbles.count[b]; i < end; ++i)
          if ((s.nodes.y[i] - wall.y) * wall.normal_y < reach) list.push_back(i);
    }
    if (b1 > b0) {
      const std::size_t i0 = s.bubbles.first[b0],
                        i1 = s.bubbles.first[b1 - 1] + s.bubbles.count[b1 - 1];
      std::copy(s.nodes.y.begin() + i0, s.nodes.y.begin() + i1, ref_y_.begin() + i0);
    }
  }
  void prepare_near_walls(const State& s, int threads) {
    near_.resize(threads);
    for (auto& per_wall : near_) per_wall.resize(s.walls.size());
    ref_y_.resize(s.node_count());
    ref_wall_y_.resize(s.walls.size());
    for (std::size_t w = 0; w < s.walls.size(); ++w) ref_wall_y_[w] = s.walls[w].y;
    near_threads_ = threads;
    near_topology_ = s.topology;
  }

  // The film law against one wall for the listed nodes: the wall is the facing body, with no
  // second side (a wall has no nodes), so U_i = w_i dz k_e d_e (1 - h_i/d_e)^2 / 2.
  void film_wall(State& s, const Wall& wall, const std::vector<int>& nodes, Tally& tally,
                 WallSum& sum) const {
    auto& n = s.nodes;
    const double reach = c_.range();
    const Vec2 v_wall{wall.velocity_x, wall.velocity_y};
    for (const int i : nodes) {
      const int b = n.bubble[i], first = s.bubbles.first[b], count = s.bubbles.count[b],
                k = i - first;
      const double h = (n.y[i] - wall.y) * wall.normal_y;
      if (h >= reach) continue;
      if (h <= 0) {
        if (!tally.crossing)
          tally.crossing = fmt::format("node {} of bubble {} is through the {} wall (y = {:.6g} m)",
                                       k, b, wall.name, wall.y);
        continue;
      }
      const int ip = k == 0 ? first + count - 1 : i - 1, in = k + 1 == count ? first : i + 1;
      const Vec2 xp{n.x[ip], n.y[ip]}, xi{n.x[i], n.y[i]}, xn{n.x[in], n.y[in]};
      const double share = node_share(xp, xi, xn);
      NodeGap g;
      g.gap = h, g.nx = 0, g.ny = wall.normal_y;
      const FilmForce f = film_force(g, share, 1.0, {n.vx[i], n.vy[i]}, v_wall, c_);
      ++tally.contacts;
      tally.min_film = std::min(tally.min_film, h);
      tally.dissipated += f.dissipated;
      // The wall's share of the force: elastic along the normal, viscous the rest.
      const double elastic_y =
          h < c_.d_e ? share * c_.depth * c_.k_e * (1 - h / c_.d_e) * wall.normal_y : 0.0;
      Vec2 on_prev{0, 0}, on_node = f.on_node, on_next{0, 0};
      add_share_gradient(xp, xi, xn, f.share_gradient, on_prev, on_node, on_next);
      n.fx[i] += on_node.x, n.fy[i] += on_node.y;
      n.fx[ip] += on_prev.x, n.fy[ip] += on_prev.y;
      n.fx[in] += on_next.x, n.fy[in] += on_next.y;
      sum.elastic_y -= elastic_y;
      sum.viscous_x -= f.on_node.x;
      sum.viscous_y -= f.on_node.y - elastic_y;
    }
  }
  ContactParams c_;
  ThreadPool* pool_;
  std::vector<Tally> tallies_;
  std::vector<std::vector<std::vector<int>>> near_;  // [thread][wall]: nodes near the wall
  std::vector<double> ref_y_, ref_wall_y_;           // y of the nodes and walls at the listing
  int near_threads_ = -1;
  std::uint64_t near_topology_ = ~std::uint64_t(0);  // State::topology of the lists
  bool film_ = false;                     // elastic_law "film" (spec 3a): per-node collocation
  Split split_ = &NearestWallLaw::split;  // the segment-mode law otherwise
  std::optional<std::string> crossing_;
  double dissipated_ = 0;
  long long pairs_ = 0;  // films within range at the last compute()
  double min_film_ = INFINITY;
};

DYSMAL_REGISTER_FORCE("wall_contact", WallContact,
                      "films at the walls: the film law (spec 3a, default) or version 1 by segments; walls record forces")

}  // namespace dysmal
