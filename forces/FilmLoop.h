// The loop of the film law between bubbles (spec 3a): every node against the nearest segment of
// each other bubble within range, from node-segment candidates that the segment Verlet list
// gives. The kernel is forces/laws/FilmLaw.h; this file only finds the nearest segments and adds.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "forces/ContactParams.h"
#include "forces/FilmKernel.h"
#include "forces/SegmentNeighbours.h"

namespace dysmal {

class ThreadPool;

struct NodeSegmentCandidate {
  int node, other_bubble, segment;
  int segment_end;  // the segment's second node (a function of `segment`: not in the order)
  bool operator<(const NodeSegmentCandidate& o) const {
    if (node != o.node) return node < o.node;
    if (other_bubble != o.other_bubble) return other_bubble < o.other_bubble;
    return segment < o.segment;
  }
  bool operator==(const NodeSegmentCandidate& o) const {
    return node == o.node && other_bubble == o.other_bubble && segment == o.segment;
  }
};

// What one evaluation found, over all threads.
struct FilmTally {
  long long contacts = 0;  // (node, other bubble) pairs within range
  double min_film = INFINITY, dissipated = 0, energy = 0;
  std::optional<std::pair<int, int>> crossing;  // (node, bubble it is inside)
};

class FilmLoop {
 public:
  // Makes the candidates from the segment pairs: each end node of either segment against the
  // other segment. Every node-segment pair closer than the list's cutoff is among them, since
  // the segment starting at that node is then closer than the cutoff too.
  // The pool, if given, shares the work; the list is the same for any thread count.
  void rebuild(const State& s, const SegmentNeighbours& list, ThreadPool* pool = nullptr);
  // Puts the forces of every film into the per-thread buffers fx[t], fy[t] (sized to the node
  // count by the caller; each thread zeroes its own first) and returns the tally; with
  // fx == nullptr only the tally (the budget's film energy), shared by the pool as the forces
  // are, so that the filter stays made for the pool's thread count.
  // `moved`, if given, is whether any node has moved half the filter's skin since the filter
  // was made (moved_nodes summed over blocks of all nodes, by the caller's own pass, with no
  // rebuild since); without it the test runs here over all nodes.
  FilmTally evaluate(const State& s, const ContactParams& p, ThreadPool* pool,
                     std::vector<std::vector<double>>* fx, std::vector<std::vector<double>>* fy,
                     const bool* moved = nullptr) const;
  // How many of nodes [i0, i1) have moved half the filter's skin for range p.range() since the
  // filter was made; 0 while there is no filter (evaluate makes one then).
  std::size_t moved_nodes(const State& s, const ContactParams& p, std::size_t i0,
                          std::size_t i1) const;
  std::size_t candidate_count() const { return candidate_count_; }
  long long filters() const { return filters_; }  // how many times the filter was made
  std::size_t near_candidates() const {           // kept by the filter (all thread blocks)
    std::size_t k = 0;
    for (const Range& r : ranges_) k += r.c1 - r.c0;
    return k;
  }
  static constexpr double kFilterSkin = 1.0;

 private:
  // Thread t's share of the filtered lists: groups [g0, g1), candidates [c0, c1).
  struct Range {
    std::size_t g0 = 0, g1 = 0, c0 = 0, c1 = 0;
  };
  Range filter_block(const State& s, double reach, std::size_t g0, std::size_t g1) const;
  FilmTally evaluate_groups(const State& s, const ContactParams& p, const Range& r, double* fx,
                            double* fy) const;
  std::size_t candidate_count_ = 0;
  // Rebuild's scratch, one per thread block of nodes.
  struct Block {
    std::vector<NodeSegmentCandidate> sorted;
    std::vector<int> bucket, groups;
    std::size_t offset = 0, group_offset = 0;
  };
  std::vector<Block> blocks_;
  // Rebuild's two phases for thread block t of `threads`: sort the block's candidates into its
  // Block, then copy them to their place in the lists below.
  void sort_block(const State& s, const SegmentNeighbours& list, int t, int threads);
  void place_block(int t);
  // The candidates again as structure of arrays for the vectorised gap pass (FilmKernel.h),
  // and the groups: group g (one node against the segments of one other bubble) is candidates
  // [group_start_[g], group_start_[g + 1]), against bubble group_other_[g].
  std::vector<int> node_, segment_, end_, group_start_, group_other_;
  // The filter: of those, the candidates whose segment's bounding box was within range +
  // kFilterSkin (in units of the range) of the node when the filter was made, and their groups
  // (begin, end, other bubble). Exact while no node has moved half the filter's skin since:
  // a candidate left out is then still at least `range` away, where the unfiltered pass would
  // have rejected it by its box too, so the forces are the same bits. Made per thread block,
  // so remade when the thread count changes.
  mutable std::vector<int> fnode_, fsegment_, fend_, fgroup_begin_, fgroup_end_, fgroup_other_;
  mutable std::vector<Range> ranges_;
  mutable std::vector<double> ref_x_, ref_y_;
  mutable int filter_threads_ = -1;  // -1: no valid filter
  mutable long long filters_ = 0;
  mutable std::vector<double> keep_;  // per candidate, the filter's verdict (1: kept)
  std::vector<int> prev_, next_;      // per node, its ring neighbours
  std::uint64_t links_topology_ = ~std::uint64_t(0);  // State::topology they were made at
  // This step's contacts (at most one per group; thread t writes from its first group on).
  struct Scratch {
    std::vector<int> node, segment, end, other;
    void resize(std::size_t n);
  };
  // One chunk's forces, as structure of arrays (FilmKernel.h's FilmForceOutput): kChunk
  // contacts at a time, each thread its own (evaluate_groups), so that they stay in cache
  // between the kernel that writes them and the pass that adds them, and cost 14 doubles per
  // chunk slot rather than per contact.
  static constexpr std::size_t kChunk = 512;
  // Candidates per block of passes 1 and 2a (evaluate_groups): their gaps 8 kB, their lists 12.
  static constexpr std::size_t kGapBlock = 1024;
  struct ChunkForces {
    std::vector<double> node_x, node_y, prev_x, prev_y, next_x, next_y, s0_x, s0_y, s1_x, s1_y,
        energy, dissipated, gap, inside;
    ChunkForces();
    FilmForceOutput view();
  };
  // evaluate_groups' last pass over contacts [c0, c1) of w, whose forces are f's from slot 0:
  // the tally and the force sums.
  void tally_contacts(const Scratch& w, const ChunkForces& f, std::size_t c0, std::size_t c1,
                      FilmTally& tally, double* fx, double* fy) const;
  mutable Scratch scratch_;
  mutable std::vector<FilmTally> tallies_;
};

// The guard's message for a node found inside another bubble: the cause it sees, a fold of
// either outline (engine/Geometry.h) or else a squeezed film (min_film: the thinnest film).
std::string describe_film_crossing(const State& s, std::pair<int, int> node_in_bubble,
                                   double min_film);

}  // namespace dysmal
