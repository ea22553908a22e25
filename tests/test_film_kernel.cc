// The vectorised film kernel (forces/FilmKernel.h, issue 11) against the scalar film law of
// forces/laws/FilmLaw.h: bit for bit, in every instruction set this processor has, on random
// candidates; and the film loop as a whole against a brute-force search over every segment of
// every other bubble on a squeezed periodic lattice.
#include <doctest/doctest.h>

#include <cstring>
#include <random>

#include "ContactScenes.h"
#include "Helpers.h"
#include "engine/Simd.h"
#include "engine/ThreadPool.h"
#include "forces/FilmKernel.h"
#include "forces/laws/FilmLaw.h"

using namespace dysmal;
using testing::same_bits;

namespace {

// Rings of `per` nodes, some far (more than half a period) from their neighbours' images, so
// that the periodic shift is exercised, with random velocities; candidates of node i against
// random segments of other rings, placed close (within a few film ranges) on purpose.
struct RandomCandidates {
  Box box;
  std::vector<double> x, y, vx, vy;
  std::vector<int> prev, next, node, segment, end;
  RandomCandidates(std::uint64_t seed, int rings, int per, int count) {
    box.periodic_x = true;
    box.length_x = 4e-3;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int r = 0; r < rings; ++r) {
      const double cx = 2e-3 * r + (r % 3 == 0 ? box.length_x : 0), cy = 1e-3 * (r % 2);
      for (int k = 0; k < per; ++k) {
        const double a = 2 * M_PI * (k + 0.3 * u(rng)) / per;
        x.push_back(cx + 5e-4 * std::cos(a)), y.push_back(cy + 5e-4 * std::sin(a));
        vx.push_back(0.01 * u(rng)), vy.push_back(0.01 * u(rng));
        const int i = r * per + k;
        prev.push_back(k == 0 ? i + per - 1 : i - 1);
        next.push_back(k == per - 1 ? i - per + 1 : i + 1);
      }
    }
    // Degenerate cases: a zero-length segment (node 1 on node 0 of ring 1), and a node exactly
    // on a segment of ring 0 (gap 0).
    x[per + 1] = x[per], y[per + 1] = y[per];
    std::uniform_int_distribution<int> pick(0, rings * per - 1);
    for (int c = 0; c < count; ++c) {
      const int i = pick(rng);
      int j = pick(rng);
      while (j / per == i / per) j = pick(rng);
      node.push_back(i), segment.push_back(j), end.push_back(next[j]);
    }
    // Move some nodes near their segment: gaps from 0 to a few d_e, some past the segment's ends.
    for (int c = 0; c < count; c += 2) {
      const int i = node[c], j = segment[c], j1 = end[c];
      if (i == per + 1 || i == per) continue;
      const double t = 1.4 * (u(rng) + 1) / 2 - 0.2,
                   h = (c % 10 == 0) ? 0.0 : 4e-5 * (u(rng) + 1) / 2;
      const double dx = x[j1] - x[j], dy = y[j1] - y[j], l = std::max(1e-12, std::hypot(dx, dy));
      x[i] = x[j] + t * dx + h * dy / l + (c % 4 == 0 ? box.length_x : 0);
      y[i] = y[j] + t * dy - h * dx / l;
    }
  }
};

ContactParams film_params(bool tangential) {
  ContactParams p;
  p.k_e = 1e5, p.d_e = 1e-5, p.d_int = 2e-5, p.viscosity = 1.8e-3, p.depth = 2e-3, p.l_floor = 1e-6;
  p.tangential = tangential;
  return p;
}

}  // namespace

