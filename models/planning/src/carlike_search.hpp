// The converter's search (carlike_search.cpp), shared with to_carlike (carlike.cpp): what
// a path costs, the cheapest certified curve, the chain search over stops, and the
// refinement and polish that shorten a certified path; and two_pi, which the certifiers
// (certifiers.cpp) use too.
#pragma once

#include "wenn/planning/carlike.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <vector>

namespace wenn::planning::detail {

inline constexpr double two_pi = 2.0 * std::numbers::pi;

// What a path costs (carlike_options): forward arc length, reverse arc length at
// `reverse` each, and `reversal` a change of direction.
struct costs {
  double reverse = 1, reversal = 0;
  // A lower bound on the cost of any path between points this far apart.
  double floor(double distance) const { return std::min(1.0, reverse) * distance; }
  bool plain() const { return reverse == 1 && reversal == 0; }
};

// The 48 words' candidates with their costs, cheapest first; of equal costs, fewer
// segments first (a word degenerating to a shorter one), then the words' order.
std::vector<std::pair<double, kinematics::curve>>
by_cost(const kinematics::pose& from, const kinematics::pose& to, double radius, const costs& k);

// The cheapest certified curve of the 48 words' candidates.
std::optional<kinematics::curve> cheapest_certified(const certifier& cert,
                                                    const kinematics::pose& from,
                                                    const kinematics::pose& to, const costs& k);

// Configurations for a chain: at[i] holds the poses that stop i may take (the first and
// the last stop one pose each: the exact start and goal).
using stops = std::vector<std::vector<kinematics::pose>>;

// Adds `p` to `stop` when it is certified and not already there.
void add_pose(const certifier& cert, std::vector<kinematics::pose>& stop,
              const kinematics::pose& p);

// The cheapest chain of certified curves through the stops in their order, one pose of
// each, costing less than `bound`; empty when there is none (carlike_search.cpp).
// `reach`: a curve joins stops at most this many apart; `first_only`: of each pair of
// poses only the cheapest candidate is tried, else every candidate, cheapest first.
std::vector<kinematics::curve> cheapest_chain(const certifier& cert, const stops& at,
                                              const costs& k, double bound,
                                              std::size_t reach = SIZE_MAX,
                                              bool first_only = false);

// The chain search over the car path itself, at each of `spacings` in turn (turning
// radii between stops), `rounds` rounds at each.
void refine(const certifier& cert, carlike_path& path, const costs& k, int rounds,
            const std::vector<double>& spacings);

// The pattern search over the joints between the pieces.
void polish(const certifier& cert, carlike_path& path, const costs& k, int passes = 6);

} // namespace wenn::planning::detail
