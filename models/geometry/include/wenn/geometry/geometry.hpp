#pragma once
// Polygons and configuration-space obstacles (section 4.2) for a polygonal robot among
// polygonal obstacles. Angles are radians here; the robot's reference point is its local
// origin. Points, rotations and placements are Eigen types, shared with the planners'
// poses. The rasterised C-space is in cspace.hpp.
#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

namespace wenn::geometry {

/// A point or vector of the plane, in world units.
using point = Eigen::Vector2d;

/// A simple polygon: vertices in order (either orientation), not repeated at the end.
using polygon = std::vector<point>;

/// The rigid motion of configuration (x, y, theta): turn by theta about the reference
/// point, then move it to (x, y) (section 4.6.1).
Eigen::Isometry2d placement(double x, double y, double theta);

/// The robot's polygon given in its own frame, rotated by theta and moved to (x, y).
polygon place(const polygon& local, double x, double y, double theta);

/// Empty when p is a valid simple polygon (Boost.Geometry's validity: at least 3 distinct
/// finite vertices, no self-intersection or spike, non-zero area); otherwise a short
/// reason. convex_pieces, exact_collision_checker and rasterise throw
/// std::invalid_argument with it; callers can check first to report a user's input.
std::string polygon_problem(const polygon& p);

/// Signed area (positive when counter-clockwise).
double signed_area(const polygon& p);
/// Convex and non-degenerate: every turn the same way (vertices where the boundary goes
/// straight on are allowed), winding around once.
bool is_convex(const polygon& p);
/// Convex hull, counter-clockwise, no collinear points.
polygon convex_hull(std::vector<point> pts);
/// Convex pieces whose union is p, counter-clockwise, interiors disjoint: p itself, made
/// counter-clockwise, when convex; otherwise from ear clipping and the Hertel-Mehlhorn
/// merge, with p's vertices. For non-convex robots and obstacles, whose C-obstacle is the
/// union of the pieces' C-obstacles. Throws std::invalid_argument when p is not simple.
std::vector<polygon> convex_pieces(const polygon& p);

/// The C-obstacle of a convex robot (local frame) at orientation theta and a convex
/// obstacle: every reference-point position at which the robot touches the obstacle.
/// Built from the type A (robot edge on obstacle vertex) and type B (robot vertex on
/// obstacle edge) contacts of section 4.2, counter-clockwise, without repeated or
/// collinear vertices. Either input orientation; throws std::invalid_argument when an
/// input is not convex.
polygon c_obstacle(const polygon& robot_local, double theta, const polygon& obstacle);

/// A convex polygon grown by an axis-aligned square of half side `half_side` >= 0: the
/// Minkowski sum, counter-clockwise. Every point within `half_side` of the polygon in
/// both x and y lies in it, and nothing else.
polygon grown_by_square(const polygon& convex, double half_side);

/// The largest distance of a vertex from the origin: what bounds how far any point of
/// the polygon moves when it turns about the origin.
double reach(const polygon& local);

/// Exact predicates (Boost.Geometry) on closed simple polygons of either orientation:
/// touching counts.
bool intersects(const polygon& a, const polygon& b);
bool contains(const polygon& p, point q);
/// The smallest distance between two closed polygons (Boost.Geometry): 0 when they
/// touch or overlap.
double distance(const polygon& a, const polygon& b);

struct workspace {
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  std::vector<polygon> obstacles;
};

/// The one collision test that planners, the car-like converter and the coordination
/// space share. Must be thread safe (const, no hidden state).
class collision_checker {
public:
  virtual ~collision_checker() = default;
  /// True when the robot at (x, y, theta) touches an obstacle or leaves the workspace
  /// (the border is an obstacle).
  virtual bool in_collision(double x, double y, double theta) const = 0;
};

/// Tests the placed robot polygon against every obstacle polygon (closed: touching is a
/// collision) and the border (the robot must lie strictly inside the rectangle). Throws
/// std::invalid_argument when the robot or an obstacle is not a simple polygon.
class exact_collision_checker : public collision_checker {
public:
  exact_collision_checker(workspace ws, polygon robot_local);
  bool in_collision(double x, double y, double theta) const override;
  /// How far the robot at (x, y, theta) is from every obstacle and the border, capped:
  /// min(cap, the distance to the nearest obstacle, the smallest distance of a robot
  /// vertex to a side of the workspace); 0 when it touches or overlaps an obstacle or
  /// does not lie strictly inside the workspace. Computed over the convex pieces of the
  /// robot and the obstacles (separating axes, then vertex-to-edge distances), up to
  /// rounding; obstacle pieces whose bounding box is at least `cap` from the robot's are
  /// not measured (they are no nearer). Moving every point of the robot by less than the
  /// clearance cannot make it collide.
  double clearance(double x, double y, double theta, double cap) const;
  const polygon& robot() const { return robot_; }

private:
  workspace ws_;                                       ///< obstacles stored counter-clockwise
  polygon robot_;                                      ///< counter-clockwise, every vertex kept
  std::vector<std::array<double, 4>> obstacle_bounds_; ///< xmin, xmax, ymin, ymax
  // For clearance: the convex pieces (counter-clockwise) and their edges' outward unit
  // normals; the robot's pieces one after another, piece p ending at robot_ends_[p].
  std::vector<polygon> obstacle_pieces_, obstacle_normals_;
  std::vector<std::array<double, 4>> piece_bounds_; ///< of obstacle_pieces_
  polygon robot_vertices_, robot_normals_;
  std::vector<std::size_t> robot_ends_;
};

} // namespace wenn::geometry
