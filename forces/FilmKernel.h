// The film law's candidate pass (spec 3a): the gap between each listed node and
// segment, over structure-of-arrays candidate lists, in a loop without branches that the
// compiler vectorises. Built three times (SSE2, AVX2, AVX-512F) and chosen at run time by the
// engine's one dispatch (engine/Simd.h: DYSMAL_SIMD), every variant giving the same bits.
#pragma once

#include <cstddef>

#include "forces/ContactParams.h"

namespace dysmal {

struct FilmGapInput {
  const double *x, *y;              // node positions
  const int *node, *segment, *end;  // candidate k: node, segment's first and second node
  double length_x = 0;              // the period along x, 0 when not periodic
  double range = 0;                 // gaps at or beyond the range are not needed
};

// gap[k] for k in [k0, k1): the distance from candidate k's node to its segment (the segment
// moved to the node's periodic image), exactly as node_segment_gap computes it; INFINITY where
// the segment's bounding box is already at least `range` from the node (such a gap is at least
// `range`, so the nearest segment within range is the same).
void film_candidate_gaps(const FilmGapInput& in, std::size_t k0, std::size_t k1, double* gap);

// 1 where candidate k's segment's bounding box (in the node's image) is closer than `reach` to
// the node, else 0, for k in [k0, k1): FilmLoop's filter, which keeps the candidates that can
// come within range before any node has moved (reach - range) / 2.
void film_candidate_near(const FilmGapInput& in, double reach, std::size_t k0, std::size_t k1,
                         double* keep);

// The number of nodes in [0, n) farther than sqrt(limit2) from their reference positions.
std::size_t count_moved(const double* x, const double* y, const double* ref_x, const double* ref_y,
                        std::size_t n, double limit2);

// The film of each group's nearest segment (pass 2 of FilmLoop): for each contact w (node
// i = node[w] facing segment segment[w]-end[w] of another bubble) the forces of film_force and
// add_share_gradient, and the pseudo-normal test of inside_outline, exactly as FilmLaw.h computes
// them, each branch a select, so that the loop vectorises; the caller adds them to the nodes.
struct FilmForceInput {
  const double *x, *y, *vx, *vy;
  const int *node, *segment, *end;  // per contact
  const int *prev, *next;           // per node: its ring neighbours
  double length_x = 0;              // the period along x, 0 when not periodic
  ContactParams law;                // the film law's parameters, as the module read them
};
// Per contact w (structure of arrays): the forces on the node, its ring neighbours and the
// segment's two nodes; the film's energy and dissipated power, its gap, and 1 where the node
// is inside the other outline (then the forces are not to be added).
struct FilmForceOutput {
  double *node_x, *node_y, *prev_x, *prev_y, *next_x, *next_y, *s0_x, *s0_y, *s1_x, *s1_y;
  double *energy, *dissipated, *gap, *inside;
};
void film_contact_forces(const FilmForceInput& in, std::size_t w0, std::size_t w1,
                         const FilmForceOutput& out);

}  // namespace dysmal
