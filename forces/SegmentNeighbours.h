// Candidate segment pairs for the contact loop: a Verlet list with a skin, built from a cell
// list of segment midpoints, periodic in x; or every pair ("all_pairs", for checking).
// Exactness: a pair left out was at least cutoff + skin apart at the build, and the list is
// rebuilt before any node has moved skin/2, so it is still at least cutoff apart.
#pragma once

#include <vector>

#include "engine/State.h"

namespace dysmal {

class ThreadPool;

struct SegmentPair {
  int a, b;  // segment ids (the index of the segment's first node), a < b
  bool operator==(const SegmentPair& o) const { return a == o.a && b == o.b; }
};

class SegmentNeighbours {
 public:
  SegmentNeighbours(double cutoff, double skin, bool all_pairs, bool self_contact);
  // Makes pairs() hold every pair closer than cutoff (and more); true when it rebuilt. The
  // pool, if given, shares the rebuild; the list is the same for any thread count.
  bool update(const State& s, ThreadPool* pool = nullptr);
  const std::vector<SegmentPair>& pairs() const { return pairs_; }
  // End node of segment i.
  int next(int i) const { return next_[i]; }
  long long rebuilds() const { return rebuilds_; }
  double cutoff() const { return cutoff_; }
  bool all_pairs() const { return all_pairs_; }

 private:
  void build(const State& s, ThreadPool* pool);
  // build's parts: the ring links, the segments' midpoints binned into cells with each cell's
  // 3x3 block, and the pairs (a, b > a) of a block of a's, thread t of `threads`.
  void update_links(const State& s);
  void bin_segments(const State& s, double reach);
  void cell_blocks(const State& s, int nx, int ny);
  void find_pairs(const State& s, double reach, int t, int threads);
  bool needs_rebuild(const State& s) const;
  bool excluded(const State& s, int a, int b) const;
  double cutoff_, skin_;
  bool all_pairs_, self_contact_;
  std::vector<int> next_;
  std::uint64_t topology_ = ~std::uint64_t(0);  // State::topology at the last build
  std::vector<SegmentPair> pairs_;
  std::vector<double> ref_x_, ref_y_;
  // Cell-list scratch, kept between builds so rebuilding allocates nothing once warm.
  std::vector<double> mid_x_, mid_y_, half_;
  std::vector<int> cell_of_, cell_start_, cell_items_, fill_, block_;
  std::vector<std::vector<SegmentPair>> per_thread_;
  std::vector<std::vector<int>> partners_;
  long long rebuilds_ = 0;
};

}  // namespace dysmal
