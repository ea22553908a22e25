// The film-law loop between bubbles: see FilmLoop.h.
#include "forces/FilmLoop.h"

#include <fmt/format.h>

#include <algorithm>

#include "engine/Geometry.h"
#include "engine/ThreadPool.h"
#include "forces/FilmKernel.h"
#include "forces/laws/FilmLaw.h"

namespace dysmal {

// Rebuild's phase 1, thread t for the nodes of its block: the candidates of every segment pair
// whose node is in the block, sorted by (node, other bubble, segment) with a counting sort by
// node and a small sort per node (a whole-list std::sort cost 6 % of a film-law step), repeats
// dropped, and the block's groups. Blocks in order give the one canonical order, whatever the
// thread count.
void FilmLoop::sort_block(const State& s, const SegmentNeighbours& list, int t, int threads) {
  Block& blk = blocks_[t];
  const auto [n0, n1] = ThreadPool::block(s.node_count(), t, threads);
  const int lo = int(n0), hi = int(n1);
  const auto& bubble = s.nodes.bubble;
  // The counting sort in two passes over the pairs (count, then place), each emitting the
  // candidates in the same order, so that no unsorted copy is kept: each node's bucket holds
  // its candidates in the pairs' order, as a stable sort of such a copy would.
  auto each = [&](auto&& emit) {
    for (const SegmentPair& pr : list.pairs()) {
      const int ba = bubble[pr.a], bb = bubble[pr.b];
      if (ba == bb) continue;  // the film law acts between bubbles only
      const int na = list.next(pr.a), nb = list.next(pr.b);
      emit(pr.a, bb, pr.b, nb);
      emit(na, bb, pr.b, nb);
      emit(pr.b, ba, pr.a, na);
      emit(nb, ba, pr.a, na);
    }
  };
  blk.bucket.assign(n1 - n0 + 1, 0);
  each([&](int node, int, int, int) {
    if (node >= lo && node < hi) ++blk.bucket[node - lo + 1];
  });
  for (std::size_t i = 0; i < n1 - n0; ++i) blk.bucket[i + 1] += blk.bucket[i];
  blk.sorted.resize(blk.bucket[n1 - n0]);
  each([&](int node, int other, int seg, int end) {
    if (node >= lo && node < hi) blk.sorted[blk.bucket[node - lo]++] = {node, other, seg, end};
  });
  std::size_t begin = 0;  // bucket[i] is now the end of node i's bucket
  for (std::size_t i = 0; i < n1 - n0; ++i) {
    std::sort(blk.sorted.begin() + begin, blk.sorted.begin() + blk.bucket[i]);
    begin = blk.bucket[i];
  }
  blk.sorted.erase(std::unique(blk.sorted.begin(), blk.sorted.end()), blk.sorted.end());
  blk.groups.clear();
  for (std::size_t k = 0; k < blk.sorted.size(); ++k)
    if (k == 0 || blk.sorted[k].node != blk.sorted[k - 1].node ||
        blk.sorted[k].other_bubble != blk.sorted[k - 1].other_bubble)
      blk.groups.push_back(static_cast<int>(k));
}

// Rebuild's phase 2: block t copied to its place, as structure of arrays too.
void FilmLoop::place_block(int t) {
  const Block& blk = blocks_[t];
  for (std::size_t k = 0; k < blk.sorted.size(); ++k) {
    const NodeSegmentCandidate& c = blk.sorted[k];
    const std::size_t at = blk.offset + k;
    node_[at] = c.node, segment_[at] = c.segment, end_[at] = c.segment_end;
  }
  for (std::size_t g = 0; g < blk.groups.size(); ++g) {
    group_start_[blk.group_offset + g] = static_cast<int>(blk.offset + blk.groups[g]);
    group_other_[blk.group_offset + g] = blk.sorted[blk.groups[g]].other_bubble;
  }
}

void FilmLoop::rebuild(const State& s, const SegmentNeighbours& list, ThreadPool* pool) {
  const int threads = pool ? pool->size() : 1;
  const std::size_t n = s.node_count();
  blocks_.resize(threads);
  auto sort_one = [&](int t) { sort_block(s, list, t, threads); };
  if (pool && threads > 1)
    pool->run(sort_one);
  else
    for (int t = 0; t < threads; ++t) sort_one(t);
  std::size_t m = 0, groups = 0;
  for (Block& blk : blocks_)
    blk.offset = m, blk.group_offset = groups, m += blk.sorted.size(), groups += blk.groups.size();
  candidate_count_ = m;
  node_.resize(m), segment_.resize(m), end_.resize(m), keep_.resize(m);
  group_other_.resize(groups);
  fnode_.resize(m), fsegment_.resize(m), fend_.resize(m);
  group_start_.resize(groups + 1);
  group_start_[groups] = static_cast<int>(m);
  auto place_one = [&](int t) { place_block(t); };
  if (pool && threads > 1)
    pool->run(place_one);
  else
    for (int t = 0; t < threads; ++t) place_one(t);
  if (links_topology_ != s.topology || prev_.size() != n) {
    links_topology_ = s.topology;
    prev_.resize(n), next_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      prev_[i] = s.prev_node(int(i)), next_[i] = s.next_node(int(i));
  }
  scratch_.resize(groups);
  fgroup_begin_.resize(groups), fgroup_end_.resize(groups), fgroup_other_.resize(groups);
  filter_threads_ = -1;
}

FilmLoop::Range FilmLoop::filter_block(const State& s, double reach, std::size_t g0,
                                       std::size_t g1) const {
  const std::size_t c0 = group_start_[g0], c1 = group_start_[g1];
  const FilmGapInput in{s.nodes.x.data(),
                        s.nodes.y.data(),
                        node_.data(),
                        segment_.data(),
                        end_.data(),
                        s.box.periodic_x ? s.box.length_x : 0.0,
                        reach};
  double* keep = keep_.data();
  film_candidate_near(in, reach, c0, c1, keep);
  // Compaction without branches: every candidate is written, and the write position moves on
  // only past those kept (it never passes the read position, so the block stays its own).
  std::size_t fc = c0, fg = g0;
  for (std::size_t g = g0; g < g1; ++g) {
    const std::size_t begin = fc;
    for (std::size_t k = group_start_[g], k1 = group_start_[g + 1]; k < k1; ++k) {
      fnode_[fc] = node_[k], fsegment_[fc] = segment_[k], fend_[fc] = end_[k];
      fc += keep[k] != 0;
    }
    fgroup_begin_[fg] = static_cast<int>(begin), fgroup_end_[fg] = static_cast<int>(fc);
    fgroup_other_[fg] = group_other_[g];
    fg += fc != begin;
  }
  return {g0, fg, c0, fc};
}

void FilmLoop::Scratch::resize(std::size_t n) {
  for (auto* v : {&node, &segment, &end, &other}) v->resize(n);
}

FilmLoop::ChunkForces::ChunkForces() {
  for (auto* v : {&node_x, &node_y, &prev_x, &prev_y, &next_x, &next_y, &s0_x, &s0_y, &s1_x, &s1_y,
                  &energy, &dissipated, &gap, &inside})
    v->resize(kChunk);
}

FilmForceOutput FilmLoop::ChunkForces::view() {
  return {node_x.data(), node_y.data(),     prev_x.data(), prev_y.data(), next_x.data(),
          next_y.data(), s0_x.data(),       s0_y.data(),   s1_x.data(),   s1_y.data(),
          energy.data(), dissipated.data(), gap.data(),    inside.data()};
}

FilmTally FilmLoop::evaluate_groups(const State& s, const ContactParams& p, const Range& r,
                                    double* fx, double* fy) const {
  FilmTally tally;
  const double range = p.range(), length_x = s.box.periodic_x ? s.box.length_x : 0.0;
  Scratch& w = scratch_;
  const FilmForceInput fin{s.nodes.x.data(),
                           s.nodes.y.data(),
                           s.nodes.vx.data(),
                           s.nodes.vy.data(),
                           w.node.data(),
                           w.segment.data(),
                           w.end.data(),
                           prev_.data(),
                           next_.data(),
                           length_x,
                           p};
  // The passes block by block, each block's data still in cache for the next pass: over all of
  // a thread's candidates at once, the gaps and the filtered lists (20 bytes a candidate, 12 MB
  // at 15,360 bubbles) left the caches between passes 1 and 2a, and the contacts' 14 output
  // doubles between 2b and 2c. Each candidate's gap and each contact's film are its own, and
  // the contacts are still found and added in order: the same bits as pass after pass.
  thread_local ChunkForces chunk_forces;  // 2b's output for 2c: kChunk contacts from slot 0
  thread_local std::vector<double> gaps;  // pass 1's output for 2a: one block's candidates
  const FilmForceOutput out = chunk_forces.view();
  std::size_t contacts = r.g0, added = r.g0;  // contacts found; contacts whose films are added
  // Passes 2b and 2c for contacts [added, upto), a chunk at a time.
  auto add_films = [&](std::size_t upto) {
    while (added < upto) {
      const std::size_t chunk_end = std::min(upto, added + kChunk);
      FilmForceInput at = fin;
      at.node = w.node.data() + added, at.segment = w.segment.data() + added,
      at.end = w.end.data() + added;
      film_contact_forces(at, 0, chunk_end - added, out);
      tally_contacts(w, chunk_forces, added, chunk_end, tally, fx, fy);
      added = chunk_end;
    }
  };
  for (std::size_t g = r.g0; g < r.g1;) {
    // A block of whole groups: as many as fit in kGapBlock candidates, and at least one.
    const std::size_t k0 = fgroup_begin_[g];
    std::size_t g_end = g + 1;
    while (g_end < r.g1 && std::size_t(fgroup_end_[g_end]) - k0 <= kGapBlock) ++g_end;
    const std::size_t k1 = fgroup_end_[g_end - 1];
    if (gaps.size() < k1 - k0) gaps.resize(k1 - k0);
    // Pass 1, vectorised: the block's gaps (out of range: INFINITY).
    const FilmGapInput in{s.nodes.x.data(),
                          s.nodes.y.data(),
                          fnode_.data() + k0,
                          fsegment_.data() + k0,
                          fend_.data() + k0,
                          length_x,
                          range};
    film_candidate_gaps(in, 0, k1 - k0, gaps.data());
    // Pass 2a: per group (a node against the segments of one other bubble), the nearest
    // segment if it is within range: the contacts, written from position r.g0 on (at most one
    // per group).
    for (; g < g_end; ++g) {
      const std::size_t b0 = fgroup_begin_[g] - k0, b1 = fgroup_end_[g] - k0;
      double best = INFINITY;
      std::size_t kb = b1;
      for (std::size_t k = b0; k < b1; ++k)
        if (gaps[k] < best) best = gaps[k], kb = k;
      if (kb == b1 || best >= range) continue;
      w.node[contacts] = fnode_[k0 + kb], w.segment[contacts] = fsegment_[k0 + kb],
      w.end[contacts] = fend_[k0 + kb];
      w.other[contacts] = fgroup_other_[g];
      ++contacts;
    }
    add_films(added + (contacts - added) / kChunk * kChunk);  // the full chunks found so far
  }
  add_films(contacts);
  return tally;
}

// Pass 2c for contacts [c0, c1): the tally and the sums, contact by contact in order. The
// tally's sums are kept in locals and the arrays read through local pointers: a store to the
// force arrays could otherwise be the tally's own memory (both are doubles), and the compiler
// would store each sum and reload each array's address after every addition.
void FilmLoop::tally_contacts(const Scratch& w, const ChunkForces& f, std::size_t c0,
                              std::size_t c1, FilmTally& tally, double* fx, double* fy) const {
  const int* __restrict node = w.node.data();
  const int* __restrict seg = w.segment.data();
  const int* __restrict end = w.end.data();
  const int* __restrict prev = prev_.data();
  const int* __restrict next = next_.data();
  const double* __restrict inside = f.inside.data();
  const double* __restrict gap = f.gap.data();
  const double* __restrict dissipated = f.dissipated.data();
  const double* __restrict energy = f.energy.data();
  const double* __restrict node_x = f.node_x.data(), * __restrict node_y = f.node_y.data();
  const double* __restrict prev_x = f.prev_x.data(), * __restrict prev_y = f.prev_y.data();
  const double* __restrict next_x = f.next_x.data(), * __restrict next_y = f.next_y.data();
  const double* __restrict s0_x = f.s0_x.data(), * __restrict s0_y = f.s0_y.data();
  const double* __restrict s1_x = f.s1_x.data(), * __restrict s1_y = f.s1_y.data();
  long long contacts = tally.contacts;
  double min_film = tally.min_film, dissipated_sum = tally.dissipated, energy_sum = tally.energy;
  for (std::size_t c = c0, q = 0; c < c1; ++c, ++q) {
    const int i = node[c], j = seg[c], j1 = end[c];
    if (inside[q] != 0) {
      if (!tally.crossing) tally.crossing = std::make_pair(i, w.other[c]);
      continue;
    }
    ++contacts;
    min_film = std::min(min_film, gap[q]);
    dissipated_sum += dissipated[q];
    energy_sum += energy[q];
    if (!fx) continue;
    const int ip = prev[i], in_ = next[i];
    fx[i] += node_x[q], fy[i] += node_y[q];
    fx[ip] += prev_x[q], fy[ip] += prev_y[q];
    fx[in_] += next_x[q], fy[in_] += next_y[q];
    fx[j] += s0_x[q], fy[j] += s0_y[q];
    fx[j1] += s1_x[q], fy[j1] += s1_y[q];
  }
  tally.contacts = contacts, tally.min_film = min_film;
  tally.dissipated = dissipated_sum, tally.energy = energy_sum;
}

std::size_t FilmLoop::moved_nodes(const State& s, const ContactParams& p, std::size_t i0,
                                  std::size_t i1) const {
  if (ref_x_.size() != s.node_count()) return 0;
  const double skin = kFilterSkin * p.range();
  return count_moved_nodes(s, ref_x_.data(), ref_y_.data(), i0, i1, 0.25 * skin * skin);
}

FilmTally FilmLoop::evaluate(const State& s, const ContactParams& p, ThreadPool* pool,
                             std::vector<std::vector<double>>* fx,
                             std::vector<std::vector<double>>* fy, const bool* moved) const {
  const int threads = pool ? pool->size() : 1;
  tallies_.assign(threads, FilmTally{});
  const std::size_t groups = group_start_.empty() ? 0 : group_start_.size() - 1;
  // The filter is remade when the list was rebuilt, the thread count changed, or a node has
  // moved half the filter's skin (a bubble wrapped across the seam has moved by one period,
  // which does not count: the candidates are taken in the node's image).
  const double skin = kFilterSkin * p.range(), reach = p.range() + skin;
  const std::size_t n = s.node_count();
  bool refilter = filter_threads_ != threads || ref_x_.size() != n;
  if (!refilter) refilter = moved ? *moved : moved_nodes(s, p, 0, n) > 0;
  if (refilter) ranges_.resize(threads), ++filters_;
  auto work = [&](int t) {
    if (refilter) {
      // Thread t filters the groups of the nodes in block t of all nodes: a fixed split by
      // node index, whatever the candidate list holds, so that a list rebuilt at another
      // moment (after a restart) gives every node's forces to the same thread and the sums
      // agree bit for bit.
      const auto [n0, n1] = ThreadPool::block(n, t, threads);
      auto first_of = [&](std::size_t node) {  // the first group whose node is `node` or after
        const auto it = std::lower_bound(group_start_.begin(), group_start_.end() - 1, int(node),
                                         [&](int k, int v) { return node_[k] < v; });
        return std::size_t(it - group_start_.begin());
      };
      ranges_[t] = groups ? filter_block(s, reach, first_of(n0), first_of(n1)) : Range{};
      std::copy(s.nodes.x.begin() + n0, s.nodes.x.begin() + n1, ref_x_.begin() + n0);
      std::copy(s.nodes.y.begin() + n0, s.nodes.y.begin() + n1, ref_y_.begin() + n0);
    }
    if (fx) {
      std::fill((*fx)[t].begin(), (*fx)[t].end(), 0.0);
      std::fill((*fy)[t].begin(), (*fy)[t].end(), 0.0);
    }
    tallies_[t] = evaluate_groups(s, p, ranges_[t], fx ? (*fx)[t].data() : nullptr,
                                  fy ? (*fy)[t].data() : nullptr);
  };
  if (refilter) ref_x_.resize(n), ref_y_.resize(n);
  if (threads > 1)
    pool->run(work);
  else
    work(0);
  if (refilter) filter_threads_ = threads;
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

std::string describe_film_crossing(const State& s, std::pair<int, int> p, double min_film) {
  const int ba = s.nodes.bubble[p.first];
  const std::string where = fmt::format("node {} of bubble {} is inside bubble {}",
                                        p.first - s.bubbles.first[ba], ba, p.second);
  // Name the cause seen: a folded outline on either side, else a squeezed film.
  for (int b : {ba, p.second})
    if (const std::string fold = describe_fold(s, b); !fold.empty())
      return fmt::format(
          "{}: {}, a slack or overloaded outline, not a squeezed film "
          "(docs/model.md, 'Model version 2.1')",
          where, fold);
  return fmt::format(
      "{} (a film was squeezed through; the thinnest film at the last evaluation "
      "was {:.3g} m, and neither outline is folded)",
      where, min_film);
}

}  // namespace dysmal
