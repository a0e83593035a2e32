#pragma once
// Scenario files (docs/SCENARIO_FORMAT.md): the thesis's format of section 5.1
// (Workspace:, Obstacles:, Robot:) plus Start:, Goal: and Settings:. Parsing checks
// everything it can before the C-space is built (syntax, ranges, simple polygons, true
// rectangles, a grid that tiles the workspace) and reports the first problem as one
// line "FILE:LINE: what was expected, what was found" (wenn::input_error).
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace wenn::scenario {

struct vec2 {
  double x = 0, y = 0;
};

/// An obstacle or a robot as written: its type line and its vertices, in order.
struct shape_spec {
  std::string type;           ///< "Triangle", "Rectangle" or "Polygon"
  std::vector<vec2> vertices; ///< Triangle 3, Rectangle 4, Polygon N
  int line = 0;               ///< line of the type line, for later error messages
};

/// A configuration as written: world units and degrees.
struct pose {
  double x = 0, y = 0, theta_degrees = 0;
  int line = 0;
};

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

struct scenario {
  std::string source; ///< file name, for messages
  std::string text;   ///< the file, verbatim (stored in the run file as /scenario)
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  std::vector<shape_spec> obstacles;
  std::vector<shape_spec> robots;
  std::vector<pose> starts; ///< one per robot, robot order
  std::vector<pose> goals;  ///< one per robot, robot order
  struct settings settings;
};

/// Parses scenario text; source names it in error messages.
scenario parse(std::string_view text, const std::string& source);
/// Reads and parses a file ("FILE: cannot open" if it cannot be read).
scenario read(const std::filesystem::path& path);

} // namespace wenn::scenario
