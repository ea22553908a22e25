// Candidate segment pairs for the contact loop: a Verlet list with a skin, built from a cell
// list of segment midpoints, periodic in x; or every pair ("all_pairs", for checking).
// Exactness: a pair left out was at least cutoff + skin apart at the build, and the list is
// rebuilt before any node has moved skin/2, so it is still at least cutoff apart.
#pragma once

#include <vector>

#include "engine/State.h"

namespace dysmal {

class ThreadPool;

// How many of nodes [i0, i1) are farther than sqrt(limit2) from (ref_x, ref_y), the periodic
// shift of a bubble wrapped across the seam not counted: the vectorised count first
// (forces/FilmKernel.h), the exact minimum-image test only where it finds any. The moved-node
// test of the Verlet list and of the film filter, over one thread's block of nodes.
std::size_t count_moved_nodes(const State& s, const double* ref_x, const double* ref_y,
                              std::size_t i0, std::size_t i1, double limit2);

struct SegmentPair {
  int a, b;  // segment ids (the index of the segment's first node), a < b
  bool operator==(const SegmentPair& o) const { return a == o.a && b == o.b; }
};

class SegmentNeighbours {
 public:
  SegmentNeighbours(double cutoff, double skin, bool all_pairs, bool self_contact);
  // Makes pairs() hold every pair closer than cutoff (and more); true when it rebuilt. The
  // pool, if given, shares the rebuild; the list is the same for any thread count. `moved`, if
  // given, is whether any node has moved half the skin since the last build (the sum of
  // moved_nodes over blocks of all nodes, taken by the caller in its own pass); without it the
  // test runs here over all nodes.
  bool update(const State& s, ThreadPool* pool = nullptr, const bool* moved = nullptr);
  // How many of nodes [i0, i1) have moved half the skin since the last build; 0 while there is
  // no build to compare with (update rebuilds then whatever `moved` says).
  std::size_t moved_nodes(const State& s, std::size_t i0, std::size_t i1) const;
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
  bool needs_rebuild(const State& s, const bool* moved) const;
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