TEST_CASE("film kernel: every instruction set gives FilmLaw.h's gaps and forces bit for bit") {
  const RandomCandidates rc(11, 6, 24, 4000);
  const std::size_t n = rc.node.size();
  int variants = 0;
  // "reference": the readable build, one candidate at a time (engine/Simd.h).
  for (const char* isa : {"sse2", "avx2", "avx512", "reference"}) {
    if (!simd::select(isa)) {
      MESSAGE("this processor has no ", isa, ": not checked here");
      continue;
    }
    ++variants;
    CAPTURE(std::string(isa));
    for (bool tangential : {false, true}) {
      CAPTURE(tangential);
      const ContactParams p = film_params(tangential);
      const FilmGapInput gin{rc.x.data(),   rc.y.data(),     rc.node.data(), rc.segment.data(),
                             rc.end.data(), rc.box.length_x, p.range()};
      std::vector<double> gap(n);
      film_candidate_gaps(gin, 0, n, gap.data());
      std::vector<std::vector<double>> o(14, std::vector<double>(n));
      const FilmForceInput fin{rc.x.data(),
                               rc.y.data(),
                               rc.vx.data(),
                               rc.vy.data(),
                               rc.node.data(),
                               rc.segment.data(),
                               rc.end.data(),
                               rc.prev.data(),
                               rc.next.data(),
                               rc.box.length_x,
                               p};
      const FilmForceOutput out{o[0].data(),  o[1].data(),  o[2].data(),  o[3].data(), o[4].data(),
                                o[5].data(),  o[6].data(),  o[7].data(),  o[8].data(), o[9].data(),
                                o[10].data(), o[11].data(), o[12].data(), o[13].data()};
      film_contact_forces(fin, 0, n, out);
      long long mismatches = 0, in_range = 0, inside = 0, elastic = 0, tips = 0, periodic = 0;
      for (std::size_t k = 0; k < n; ++k) {
        const int i = rc.node[k], j = rc.segment[k], j1 = rc.end[k];
        const auto& x = rc.x;
        const auto& y = rc.y;
        const double sh = rc.box.wrap_dx(x[j] - x[i]) - (x[j] - x[i]);
        periodic += sh != 0;
        const double range = p.range();
        const bool far = std::min(x[j], x[j1]) + sh - x[i] >= range ||
                         x[i] - std::max(x[j], x[j1]) - sh >= range ||
                         std::min(y[j], y[j1]) - y[i] >= range ||
                         y[i] - std::max(y[j], y[j1]) >= range;
        const Vec2 xi{x[i], y[i]}, s0{x[j] + sh, y[j]}, s1{x[j1] + sh, y[j1]};
        const NodeGap g = node_segment_gap(xi, s0, s1);
        mismatches += !same_bits(gap[k], far ? INFINITY : g.gap);
        in_range += g.gap < range;
        tips += g.t <= 0 || g.t >= 1;
        // The contact kernel's values for the same pair, by FilmLaw.h's functions.
        const int ip = rc.prev[i], in = rc.next[i], jp = rc.prev[j], jn = rc.next[j1];
        const bool is_inside =
            inside_outline(xi, g, {x[jp] + sh, y[jp]}, s0, s1, {x[jn] + sh, y[jn]});
        inside += is_inside;
        const Vec2 xp{x[ip], y[ip]}, xn{x[in], y[in]};
        const double share = node_share(xp, xi, xn);
        const Vec2 vq{(1 - g.t) * rc.vx[j] + g.t * rc.vx[j1],
                      (1 - g.t) * rc.vy[j] + g.t * rc.vy[j1]};
        const FilmForce f = film_force(g, share, 0.5, {rc.vx[i], rc.vy[i]}, vq, p);
        elastic += f.energy > 0;
        Vec2 on_prev{0, 0}, on_node = f.on_node, on_next{0, 0};
        add_share_gradient(xp, xi, xn, f.share_gradient, on_prev, on_node, on_next);
        const double want[14] = {on_node.x, on_node.y,
                                 on_prev.x, on_prev.y,
                                 on_next.x, on_next.y,
                                 f.on_s0.x, f.on_s0.y,
                                 f.on_s1.x, f.on_s1.y,
                                 f.energy,  f.dissipated,
                                 g.gap,     is_inside ? 1.0 : 0.0};
        for (int c = 0; c < 14; ++c) mismatches += !same_bits(o[c][k], want[c]);
      }
      MESSAGE(std::string(isa), std::string(tangential ? " tangential" : " full"), ": ", n,
              " candidates, ", in_range, " in range, ", elastic, " pressed, ", inside, " inside, ",
              tips, " at a segment's end, ", periodic, " across the seam");
      // The cases the comparison must cover, or it proves little (seed 11 gives 157 in range
      // and 79 pressed).
      CHECK(in_range > 100);
      CHECK(elastic > 50);
      CHECK(inside > 100);
      CHECK(tips > 100);
      CHECK(periodic > 100);
      CHECK(mismatches == 0);
    }
  }
  CHECK(variants >= 1);
  simd::select(std::getenv("DYSMAL_SIMD") ? std::getenv("DYSMAL_SIMD") : "avx512") ||
      simd::select("avx2") || simd::select("sse2");
}

