// Bubble-bubble contacts (spec section 3): elastic and viscous film forces between segments of
// different bubbles, over a Verlet list, in parallel with per-thread force buffers.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "engine/Geometry.h"
#include "engine/Module.h"
#include "engine/Registry.h"
#include "engine/ThreadPool.h"
#include "forces/ContactParams.h"
#include "forces/FilmLoop.h"
#include "forces/PairKernel.h"
#include "forces/SegmentNeighbours.h"
#include "forces/laws/Eq4Law.h"
#include "forces/laws/GradientLaw.h"

namespace dysmal {

class SegmentContact : public Force, public HealthCheck {
 public:
  SegmentContact(Params& p, const BuildContext& ctx)
      : c_(read_contact_params(p, ctx.state)),
        law_(&find_law(p)),
        neighbours_(c_.range(), p.real("skin", law_->skin, Bound::non_negative()),
                    p.choice("neighbours", "verlet", {"verlet", "all_pairs"}) == "all_pairs",
                    p.flag("self_contact", false)),
        single_(p.choice("precision", "double", {"double", "single"}) == "single"),
        pool_(ctx.pool) {
    film_ = law_->compute_single == nullptr;
    if (film_ && p.flag("self_contact", false))
      p.fail("self_contact", "the film law acts between bubbles only; use elastic_law \"eq4\" for self contact");
    if (film_ && single_) p.fail("precision", "the film law runs in double precision only");
    // The loop is chosen once: one instantiation per law and precision, no branch per pair.
    compute_law_ = single_ ? law_->compute_single : law_->compute_double;
    energy_law_ = law_->energy;
    concentration_ = law_->concentration(c_);
    const int t = pool_->size();
    buffers_.resize(t);
    tallies_.resize(t);
  }

  void compute(State& s) override {
    const auto t0 = std::chrono::steady_clock::now();
    // The moved-node tests of the Verlet list and of the film filter in one pass, each thread
    // over its own block of nodes, which it wrote in the step before: two serial passes of the
    // calling thread over every node would pull the other threads' blocks into its cache. The
    // counts decide exactly as the tests over all nodes do (integers, in any order), and no
    // node moves between them and the film loop, so the bits are the same.
    const int threads = pool_->size();
    moved_.assign(2 * std::size_t(threads), 0);
    pool_->run([&](int t) {
      const auto [i0, i1] = ThreadPool::block(s.node_count(), t, threads);
      moved_[2 * t] = neighbours_.moved_nodes(s, i0, i1);
      if (film_) moved_[2 * t + 1] = film_loop_.moved_nodes(s, c_, i0, i1);
    });
    bool list_moved = false;
    film_moved_ = false;
    for (int t = 0; t < threads; ++t)
      list_moved |= moved_[2 * t] > 0, film_moved_ |= moved_[2 * t + 1] > 0;
    if (neighbours_.update(s, pool_, &list_moved)) ++measured_.neighbour_rebuilds;
    measured_.neighbour_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    measured_.listed_pairs = static_cast<long long>(neighbours_.pairs().size());
    (this->*compute_law_)(s);
  }

