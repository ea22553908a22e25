// The film-law loop between bubbles: see FilmLoop.h.
#include "forces/FilmLoop.h"

#include <fmt/format.h>

#include <algorithm>

#include "engine/ThreadPool.h"
#include "forces/laws/FilmLaw.h"

namespace dysmal {

void FilmLoop::rebuild(const State& s, const SegmentNeighbours& list) {
  unsorted_.clear();
  const auto& bubble = s.nodes.bubble;
  for (const SegmentPair& pr : list.pairs()) {
    const int ba = bubble[pr.a], bb = bubble[pr.b];
    if (ba == bb) continue;  // the film law acts between bubbles only
    const int na = list.next(pr.a), nb = list.next(pr.b);
    unsorted_.push_back({pr.a, bb, pr.b, nb});
    unsorted_.push_back({na, bb, pr.b, nb});
    unsorted_.push_back({pr.b, ba, pr.a, na});
    unsorted_.push_back({nb, ba, pr.a, na});
  }
  // Sorted by (node, other bubble, segment): a counting sort by node, then each node's few
  // candidates in place (a whole-list std::sort cost 6 % of a film-law step, measured with perf
  // on the standard scene). The order is the same total order, so the list is as before.
  const std::size_t n = s.node_count();
  bucket_start_.assign(n + 1, 0);
  for (const NodeSegmentCandidate& c : unsorted_) ++bucket_start_[c.node + 1];
  for (std::size_t i = 0; i < n; ++i) bucket_start_[i + 1] += bucket_start_[i];
  candidates_.resize(unsorted_.size());
  for (const NodeSegmentCandidate& c : unsorted_) candidates_[bucket_start_[c.node]++] = c;
  // bucket_start_[i] is now the end of node i's bucket, the start of node i + 1's.
  std::size_t begin = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t end = bucket_start_[i];
    std::sort(candidates_.begin() + begin, candidates_.begin() + end);
    begin = end;
  }
  candidates_.erase(std::unique(candidates_.begin(), candidates_.end()), candidates_.end());
}

FilmTally FilmLoop::evaluate_range(const State& s, const ContactParams& p, std::size_t c0,
                                   std::size_t c1, double* fx, double* fy) const {
  FilmTally tally;
  const auto& x = s.nodes.x;
  const auto& y = s.nodes.y;
  const auto& vx = s.nodes.vx;
  const auto& vy = s.nodes.vy;
  const double range = p.range();
  std::size_t k = c0;
  while (k < c1) {
    // One group: a node against the candidate segments of one other bubble.
    const int i = candidates_[k].node, other = candidates_[k].other_bubble;
    std::size_t end = k;
    double best = INFINITY;
    int seg = -1;
    double shift = 0;
    NodeGap gap;
    const Vec2 xi{x[i], y[i]};
    for (; end < c1 && candidates_[end].node == i && candidates_[end].other_bubble == other;
         ++end) {
      const int j = candidates_[end].segment, j1 = candidates_[end].segment_end;
      const double sh = s.box.wrap_dx(x[j] - x[i]) - (x[j] - x[i]);
      // Cheap rejection by the segment's bounding box (exact: the gap is at least this far).
      const double lo_x = std::min(x[j], x[j1]) + sh - x[i],
                   hi_x = x[i] - std::max(x[j], x[j1]) - sh, lo_y = std::min(y[j], y[j1]) - y[i],
                   hi_y = y[i] - std::max(y[j], y[j1]);
      if (lo_x >= range || hi_x >= range || lo_y >= range || hi_y >= range) continue;
      const NodeGap g = node_segment_gap(xi, {x[j] + sh, y[j]}, {x[j1] + sh, y[j1]});
      if (g.gap < best) best = g.gap, seg = j, gap = g, shift = sh;
    }
    k = end;
    if (seg < 0 || best >= range) continue;
    const int j = seg, j1 = s.next_node(j), jp = s.prev_node(j), jn = s.next_node(j1);
    const Vec2 s0{x[j] + shift, y[j]}, s1{x[j1] + shift, y[j1]};
    if (inside_outline(xi, gap, {x[jp] + shift, y[jp]}, s0, s1, {x[jn] + shift, y[jn]})) {
      if (!tally.crossing) tally.crossing = std::make_pair(i, other);
      continue;
    }
    const int ip = s.prev_node(i), in = s.next_node(i);
    const Vec2 xp{x[ip], y[ip]}, xn{x[in], y[in]};
    const double share = node_share(xp, xi, xn);
    const Vec2 vq{(1 - gap.t) * vx[j] + gap.t * vx[j1], (1 - gap.t) * vy[j] + gap.t * vy[j1]};
    const FilmForce f = film_force(gap, share, 0.5, {vx[i], vy[i]}, vq, p);
    ++tally.contacts;
    tally.min_film = std::min(tally.min_film, gap.gap);
    tally.dissipated += f.dissipated;
    tally.energy += f.energy;
    if (!fx) continue;
    Vec2 on_prev{0, 0}, on_node = f.on_node, on_next{0, 0};
    add_share_gradient(xp, xi, xn, f.share_gradient, on_prev, on_node, on_next);
    fx[i] += on_node.x, fy[i] += on_node.y;
    fx[ip] += on_prev.x, fy[ip] += on_prev.y;
    fx[in] += on_next.x, fy[in] += on_next.y;
    fx[j] += f.on_s0.x, fy[j] += f.on_s0.y;
    fx[j1] += f.on_s1.x, fy[j1] += f.on_s1.y;
  }
  return tally;
}

FilmTally FilmLoop::evaluate(const State& s, const ContactParams& p, ThreadPool* pool,
                             std::vector<std::vector<double>>* fx,
                             std::vector<std::vector<double>>* fy) const {
  const int threads = pool && fx ? pool->size() : 1;
  tallies_.assign(threads, FilmTally{});
  // Thread t takes the candidates of the nodes in block t of all nodes: a fixed split by node
  // index, whatever the candidate list holds, so that a list rebuilt at another moment (after a
  // restart) gives every node's forces to the same thread and the sums agree bit for bit.
  auto work = [&](int t) {
    const auto [n0, n1] = ThreadPool::block(s.node_count(), t, threads);
    auto first_of = [&](std::size_t node) {
      return std::size_t(std::lower_bound(candidates_.begin(), candidates_.end(), int(node),
                                          [](const NodeSegmentCandidate& c, int n) { return c.node < n; }) -
                         candidates_.begin());
    };
    tallies_[t] = evaluate_range(s, p, first_of(n0), first_of(n1), fx ? (*fx)[t].data() : nullptr,
                                 fy ? (*fy)[t].data() : nullptr);
  };
  if (threads > 1)
    pool->run(work);
  else
    work(0);
  FilmTally total;
  for (const FilmTally& t : tallies_) {  // in thread order: reproducible for a thread count
    total.contacts += t.contacts;
    total.min_film = std::min(total.min_film, t.min_film);
    total.dissipated += t.dissipated;
    total.energy += t.energy;
    if (!total.crossing && t.crossing) total.crossing = t.crossing;
  }
  return total;
}

std::string describe_film_crossing(const State& s, std::pair<int, int> p) {
  const int ba = s.nodes.bubble[p.first];
  return fmt::format("node {} of bubble {} is inside bubble {} (a film was squeezed through)",
                     p.first - s.bubbles.first[ba], ba, p.second);
}

}  // namespace dysmal
