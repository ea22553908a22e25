// Polygon geometry shared by forces, observables and the health checks.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/State.h"

namespace dysmal {

// The seed's gas constant choice: w_b = (p_out + sigma/R_b) * pi R_b^2 * dz.
double nominal_gas_constant(const State& s, double nominal_radius);
// A CCW ellipse ring of n nodes with semi-axes radius*sqrt(aspect), radius/sqrt(aspect).
std::vector<Vec2> ellipse_ring(Vec2 center, double radius, int n, double aspect, double angle);

// Signed (shoelace) area, perimeter and centroid of bubble b; positive area for a CCW ring.
double bubble_area(const State& s, int b);
double bubble_perimeter(const State& s, int b);
Vec2 bubble_centroid(const State& s, int b);
Vec2 bubble_mean_velocity(const State& s, int b);
double kinetic_energy(const State& s);

// The smallest over nodes of a node's mass over the model's mass for half its two segments,
// rho d_e dz (l_prev + l_next) / 2 (spec 4): 1 where masses follow the current lengths; the
// films' frequency at that node is the model's over its square root. 1 for an empty state.
double lightest_mass_share(const State& s);

// The ellipse with the same second moments of area as the polygon.
struct ShapeEllipse {
  double area = 0;
  Vec2 centroid;
  double semi_major = 0, semi_minor = 0;  // a >= b
  double orientation = 0;                 // angle of the major axis in (-pi/2, pi/2]
};
ShapeEllipse bubble_ellipse(const State& s, int b);
// The same for a bare ring of points (used by tests and generators).
ShapeEllipse polygon_ellipse(const std::vector<Vec2>& ring);

// True when closed segments p1-p2 and q1-q2 share a point.
bool segments_intersect(Vec2 p1, Vec2 p2, Vec2 q1, Vec2 q2);
// First pair (i, j) of non-adjacent segments of bubble b that cross, if any.
std::optional<std::pair<int, int>> bubble_self_intersection(const State& s, int b);

// True when point p lies inside bubble b's outline (even-odd rule; p is taken at its minimum
// image relative to the bubble's centroid in a periodic box).
bool point_in_bubble(const State& s, int b, Vec2 p);
// The first pair (a, b), a < b, of bubbles that overlap: a node or the centroid of one lies
// inside the other (bounding boxes first, so the cost is near linear for a foam). For refusing
// initial scenes; the running guard uses the contact modules' own checks.
std::optional<std::pair<int, int>> first_overlapping_bubbles(const State& s);

// The turning angle at node k of bubble b (rad, in (-pi, pi]): the angle from segment k - 1 to
// segment k; 2 pi / N at every node of a regular polygon, near +-pi at a hairpin.
double turning_angle(const State& s, int b, int k);
// The node with the largest |turning angle| over all bubbles (for health.csv).
double largest_turning_angle(const State& s);

// A folded outline (docs/model.md, "Model version 2.1"): a node whose |turning angle| passes
// kFoldAngle, or a segment whose material weight N dm_k passes kFoldWeight (or falls below its
// inverse). fold_at reports the first such place of bubble b, worst angle first.
constexpr double kFoldAngle = 2.5;   // rad (143 degrees); a regular 40-gon turns 0.157 rad
constexpr double kFoldWeight = 4.0;  // times the segment's share of the surface material
struct Fold {
  int bubble = -1, node = -1;
  double angle = 0;   // |turning angle| at the node (rad)
  double weight = 0;  // the largest weight of the node's two segments
  bool by_angle = false;
};
std::optional<Fold> fold_at(const State& s, int b);
// "bubble 103 folded at its node 1 (turning angle 2.98 rad; its segments there hold 5.5 and 0.9
// times their share of the surface material)", or "" when the bubble has no fold.
std::string describe_fold(const State& s, int b);

}  // namespace dysmal