  // The segment-pair loop of the laws eq4 and gradient (forces/laws/), per-thread buffers.
  template <class Law, class Real>
  void compute_pairs(State& s) {
    const auto& pairs = neighbours_.pairs();
    const int threads = pool_->size();
    const std::size_t n = s.node_count();
    auto work = [&](int t) {
      auto& buf = buffers_[t];
      buf.fx.assign(n, 0.0);
      buf.fy.assign(n, 0.0);
      Tally tally;
      // Pairs by a fixed split of the first segment's index (the list is sorted by it), not of
      // the list's length: a list rebuilt at another moment gives each pair to the same thread.
      const auto [n0, n1] = ThreadPool::block(n, t, threads);
      auto first_of = [&](std::size_t seg) {
        return std::size_t(std::lower_bound(pairs.begin(), pairs.end(), int(seg),
                                            [](const SegmentPair& q, int a) { return q.a < a; }) -
                           pairs.begin());
      };
      const std::size_t p0 = first_of(n0), p1 = first_of(n1);
      const auto& x = s.nodes.x;
      const auto& y = s.nodes.y;
      const auto& vx = s.nodes.vx;
      const auto& vy = s.nodes.vy;
      const double range = c_.range();
      for (std::size_t k = p0; k < p1; ++k) {
        const int a = pairs[k].a, b = pairs[k].b;
        const int a1 = neighbours_.next(a), b1 = neighbours_.next(b);
        const double shift = s.box.wrap_dx(x[b] - x[a]) - (x[b] - x[a]);
        // Bounding boxes apart by the range in x or y: no force (exact, and cheap).
        const double bx0 = x[b] + shift, bx1 = x[b1] + shift;
        if (std::min(bx0, bx1) - std::max(x[a], x[a1]) >= range || std::min(x[a], x[a1]) - std::max(bx0, bx1) >= range ||
            std::min(y[b], y[b1]) - std::max(y[a], y[a1]) >= range || std::min(y[a], y[a1]) - std::max(y[b], y[b1]) >= range)
          continue;
        const Vec2 pa0{x[a], y[a]}, pa1{x[a1], y[a1]}, pb0{bx0, y[b]}, pb1{bx1, y[b1]};
        const Vec2 va{0.5 * (vx[a] + vx[a1]), 0.5 * (vy[a] + vy[a1])};
        const Vec2 vb{0.5 * (vx[b] + vx[b1]), 0.5 * (vy[b] + vy[b1])};
        PairForce f;
        const PairOutcome o = pair_kernel<Real, Law>(pa0, pa1, pb0, pb1, va, vb, c_, f);
        if (o == PairOutcome::none) continue;
        if (o == PairOutcome::crossing) {
          if (!tally.crossing) tally.crossing = std::make_pair(a, b);
          continue;
        }
        ++tally.contacts;
        tally.min_film = std::min(tally.min_film, f.distance);
        tally.dissipated += f.dissipated;
        buf.fx[a] += f.fx[0], buf.fy[a] += f.fy[0];
        buf.fx[a1] += f.fx[1], buf.fy[a1] += f.fy[1];
        buf.fx[b] += f.fx[2], buf.fy[b] += f.fy[2];
        buf.fx[b1] += f.fx[3], buf.fy[b1] += f.fy[3];
      }
      tallies_[t] = tally;
    };
    pool_->run(work);
    // Reduction in thread order for every node (each thread sums a block of nodes): a given
    // thread count reproduces itself bit for bit.
    pool_->for_blocks(n, [&](std::size_t i0, std::size_t i1) {
      double* fx = s.nodes.fx.data();
      double* fy = s.nodes.fy.data();
      for (int u = 0; u < threads; ++u) {
        const double* bx = buffers_[u].fx.data();
        const double* by = buffers_[u].fy.data();
        for (std::size_t i = i0; i < i1; ++i) fx[i] += bx[i], fy[i] += by[i];
      }
    });
    Tally total;
    for (const auto& t : tallies_) {
      total.contacts += t.contacts;
      total.min_film = std::min(total.min_film, t.min_film);
      total.dissipated += t.dissipated;
      if (!total.crossing && t.crossing) total.crossing = t.crossing;
    }
    measured_.pairs = total.contacts, measured_.min_film = total.min_film;
    if (total.crossing && !crossing_) crossing_ = describe_crossing(s, *total.crossing);
    dissipated_ = total.dissipated;
  }

