#include "wenn/tools/status.hpp"

namespace wenn::tools {

const char* plan_status::as_string() const {
  switch (code_) {
  case found:
    return "found";
  case start_in_collision:
    return "start_in_collision";
  case goal_in_collision:
    return "goal_in_collision";
  case not_connected:
    return "not_connected";
  case no_carlike_path:
    return "no_carlike_path";
  case start_collides:
    return "start_collides";
  case goal_collides:
    return "goal_collides";
  case blocked:
    return "blocked";
  case must_back_up:
    return "must_back_up";
  case cancelled:
    return "cancelled";
  }
  return "?";
}

plan_status plan_status::of(const planning::carlike_path& p) {
  if (p.found) return {};
  return {no_carlike_path, p.why};
}

plan_status plan_status::of(const coordination::schedule_result& s) {
  using coordination::outcome;
  switch (s.status) {
  case outcome::found:
    return {};
  case outcome::start_collides:
    return {start_collides, s.why, s.robots};
  case outcome::goal_collides:
    return {goal_collides, s.why, s.robots};
  case outcome::blocked:
    return {blocked, s.why, s.robots};
  case outcome::must_back_up:
    return {must_back_up, s.why, s.robots};
  }
  return {blocked, s.why, s.robots};
}

} // namespace wenn::tools
