#pragma once
// How a planning step ended, the one result type the front ends read, like OMPL's
// PlannerStatus (an enum, operator bool, asString()) with our payload: the sentence that
// says why, and the robots it names. The models keep their own results (a car-like
// path's found and why, a schedule's outcome); plan_robot and coordinate turn each into
// this, so `wenn plan` prints and Python returns the same thing from one place.
#include "wenn/coordination/coordination.hpp"
#include "wenn/engine/run.hpp"
#include "wenn/planning/carlike.hpp"

#include <string>
#include <utility>
#include <vector>

namespace wenn::tools {

class plan_status {
public:
  enum code {
    found,
    start_in_collision, ///< one robot's start in a C-obstacle or its protective layer
    goal_in_collision,  ///< its goal
    not_connected,      ///< the wave from the goal never reached the start
    no_carlike_path,    ///< no certified car-like path along the holonomic one
    start_collides,     ///< two robots overlap at their starts
    goal_collides,      ///< two robots overlap at their goals
    blocked,            ///< the paths block each other for good
    must_back_up,       ///< only a schedule moving a robot back exists (back-up off)
    cancelled,          ///< the run was stopped (Ctrl-C, on_cycle)
  };

  plan_status() = default;
  plan_status(code c, std::string why, std::vector<int> robots = {})
      : code_(c), why_(std::move(why)), robots_(std::move(robots)) {}

  code value() const { return code_; }
  explicit operator bool() const { return code_ == found; }
  /// The sentence, empty when found.
  const std::string& why() const { return why_; }
  /// The robots a failure names, 0-based, ascending; empty when found or for one robot.
  const std::vector<int>& robots() const { return robots_; }
  /// "found", "start_in_collision", ..., "must_back_up", "cancelled".
  const char* as_string() const;

  /// A car-like path's result.
  static plan_status of(const planning::carlike_path& p);
  /// A schedule's result, its robots as the schedule names them.
  static plan_status of(const coordination::schedule_result& s);

private:
  code code_ = found;
  std::string why_;
  std::vector<int> robots_;
};

} // namespace wenn::tools
