#pragma once
// The non-holonomic converter of section 4.6.2: a holonomic path (section 4.6.1) made
// drivable by a car of minimum turning radius R, from Reeds-Shepp curves (section
// 4.4.2): the thesis's splitting first, then the cheapest chain of certified curves
// through the path's configurations (a shortest path over them, the headings at the
// inner ones free among a few), then the thesis's optimisation: random pairs of path
// configurations joined by the cheapest curve when it is free and cheaper (section
// 4.6.2, Figure 5.7); then the chain search over the car path itself and a pattern
// search over the poses of its joints. "Cheapest" is the length unless reverse driving
// or changes of direction are given a cost.
//
// Soundness (docs/PLANNING.md, "Car-like paths"): a curve is accepted only when its
// certifier proves the robot free at every point of it, between samples too. By default
// the exact polygons (exact_certifier): the clearance at a sample bounds how far along
// the curve the robot stays free, since no point of the robot moves faster than
// 1 + reach / R per unit of arc length. Or the C-space's cells (cell_certifier): every
// sample's box of x, y and heading lies in free cells.
#include "wenn/kinematics/reeds_shepp.hpp"
#include "wenn/planning/holonomic.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace wenn::planning {

/// What the converter certifies car poses and Reeds-Shepp curves with: a curve it
/// certifies is free all the way, between samples too.
class certifier {
public:
  explicit certifier(double radius) : radius_(radius) {}
  virtual ~certifier() = default;
  double radius() const { return radius_; }
  virtual bool certified(const kinematics::pose& q) const = 0;
  virtual bool certified(const kinematics::curve& c) const = 0;
  /// Why a pose is not certified, for messages ("a cell its box meets is blocked...").
  virtual std::string refusal() const = 0;

private:
  double radius_;
};

/// The cells of a C-space as a checker of car poses and Reeds-Shepp curves.
class cell_certifier : public certifier {
public:
  /// Certifies on `occupancy` (cs.box_occupancy or cs.occupancy, C-order over cs.grid);
  /// `cs` must be 3-D (orientations > 1), and both must outlive the certifier; `step` is ds.
  cell_certifier(const cspace& cs, std::span<const std::uint8_t> occupancy, double radius,
                 double step);

  double step() const { return step_; }
  /// True when every cell whose closed box meets q's certification box
  /// [x +- ds/2] x [y +- ds/2] x [theta +- ds/(2R)] is free (theta periodic). A box that
  /// reaches past the grid is not certified.
  bool certified(const kinematics::pose& q) const override;
  /// Every sample of `c` at step ds is certified: the whole curve is free.
  bool certified(const kinematics::curve& c) const override;
  std::string refusal() const override;

private:
  const cspace& cs_;
  std::span<const std::uint8_t> occ_;
  double step_;
};

/// The exact polygons as a checker of car poses and Reeds-Shepp curves
/// (docs/PLANNING.md, "Exact certification"). A pose is certified when the robot there
/// is at least `clearance` from every obstacle and the border
/// (geometry::exact_collision_checker::clearance). A curve is certified from samples
/// chosen by their clearance: along a segment, within arc length s of a sample every
/// point of the robot moves at most k s (k = 1 on a line, 1 + reach / R on an arc), so a
/// sample of clearance c >= `clearance` covers the arc length (c - clearance / 2) / k
/// either side of it; the gaps left are sampled at their middles, breadth first, until
/// every point of the curve is covered, or a sample's clearance is below `clearance`
/// (refused). So along a certified curve the robot keeps at least clearance / 2 from
/// every obstacle and the border, between samples too.
class exact_certifier : public certifier {
public:
  /// `exact` must outlive the certifier; `clearance` > 0.
  exact_certifier(const geometry::exact_collision_checker& exact, double radius, double clearance);

  double clearance() const { return clearance_; }
  bool certified(const kinematics::pose& q) const override;
  bool certified(const kinematics::curve& c) const override;
  std::string refusal() const override;
  /// The robot's clearance at q, capped at `cap` (exact below it).
  double clearance_at(const kinematics::pose& q, double cap) const;

private:
  const geometry::exact_collision_checker& exact_;
  double clearance_, arc_factor_;
};

/// The default clearance of exact certification: a thousandth of the robot's reach (the
/// farthest vertex from its reference point), so it scales with the scenario.
double default_clearance(const geometry::polygon& robot);

/// The default ds: an eighth of the smaller of a cell and the arc R * dtheta that turns
/// the car by one orientation step, so a certification box meets at most two cells on
/// each axis and one curve's samples are far less than half a cell apart.
double default_step(const cspace& cs, double radius);