  // The film law: node-segment candidates refreshed with the Verlet list, per-thread buffers.
  void compute_film(State& s) {
    if (film_built_at_ != neighbours_.rebuilds()) {
      film_loop_.rebuild(s, neighbours_, pool_);
      film_built_at_ = neighbours_.rebuilds();
    }
    const int threads = pool_->size();
    const std::size_t n = s.node_count();
    film_fx_.resize(threads), film_fy_.resize(threads);
    for (int t = 0; t < threads; ++t)
      film_fx_[t].resize(n), film_fy_[t].resize(n);  // zeroed by each thread
    const FilmTally total = film_loop_.evaluate(s, c_, pool_, &film_fx_, &film_fy_, &film_moved_);
    pool_->for_blocks(n, [&](std::size_t i0, std::size_t i1) {
      double* fx = s.nodes.fx.data();
      double* fy = s.nodes.fy.data();
      for (int u = 0; u < threads; ++u) {
        const double* bx = film_fx_[u].data();
        const double* by = film_fy_[u].data();
        for (std::size_t i = i0; i < i1; ++i) fx[i] += bx[i], fy[i] += by[i];
      }
    });
    measured_.pairs = total.contacts, measured_.min_film = total.min_film;
    if (total.crossing && !crossing_)
      crossing_ = describe_film_crossing(s, *total.crossing, total.min_film);
    dissipated_ = total.dissipated;
  }

  std::optional<std::string> check(const State&) override { return crossing_; }
  double max_frequency(const State& s) const override { return contact_frequency(c_, s, concentration_); }
  DtAdvice dt_advice() const override {
    if (law_->advised_dt <= 0) return {};
    return {law_->advised_dt,
            fmt::format("docs/model.md (\"Energy growth\") measured as adequate for "
                        "elastic_law \"{}\"",
                        law_->name)};
  }
  double dissipated_power() const override { return dissipated_; }
  double film_thickness() const override { return c_.d_e; }
  std::vector<SharedParameter> shared_parameters() const override { return film_parameters(c_); }
  void quantities(std::vector<Quantity>& out) const override {
    out.insert(out.end(), {{"bubble_pairs", double(measured_.pairs)},
                           {"min_film_bubble", measured_.min_film},
                           {"power_dissipated_bubble", dissipated_},
                           {"listed_pairs", double(measured_.listed_pairs)},
                           {"neighbour_rebuilds", double(measured_.neighbour_rebuilds)},
                           {"neighbour_seconds", measured_.neighbour_seconds}});
    if (film_)
      out.insert(out.end(), {{"film_candidates", double(film_loop_.candidate_count())},
                             {"film_candidates_near", double(film_loop_.near_candidates())},
                             {"film_filters", double(film_loop_.filters())}});
  }
  // The film energy sum of U = k_e dz d_e l_con (1 - l/d_e)^2 / 2 over the pairs in the
  // current state: the exact potential of elastic_law "gradient"; with Eq. 4 the energy the
  // films store, which Eq. 4's forces do not conserve (docs/model.md, "Energy growth"). Over the
  // Verlet list of the last force evaluation, still complete one step later (skin >> v dt).
  double potential_energy(const State& s) const override {
    if (neighbours_.pairs().empty() && neighbours_.rebuilds() == 0) return 0;
    if (film_) return film_loop_.evaluate(s, c_, pool_, nullptr, nullptr).energy;
    return (this->*energy_law_)(s);
  }
  template <class Law>
  double pair_energy(const State& s) const {
    double u = 0;
    const auto& x = s.nodes.x;
    const auto& y = s.nodes.y;
    for (const auto& pr : neighbours_.pairs()) {
      const int a = pr.a, b = pr.b, a1 = neighbours_.next(a), b1 = neighbours_.next(b);
      const double shift = s.box.wrap_dx(x[b] - x[a]) - (x[b] - x[a]);
      PairForce f;
      if (pair_kernel<double, Law>({x[a], y[a]}, {x[a1], y[a1]}, {x[b] + shift, y[b]}, {x[b1] + shift, y[b1]},
                                   {0, 0}, {0, 0}, c_, f) == PairOutcome::active)
        u += f.energy;
    }
    return u;
  }
  const SegmentNeighbours& neighbours() const { return neighbours_; }

