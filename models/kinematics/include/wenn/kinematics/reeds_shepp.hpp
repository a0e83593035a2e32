#pragma once
// Reeds-Shepp curves (Reeds and Shepp 1990): the shortest paths of a car that drives
// forward and backward along straight lines and arcs of a minimum turning radius R.
// They are the feasible sub-paths the non-holonomic planner substitutes for pieces of
// a holonomic path (thesis sections 4.4.2, 4.6.2 and 5.2): 48 words of 3 to 5
// segments, each a left arc (L), a straight line (S) or a right arc (R), travelled
// forward (+) or in reverse (-), with at most two reversals.
//
// Conventions: a pose is the position of the point that follows the curve (a car's
// rear-axle midpoint) and the heading theta, counter-clockwise from the world x axis,
// in radians. Lengths are in world units.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace wenn::kinematics {

struct pose {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double theta = 0; ///< radians; any real value (angles are compared modulo 2 pi)
};

/// The steering of one segment: full left, straight, full right.
enum class steer : std::uint8_t { left, straight, right };

/// 'L', 'S' or 'R'.
char letter(steer s);

struct segment {
  steer type = steer::straight;
  int direction = 1; ///< +1 forward, -1 reverse
  double length = 0; ///< world units, > 0
};

/// The pose reached from `from` by driving `signed_length` (negative: in reverse)
/// with steering `type` on arcs of radius `radius`, in closed form.
pose advance(const pose& from, steer type, double signed_length, double radius);

/// One Reeds-Shepp curve from a start pose to a goal pose.
class curve {
public:
  static constexpr int max_segments = 5;

  curve() = default;
  /// A curve of the given segments (at most five), driven from `start`. `goal` is the
  /// pose the curve was computed for; it is what `sample` reports as the last point.
  curve(const pose& start, const pose& goal, double radius, std::span<const segment> segments);

  const pose& start() const { return start_; }
  const pose& goal() const { return goal_; }
  double radius() const { return radius_; }
  /// Total length in world units: the sum of the segments' lengths.
  double length() const { return length_; }
  std::span<const segment> segments() const { return {segs_.data(), count_}; }
  /// The word, e.g. "L+ S+ R-"; empty when start equals goal.
  std::string word() const;

  /// The exact pose at arc length s (clamped to [0, length()]). theta is continuous
  /// from start().theta (not wrapped), so at(length()).theta equals goal().theta only
  /// modulo 2 pi.
  pose at(double s) const;
  /// The direction of travel (+1 or -1) of the segment holding arc length s; at a
  /// boundary, the segment that starts there (the last one at s = length()).
  int direction_at(double s) const;

private:
  pose start_, goal_;
  double radius_ = 1;
  double length_ = 0;
  std::array<segment, max_segments> segs_{};
  std::array<pose, max_segments> knots_{}; ///< the pose at the start of each segment
  std::array<double, max_segments> s0_{};  ///< the arc length there
  std::size_t count_ = 0;
};

/// The shortest Reeds-Shepp curve from `from` to `to` for turning radius `radius`
/// (> 0, finite; throws wenn::input_error otherwise, and for non-finite poses).
/// Segments shorter than 1e-12 R (rounding residue of a word that degenerates to a
/// shorter one) are dropped.
curve shortest(const pose& from, const pose& to, double radius);

/// shortest(from, to, radius) when its length is at most `limit`, else nothing: words
/// that cannot come under the limit are given up early (for searches that only want a
/// curve shorter than what they have).
std::optional<curve> shortest_below(const pose& from, const pose& to, double radius, double limit);

/// Every candidate the 48 words give for this pair (the words that have a solution
/// here; one curve per formula that succeeds, so a word may appear twice and some
/// candidates repeat others). The shortest is one of them.
std::vector<curve> candidates(const pose& from, const pose& to, double radius);

/// A point of a sampled curve.
struct sample_point {
  pose q;            ///< theta continuous, as curve::at
  double s = 0;      ///< arc length from the start
  int direction = 1; ///< of travel from this point to the next (the last: its segment's)
};

/// The curve at arc-length steps of at most `step` (> 0): every segment is cut into
/// equal pieces, its end points included, so cusps are samples. The first point is
/// the start; the last is the goal's position with theta = goal().theta shifted by
/// the multiple of 2 pi that continues the samples before it.
std::vector<sample_point> sample(const curve& c, double step);

/// Wraps an angle into (-pi, pi]: a turn, the shorter way round.
double wrap_angle(double a);

/// Wraps an angle into [0, 2 pi): a heading as the run file stores it.
double wrap_2pi(double a);

} // namespace wenn::kinematics