struct carlike_options {
  double radius = 1;
  double step = 0;               ///< ds; 0 = default_step
  int shortcut_iterations = 200; ///< random shortcut attempts
  std::uint64_t seed = 1;        ///< of the shortcut's generator (std::mt19937_64)
  /// The cost of a path: forward arc length + reverse_cost x reverse arc length +
  /// reversal_cost x changes of direction. 1 and 0: the plain length, as the thesis.
  double reverse_cost = 1;
  double reversal_cost = 0;
  /// Search the cheapest chain of certified curves through the configurations after
  /// the splitting (off: the thesis's splitting alone, then the shortcuts).
  bool chain_search = true;
  /// Rounds of the chain search over the car path itself after the shortcuts, at each
  /// of refine_spacings (stops along the path that many turning radii apart, headings
  /// turned a little); 0: none.
  int refine_rounds = 2;
  /// The refinement's spacings, in turn; more and finer is shorter and slower
  /// (bench/carlike_vs_ompl/README.md).
  std::vector<double> refine_spacings = {0.5, 0.37, 0.29};
  /// Last, move the joints between the pieces off the path (a pattern search over their
  /// poses, docs/PLANNING.md "Polishing").
  bool polish = true;
  /// What certifies poses and curves: the exact polygons (exact_certifier, at least
  /// `clearance` at every sample, half of it between samples) or the C-space's cells
  /// (cell_certifier, on the box-tested cells).
  enum class certification { exact, cells };
  certification certify = certification::exact;
  double clearance = 0; ///< exact: 0 = default_clearance
  /// With cells: certify on cs.occupancy (the protective layer counted as obstacle)
  /// rather than on cs.box_occupancy. Off by default: the holonomic path runs along the
  /// edge of the grown free space, and a curve through its configurations needs room
  /// beyond that edge (docs/PLANNING.md, "Car-like paths"); both are sound.
  bool certify_protective_layer = false;
};

struct carlike_path {
  bool found = false;
  std::string why;                       ///< when not found: what could not be made feasible
  std::vector<kinematics::curve> pieces; ///< successive, each starting where the last ended
  double length_of_splitting = 0;        ///< the thesis's splitting alone
  double length_before_shortcut = 0;     ///< after the chain search, before the shortcuts
  int pieces_before_shortcut = 0;
  int shortcuts = 0; ///< accepted shortcuts

  double length() const;
  /// Arc length driven in reverse.
  double reverse_length() const;
  /// forward + reverse_cost x reverse arc length + reversal_cost x reversals.
  double cost(double reverse_cost, double reversal_cost) const;
  /// Changes of the direction of travel along the whole path (cusps inside pieces and
  /// at the joints between them).
  int reversals() const;
  /// The pieces' words, separated by " | ".
  std::string words() const;
};

/// The car-like path from the exact `start` to the exact `goal` along the holonomic path
/// `rows` (K x 3, as to_world; its first and last rows are replaced by start and goal):
/// the whole path as one cheapest certified curve of the 48 words' candidates, split at
/// the configuration halving its length while a piece has none (the thesis); then, with
/// chain_search, the cheapest chain of certified curves through the configurations
/// (never dearer than the splitting's, which bounds the search); then
/// `shortcut_iterations` random shortcuts, `refine_rounds` rounds of the chain search
/// over the car path, and with `polish` the pattern search over its joints; none of
/// these makes the path dearer. Deterministic for given options.
/// Not found (with `why`) when start or goal is not certified, or no chain of certified
/// curves through the configurations exists.
carlike_path to_carlike(const cspace& cs, std::span<const double> rows,
                        const kinematics::pose& start, const kinematics::pose& goal,
                        const carlike_options& options);

/// The path sampled at arc-length steps of at most `step` (and cusps and joints as
/// samples): K x 4 rows of x, y, theta (radians, [0, 2 pi)), and the direction of travel
/// (+1 forward, -1 reverse) from the row to the next (the last row: its segment's).
std::vector<double> sample_rows(const carlike_path& path, double step);

/// The motion between successive rows of a car-like path, for the run file.
inline constexpr std::string_view carlike_motion =
    "along the Reeds-Shepp curves of the words attribute, through successive rows: arcs of "
    "the turning radius and straight lines, no sideways motion; free all the way: the "
    "robot polygon keeps at least half the converter's clearance from every obstacle "
    "polygon and the border";

} // namespace wenn::planning