 private:
  struct Buffer {
    std::vector<double> fx, fy;
  };
  struct Tally {
    long long contacts = 0;
    double min_film = INFINITY, dissipated = 0;
    std::optional<std::pair<int, int>> crossing;
  };
  static std::string describe_crossing(const State& s, std::pair<int, int> p) {
    const int ba = s.nodes.bubble[p.first], bb = s.nodes.bubble[p.second];
    const std::string where =
        fmt::format("segment {} of bubble {} crosses segment {} of bubble {}",
                    p.first - s.bubbles.first[ba], ba, p.second - s.bubbles.first[bb], bb);
    for (int b : {ba, bb})
      if (const std::string fold = describe_fold(s, b); !fold.empty())
        return where + ": " + fold + ", a slack or overloaded outline, not a squeezed film";
    return where + " (a film was squeezed through)";
  }
  // The elastic laws by name: each entry is what the module needs of one law. The pair laws
  // (forces/laws/: Eq4Law, GradientLaw) give their own name, default skin, advised dt
  // and frequency concentration; adding one is its header, one line in laws() and its test.
  // The film law (spec 3a, forces/laws/FilmLaw.h) runs its own loop (forces/FilmLoop.cc), in
  // double precision only.
  struct Law {
    std::string name;
    void (SegmentContact::*compute_double)(State&);
    void (SegmentContact::*compute_single)(State&);        // nullptr: double precision only
    double (SegmentContact::*energy)(const State&) const;  // nullptr: the film loop's
    double (*concentration)(const ContactParams&);
    double skin;        // the Verlet skin's default (m)
    double advised_dt;  // s, 0 for none
  };
  template <class L>
  static Law pair_law() {
    return {L::name,
            &SegmentContact::compute_pairs<L, double>,
            &SegmentContact::compute_pairs<L, float>,
            &SegmentContact::pair_energy<L>,
            &L::concentration,
            L::default_skin,
            L::advised_dt};
  }
  static const std::vector<Law>& laws() {
    // The film law's skin: 160 um, since its per-step filter keeps only the candidates near
    // enough, so a wider list costs little and halves the rebuilds (+7 % on the standard scene,
    // 1 thread, alternating runs; docs/performance.md).
    static const std::vector<Law> table = {{"film", &SegmentContact::compute_film, nullptr, nullptr,
                                            [](const ContactParams&) { return 1.0; }, 1.6e-4, 0.0},
                                           pair_law<Eq4Law>(),
                                           pair_law<GradientLaw>()};
    return table;
  }
  static const Law& find_law(Params& p) {
    std::vector<std::string> names;
    for (const auto& l : laws()) names.push_back(l.name);
    const std::string name = p.choice("elastic_law", "film", names);
    for (const auto& l : laws())
      if (l.name == name) return l;
    throw std::logic_error("elastic_law: " + name);  // choice() refused any other name
  }

  ContactParams c_;
  const Law* law_;
  // What the last compute() found (quantities()); the neighbour search's counts are cumulative.
  struct Measured {
    long long pairs = 0, listed_pairs = 0, neighbour_rebuilds = 0;
    double min_film = INFINITY, neighbour_seconds = 0;
  } measured_;
  SegmentNeighbours neighbours_;
  bool single_;  // pair geometry in float from a0-relative coordinates (a cost lever)
  ThreadPool* pool_;
  std::vector<Buffer> buffers_;
  std::vector<Tally> tallies_;
  bool film_ = false;
  FilmLoop film_loop_;
  long long film_built_at_ = -1;
  std::vector<std::size_t> moved_;  // per thread: the list's and the filter's moved nodes
  bool film_moved_ = false;
  void (SegmentContact::*compute_law_)(State&) = nullptr;
  double (SegmentContact::*energy_law_)(const State&) const = nullptr;
  double concentration_ = 1;
  std::vector<std::vector<double>> film_fx_, film_fy_;
  std::optional<std::string> crossing_;
  double dissipated_ = 0;
};

DYSMAL_REGISTER_FORCE("segment_contact", SegmentContact,
                      "films between bubbles: the film law (spec 3a, default), Eq. 4 or its gradient form")

}  // namespace dysmal
