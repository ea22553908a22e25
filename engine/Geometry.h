// Polygon geometry shared by forces, observables and the health checks.
#pragma once

#include <optional>

#include "engine/State.h"

namespace dysmal {

// Signed (shoelace) area, perimeter and centroid of bubble b; positive area for a CCW ring.
double bubble_area(const State& s, int b);
double bubble_perimeter(const State& s, int b);
Vec2 bubble_centroid(const State& s, int b);
Vec2 bubble_mean_velocity(const State& s, int b);
double kinetic_energy(const State& s);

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

}  // namespace dysmal
