#pragma once
// One planning problem, validated: the workspace and its obstacles, each robot's polygon
// with its start and goal as kinematics poses (world units, radians), the grid and the
// planners' settings. The scenario library makes one from a file (scenario::load): the
// parser checks the syntax, load the meaning (valid polygons, a robot that fits, a
// C-space that can be drawn), so the planners take it as it is. Every part keeps its
// line, so that a planner's own refusal can still name file and line.
#include "wenn/geometry/geometry.hpp"
#include "wenn/kinematics/reeds_shepp.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace wenn::planning {

/// The Settings: section (docs/SCENARIO_FORMAT.md), every key at its default unless set.
struct settings {
  double resolution = 0.5;              ///< cell size in world units
  int orientations = 1;                 ///< theta cells over 360 degrees; 1 = fixed, the start's
  int neighbourhood = 2;                ///< K of the field (section 3.1); 2 = 8 in 2-D, 18 in 3-D
  int protective_layer = 1;             ///< cells added around every C-obstacle (section 5.1.2)
  double turning_radius = 1.0;          ///< car-like robots (world units)
  std::string kinematics = "holonomic"; ///< "holonomic" or "carlike"
  int shortcut_iterations = 200;        ///< car-like: random shortcut attempts (section 4.6.2)
  double reverse_cost = 1;  ///< car-like: the cost of a unit of arc length driven in reverse
  double reversal_cost = 0; ///< car-like: the cost of a change of direction
  std::string coordination_moves = "together"; ///< several robots: "together" or "single"
  std::int64_t seed = 1;                       ///< car-like: seed of the shortcut's generator
  /// Several robots: how the coordination space (section 4.6.3) tests two robots for
  /// collision: "circles" (bounding circles, the thesis's), "polygons" (exact, less
  /// conservative) or "off" (each robot planned alone, as if the others were absent).
  std::string coordination = "circles";
  /// Spacing of the samples along each path in the coordination space (world units of
  /// travel); 0 = a tenth of the smallest robot's smaller side.
  double coordination_spacing = 0;
  /// Several robots: how the coordination space's axes are cut: "conflicts" (one cell for
  /// each stretch of a path where its robot meets no one, the samples elsewhere) or
  /// "fine" (one cell a sample along the whole path).
  std::string coordination_axes = "conflicts";
  /// Several robots, coordination_axes conflicts: the most cells one group's coordination
  /// space may have before its conflict stretches are cut into longer cells.
  double coordination_cells = 1e7;
  /// Several robots: "on" lets a robot move back along its path out of another's way
  /// where no schedule with every robot moving forward exists; "off" fails there.
  std::string coordination_back_up = "on";
  /// Line of every key the file sets, so later checks can name it; a key left at its
  /// default is absent. (A key we do not know is an error.)
  std::map<std::string, int> lines;
};

/// One robot: its polygon in its own frame and where it starts and ends.
struct robot {
  geometry::polygon shape;
  /// World units and radians: the angle as written, reduced modulo 360 degrees (exactly,
  /// in degrees) before it is turned into radians, so it lies in (-2 pi, 2 pi).
  kinematics::pose start, goal;
  int line = 0;     ///< the robot's type line
  std::string kind; ///< "Triangle", "Rectangle" or "Polygon", as written
};

struct problem {
  std::string source; ///< file name, for messages
  std::string text;   ///< the file, verbatim (stored in the run file as /scenario)
  geometry::workspace workspace;
  std::vector<int> obstacle_lines;         ///< the type line of each obstacle
  std::vector<std::string> obstacle_kinds; ///< "Triangle", "Rectangle" or "Polygon"
  std::vector<robot> robots;
  struct settings settings;

  /// "FILE:LINE" for a message about `line`.
  std::string at(int line) const { return source + ":" + std::to_string(line); }
};

} // namespace wenn::planning
