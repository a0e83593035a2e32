#pragma once
// What the scenario parser checks of a shape as written (scenario.cpp): a simple polygon
// with non-zero area, a rectangle with four right angles. Each problem names vertices and
// edges by number and line.
#include "wenn/scenario/scenario.hpp"

#include <string>
#include <vector>

namespace wenn::scenario::detail {

struct vertex_at {
  vec2 v;
  int line;
};

// What is wrong with the polygon, empty when it is simple with non-zero area: no
// repeated neighbouring vertices, neighbouring edges meeting only at their shared
// vertex, other edges not meeting at all.
std::string simplicity_problem(const std::vector<vertex_at>& vs);

// What keeps four vertices from being a rectangle, empty when each corner is a right
// angle (with non-zero edges, four right angles in a row close only as a rectangle).
std::string rectangle_problem(const std::vector<vertex_at>& vs);

} // namespace wenn::scenario::detail
