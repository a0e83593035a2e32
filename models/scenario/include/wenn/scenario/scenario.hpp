#pragma once
// Scenario files (docs/SCENARIO_FORMAT.md): the thesis's format of section 5.1
// (Workspace:, Obstacles:, Robot:) plus Start:, Goal: and Settings:. parse() gives the
// syntax as written (degrees; syntax, ranges, simple polygons, true rectangles, a grid
// that tiles the workspace), load() its meaning, one validated planning::problem. Both
// report the first problem as one line "FILE:LINE: what was expected, what was found"
// (wenn::input_error).
#include "wenn/planning/problem.hpp"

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

/// The Settings: section, as planning takes it.
using settings = planning::settings;

struct scenario {
  std::string source; ///< file name, for messages
  std::string text;   ///< the file, verbatim (stored in the run file as /scenario)
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  std::vector<shape_spec> obstacles;
  std::vector<shape_spec> robots;
  std::vector<pose> starts; ///< one per robot, robot order
  std::vector<pose> goals;  ///< one per robot, robot order
  planning::settings settings;
};

/// Parses scenario text; source names it in error messages.
scenario parse(std::string_view text, const std::string& source);
/// Reads and parses a file ("FILE: cannot open" if it cannot be read).
scenario read(const std::filesystem::path& path);

/// The scenario's meaning: the one validated planning problem (angles in radians). Checks
/// what the syntax alone cannot: each polygon valid for the exact geometry, each robot
/// fitting inside the workspace at one of the grid's orientations, and the C-obstacles
/// to draw within what any plan should take; errors name file and line (input_error).
planning::problem load(const scenario& sc);
/// read() and load().
planning::problem read_problem(const std::filesystem::path& path);

} // namespace wenn::scenario
