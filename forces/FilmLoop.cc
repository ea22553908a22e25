// The film-law loop between bubbles: see FilmLoop.h.
#include "forces/FilmLoop.h"

#include <fmt/format.h>

#include <algorithm>

#include "engine/ThreadPool.h"
#include "forces/FilmKernel.h"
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
  const std::size_t m = candidates_.size();
  node_.resize(m), segment_.resize(m), end_.resize(m), gap_.resize(m);
  group_start_.clear();
  for (std::size_t k = 0; k < m; ++k) {
    const NodeSegmentCandidate& c = candidates_[k];
    node_[k] = c.node, segment_[k] = c.segment, end_[k] = c.segment_end;
    if (k == 0 || c.node != candidates_[k - 1].node ||
        c.other_bubble != candidates_[k - 1].other_bubble)
      group_start_.push_back(static_cast<int>(k));
  }
  group_start_.push_back(static_cast<int>(m));
  if (prev_.size() != n) {
    prev_.resize(n), next_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      prev_[i] = s.prev_node(int(i)), next_[i] = s.next_node(int(i));
  }
  scratch_.resize(group_start_.size() - 1);
}

void FilmLoop::Scratch::resize(std::size_t n) {
  for (auto* v : {&node, &segment, &end, &other}) v->resize(n);
  for (auto* v : {&node_x, &node_y, &prev_x, &prev_y, &next_x, &next_y, &s0_x, &s0_y, &s1_x, &s1_y,
                  &energy, &dissipated, &gap, &inside})
    v->resize(n);
}

FilmTally FilmLoop::evaluate_groups(const State& s, const ContactParams& p, std::size_t g0,
                                    std::size_t g1, double* fx, double* fy) const {
  FilmTally tally;
  const auto& x = s.nodes.x;
  const auto& y = s.nodes.y;
  const auto& vx = s.nodes.vx;
  const auto& vy = s.nodes.vy;
  const double range = p.range();
  // Pass 1, vectorised: every candidate's gap (out of range: INFINITY).
  const std::size_t c0 = group_start_[g0], c1 = group_start_[g1];
  const FilmGapInput in{x.data(),     y.data(),
                        node_.data(), segment_.data(),
                        end_.data(),  s.box.periodic_x ? s.box.length_x : 0.0,
                        range};
  film_candidate_gaps(in, c0, c1, gap_.data());
  // Pass 2a: per group (a node against the segments of one other bubble), the nearest segment
  // if it is within range: the contacts, written from position g0 on (at most one per group).
  Scratch& w = scratch_;
  std::size_t contacts = g0;
  for (std::size_t g = g0; g < g1; ++g) {
    const std::size_t k0 = group_start_[g], k1 = group_start_[g + 1];
    double best = INFINITY;
    std::size_t kb = k1;
    for (std::size_t k = k0; k < k1; ++k)
      if (gap_[k] < best) best = gap_[k], kb = k;
    if (kb == k1 || best >= range) continue;
    w.node[contacts] = node_[kb], w.segment[contacts] = segment_[kb], w.end[contacts] = end_[kb];
    w.other[contacts] = candidates_[kb].other_bubble;
    ++contacts;
  }
  // Pass 2b, vectorised: each contact's film.
  const FilmForceInput fin{
      x.data(),     y.data(),     vx.data(),    vy.data(),   w.node.data(), w.segment.data(),
      w.end.data(), prev_.data(), next_.data(), in.length_x, p.depth,       p.k_e,
      p.d_e,        p.d_int,      p.viscosity,  p.l_floor,   p.tangential};
  const FilmForceOutput out{w.node_x.data(), w.node_y.data(), w.prev_x.data(), w.prev_y.data(),
                            w.next_x.data(), w.next_y.data(), w.s0_x.data(),   w.s0_y.data(),
                            w.s1_x.data(),   w.s1_y.data(),   w.energy.data(), w.dissipated.data(),
                            w.gap.data(),    w.inside.data()};
  film_contact_forces(fin, g0, contacts, out);
  // Pass 2c: the tally and the sums, contact by contact in order.
  for (std::size_t c = g0; c < contacts; ++c) {
    const int i = w.node[c], j = w.segment[c], j1 = w.end[c];
    if (w.inside[c] != 0) {
      if (!tally.crossing) tally.crossing = std::make_pair(i, w.other[c]);
      continue;
    }
    ++tally.contacts;
    tally.min_film = std::min(tally.min_film, w.gap[c]);
    tally.dissipated += w.dissipated[c];
    tally.energy += w.energy[c];
    if (!fx) continue;
    const int ip = prev_[i], in_ = next_[i];
    fx[i] += w.node_x[c], fy[i] += w.node_y[c];
    fx[ip] += w.prev_x[c], fy[ip] += w.prev_y[c];
    fx[in_] += w.next_x[c], fy[in_] += w.next_y[c];
    fx[j] += w.s0_x[c], fy[j] += w.s0_y[c];
    fx[j1] += w.s1_x[c], fy[j1] += w.s1_y[c];
  }
  return tally;
}

FilmTally FilmLoop::evaluate(const State& s, const ContactParams& p, ThreadPool* pool,
                             std::vector<std::vector<double>>* fx,
                             std::vector<std::vector<double>>* fy) const {
  const int threads = pool && fx ? pool->size() : 1;
  tallies_.assign(threads, FilmTally{});
  // Thread t takes the groups of the nodes in block t of all nodes: a fixed split by node
  // index, whatever the candidate list holds, so that a list rebuilt at another moment (after a
  // restart) gives every node's forces to the same thread and the sums agree bit for bit.
  const std::size_t groups = group_start_.empty() ? 0 : group_start_.size() - 1;
  auto work = [&](int t) {
    const auto [n0, n1] = ThreadPool::block(s.node_count(), t, threads);
    auto first_of = [&](std::size_t n) {  // the first group whose node is n or after
      const auto it = std::lower_bound(group_start_.begin(), group_start_.end() - 1, int(n),
                                       [&](int k, int v) { return node_[k] < v; });
      return std::size_t(it - group_start_.begin());
    };
    tallies_[t] = evaluate_groups(s, p, groups ? first_of(n0) : 0, groups ? first_of(n1) : 0,
                                  fx ? (*fx)[t].data() : nullptr, fy ? (*fy)[t].data() : nullptr);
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