namespace {
// The film forces by brute force: node by node, other bubble by other bubble (the loop's order),
// the nearest of all that bubble's segments (first of equals), then FilmLaw.h.
long long brute_force_films(const State& s, const ContactParams& p, std::vector<double>& rx,
                            std::vector<double>& ry) {
  rx.assign(s.node_count(), 0.0), ry.assign(s.node_count(), 0.0);
  const auto& x = s.nodes.x;
  const auto& y = s.nodes.y;
  long long films = 0;
  for (int i = 0; i < int(s.node_count()); ++i)
    for (int b = 0; b < int(s.bubble_count()); ++b) {
      if (b == s.nodes.bubble[i]) continue;
      double best = INFINITY, shift = 0;
      int seg = -1;
      NodeGap gap;
      for (int j = s.bubbles.first[b]; j < s.bubbles.first[b] + s.bubbles.count[b]; ++j) {
        const int j1 = s.next_node(j);
        const double sh = s.box.wrap_dx(x[j] - x[i]) - (x[j] - x[i]);
        const NodeGap g = node_segment_gap({x[i], y[i]}, {x[j] + sh, y[j]}, {x[j1] + sh, y[j1]});
        if (g.gap < best) best = g.gap, seg = j, gap = g, shift = sh;
      }
      if (seg < 0 || best >= p.range()) continue;
      const int j = seg, j1 = s.next_node(j), jp = s.prev_node(j), jn = s.next_node(j1);
      const Vec2 xi{x[i], y[i]}, s0{x[j] + shift, y[j]}, s1{x[j1] + shift, y[j1]};
      REQUIRE_FALSE(
          inside_outline(xi, gap, {x[jp] + shift, y[jp]}, s0, s1, {x[jn] + shift, y[jn]}));
      const int ip = s.prev_node(i), in = s.next_node(i);
      const Vec2 xp{x[ip], y[ip]}, xn{x[in], y[in]};
      const Vec2 vq{(1 - gap.t) * s.nodes.vx[j] + gap.t * s.nodes.vx[j1],
                    (1 - gap.t) * s.nodes.vy[j] + gap.t * s.nodes.vy[j1]};
      const FilmForce ff =
          film_force(gap, node_share(xp, xi, xn), 0.5, {s.nodes.vx[i], s.nodes.vy[i]}, vq, p);
      Vec2 on_prev{0, 0}, on_node = ff.on_node, on_next{0, 0};
      add_share_gradient(xp, xi, xn, ff.share_gradient, on_prev, on_node, on_next);
      rx[i] += on_node.x, ry[i] += on_node.y;
      rx[ip] += on_prev.x, ry[ip] += on_prev.y;
      rx[in] += on_next.x, ry[in] += on_next.y;
      rx[j] += ff.on_s0.x, ry[j] += ff.on_s0.y;
      rx[j1] += ff.on_s1.x, ry[j1] += ff.on_s1.y;
      ++films;
    }
  return films;
}
}  // namespace

TEST_CASE(
    "film loop: the forces of a brute-force search over every other bubble's segments at every "
    "check") {
  // A squeezed periodic lattice (rows straddle the seam). The run's own segment_contact module
  // is checked every 50 steps: its Verlet list and its per-step filter are whatever the run
  // left them (reused or remade), which is what must not matter.
  // The larger lattice has some 1500 films and 15,000 filtered candidates a check, so that the
  // loop's blocks (1024 candidates for the gaps, 512 contacts for the films: FilmLoop.h) end
  // inside a thread's share many times, and groups straddle where a block would have ended.
  struct Lattice {
    int cols, rows;
    long long least_films_per_check;
  };
  for (const Lattice lat : {Lattice{6, 4, 1}, Lattice{16, 8, 1100}})
    for (int threads : {1, 2}) {
      CAPTURE(lat.cols);
      CAPTURE(threads);
      json c = testing::lattice_pipeline(lat.cols, lat.rows, 32, 2e-5, 0.02, "verlet", 0.2);
      c["threads"] = threads;
      // A wide Verlet skin (rebuilt after 150 um of motion, against the filter's 10 um), so that
      // the filter has to be remade many times between rebuilds.
      c["forces"][2]["skin"] = 3e-4;
      auto run = testing::load_started(c, "segment_contact");
      Simulation& sim = *run.lp.sim;
      State& s = sim.state;
      Force* module = run.module;
      json pj{{"type", "segment_contact"}, {"k_e", 1e3}};
      Params pp(pj, "test", nullptr);
      const ContactParams p = read_contact_params(pp, s);
      long long films = 0, checks = 0, most = 0;
      for (int block = 0; block < 40; ++block) {
        sim.run_steps(50);
        s.clear_forces();
        module->compute(s);
        std::vector<double> rx, ry;
        const long long found = brute_force_films(s, p, rx, ry);
        films += found;
        checks += found > 0;
        most = std::max(most, found);
        // One thread adds in the reference's order: the same bits. Two threads add each
        // thread's block separately, then the blocks: the same up to rounding (1e-12 of the
        // largest force leaves 1e4 roundings of room).
        double largest = 0, worst = 0;
        long long differ = 0;
        for (std::size_t i = 0; i < s.node_count(); ++i) {
          largest = std::max({largest, std::abs(rx[i]), std::abs(ry[i])});
          worst =
              std::max({worst, std::abs(s.nodes.fx[i] - rx[i]), std::abs(s.nodes.fy[i] - ry[i])});
          differ += !same_bits(s.nodes.fx[i], rx[i]) || !same_bits(s.nodes.fy[i], ry[i]);
        }
        CAPTURE(block);
        if (threads == 1) CHECK(differ == 0);
        CHECK(worst <= 1e-12 * largest);
      }
      MESSAGE(threads, " thread(s): ", films, " films in ", checks, " of 40 checks, ",
              s.node_count(), " nodes, ", sim.quantity_total("neighbour_rebuilds"),
              " Verlet rebuilds");
      CHECK(checks >= 20);  // films formed early and lasted
      CHECK(most >= lat.least_films_per_check);
      CHECK(sim.quantity_total("neighbour_rebuilds") >= 2);
    }
}
