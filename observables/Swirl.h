// Measures of the swirl (docs/polydisperse.md), as functions on bubble centroids and
// velocities that the `swirl` observable (observables/Swirl.cc) and its tests share. Bubbles are
// points here: their centroids and mean node velocities.
#pragma once

#include <vector>

#include "engine/State.h"

namespace dysmal {

struct BubblePoints {
  std::vector<Vec2> x, v;  // centroid and mean velocity of each bubble
  double period = 0;       // > 0: x is periodic with this length (minimum image)
};

// The bubbles' centroids and mean velocities (period: the box's when periodic).
BubblePoints bubble_points(const State& s);

// Non-affine velocities: each bubble's velocity minus the mean flow at its height. The mean flow
// is the mean x-velocity of the bubbles in each horizontal bin (bins between y0 and y1), placed
// at their mean height and interpolated linearly between bins (extrapolated beyond the end ones):
// a flow u_x(y) linear in y, a pure shear, gives zero to rounding.
std::vector<Vec2> nonaffine_velocities(const BubblePoints& p, double y0, double y1, int bins);

// The velocity gradient of field u at each point: the least-squares G with u_j - u_i = G (x_j -
// x_i) over the points j within `radius` of i (minimum image in x), exact for a linear field;
// the vorticity is G_yx - G_xy (2 Omega for a rigid rotation at Omega). NaN where fewer than 3
// neighbours or a degenerate spread.
std::vector<double> point_vorticity(const BubblePoints& p, const std::vector<Vec2>& u,
                                    double radius);

// The correlation length of field u: C(r) = <u_i . u_j> / <u . u> over pairs at distance r, in
// bins of width dr up to r_max; the length is the first r where C falls below 1/e (linear
// interpolation between bin centres); r_max when it never does, 0 when u is zero.
double correlation_length(const BubblePoints& p, const std::vector<Vec2>& u, double dr,
                          double r_max);

// Falk and Langer's D^2_min of each point between two times (Phys. Rev. E 57, 7192, 1998): the
// least-squares residual sum_j |d_ij(t) - J d_ij(t0)|^2 of the best local affine map J over the
// neighbours j within `radius` of i at t0 (d_ij = x_j - x_i, minimum image in x), divided by the
// neighbour count. Zero for an affine motion; NaN where fewer than 3 neighbours.
std::vector<double> d2min(const std::vector<Vec2>& before, const std::vector<Vec2>& after,
                          double period, double radius);

}  // namespace dysmal
