// OMPL's sampling planners on a car-like scenario, the reference wenn's car-like converter
// is measured against (bench/carlike_vs_ompl/README.md). Robot 1 of a .ws file in OMPL's
// Reeds-Shepp space (the scenario's turning radius, the workspace as bounds), with the
// project's exact polygon test (wenn::geometry::exact_collision_checker, the one wenn
// certifies with) at every 0.02 world units of Reeds-Shepp arc length. One JSON line per
// run on stdout. With --clearance C a state is valid only where the robot is at least C
// from every obstacle and the border: `--clearance wenn` asks for what a wenn car path
// keeps along its whole motion (half the converter's default clearance), so both sides
// are asked for the same margin.
//
//   bench_carlike_ompl SCENARIO --planner rrtconnect|rrtstar|bitstar --budget SECONDS
//                      --seed N [--seed N ...] [--step 0.02] [--clearance C|wenn]
#include "wenn/geometry/geometry.hpp"
#include "wenn/planning/carlike.hpp"
#include "wenn/scenario/scenario.hpp"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

namespace {

namespace ob = ompl::base;
namespace geometry = wenn::geometry;
namespace og = ompl::geometric;
using clock_type = std::chrono::steady_clock;

// OMPL's Reeds-Shepp space counts a motion's check points from its SE(2) parts (the
// larger of the Euclidean distance and the turn, each over its own extent), not from the
// curve's length, so a curve that loops back near its start would be checked only a few
// times. Here the count is the Reeds-Shepp length over the step: a check at least every
// `step` world units of arc length, as the brief of the benchmark asks.
class stepped_reeds_shepp : public ob::ReedsSheppStateSpace {
public:
  stepped_reeds_shepp(double radius, double step)
      : ReedsSheppStateSpace(radius), radius_(radius), step_(step) {}
  double radius() const { return radius_; }
  unsigned int validSegmentCount(const ob::State* a, const ob::State* b) const override {
    const double n = std::ceil(distance(a, b) / step_);
    return n < 1 ? 1u : static_cast<unsigned int>(n);
  }

private:
  double radius_, step_;
};

[[noreturn]] void usage(const std::string& what) {
  std::fprintf(stderr, "bench_carlike_ompl: expected %s\n", what.c_str());
  std::exit(2);
}

double number(const char* text, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || v <= 0)
    usage(what + ", got '" + text + "'");
  return v;
}

geometry::polygon polygon_of(const wenn::scenario::shape_spec& s) {
  geometry::polygon p;
  for (const auto& v : s.vertices) p.emplace_back(v.x, v.y);
  return p;
}

struct setup {
  wenn::scenario::scenario sc;
  std::unique_ptr<geometry::exact_collision_checker> checker;
  double step = 0.02;
  double clearance = 0; ///< the margin a valid state keeps; 0 = touching is refused only
};

void set_pose(ob::State* s, const wenn::scenario::pose& p) {
  auto* st = s->as<ob::SE2StateSpace::StateType>();
  st->setXY(p.x, p.y);
  st->setYaw(std::remainder(p.theta_degrees, 360.0) * std::numbers::pi / 180.0);
}

bool in_collision(const setup& su, const ob::State* s) {
  const auto* st = s->as<ob::SE2StateSpace::StateType>();
  if (su.checker->in_collision(st->getX(), st->getY(), st->getYaw())) return true;
  return su.clearance > 0 &&
         su.checker->clearance(st->getX(), st->getY(), st->getYaw(), su.clearance) < su.clearance;
}

// How near the robot comes to an obstacle at a state, capped where it no longer matters
// to the comparison (a hundredth of a world unit).
double clearance_at(const setup& su, const ob::State* s) {
  const auto* st = s->as<ob::SE2StateSpace::StateType>();
  return su.checker->clearance(st->getX(), st->getY(), st->getYaw(), 0.01);
}

// Our own check of a returned path, independent of OMPL's motion validator: every
// Reeds-Shepp curve between consecutive states sampled at `step` of arc length (both ends
// included) against the exact polygon test (and the clearance asked for, if any). The
// number of samples that collide; `nearest` is the smallest clearance among the samples.
long colliding_samples(const setup& su, const stepped_reeds_shepp& space,
                       const og::PathGeometric& path, long& samples, double& nearest) {
  long bad = 0;
  samples = 0;
  nearest = 0.01;
  ob::State* s = space.allocState();
  for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i) {
    const ob::State* a = path.getState(i);
    const ob::State* b = path.getState(i + 1);
    ob::ReedsSheppStateSpace::ReedsSheppPath rs = space.reedsShepp(a, b);
    const long n =
        std::max(1L, static_cast<long>(std::ceil(rs.length() * space.radius() / su.step)));
    bool first_time = false; // rs is the curve already
    for (long j = (i == 0 ? 0 : 1); j <= n; ++j) {
      space.interpolate(a, b, static_cast<double>(j) / static_cast<double>(n), first_time, rs, s);
      ++samples;
      if (in_collision(su, s)) ++bad;
      nearest = std::min(nearest, clearance_at(su, s));
    }
  }
  space.freeState(s);
  return bad;
}

bool same_pose(const ob::State* s, const wenn::scenario::pose& p) {
  const auto* st = s->as<ob::SE2StateSpace::StateType>();
  const double dtheta = std::remainder(st->getYaw() - p.theta_degrees * std::numbers::pi / 180.0,
                                       2 * std::numbers::pi);
  return std::hypot(st->getX() - p.x, st->getY() - p.y) < 1e-6 && std::abs(dtheta) < 1e-6;
}

void run(const setup& su, const std::string& planner_name, double budget, unsigned seed) {
  // Everything random is made after the seed, so a run's samples depend on its seed alone
  // (and on how far the clock lets it get).
  ompl::RNG::setSeed(seed);
  const auto& sc = su.sc;
  auto space = std::make_shared<stepped_reeds_shepp>(sc.settings.turning_radius, su.step);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, sc.xmin);
  bounds.setHigh(0, sc.xmax);
  bounds.setLow(1, sc.ymin);
  bounds.setHigh(1, sc.ymax);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&su](const ob::State* s) { return !in_collision(su, s); });
  // The same 0.02 units as a fraction of the space's extent, for anything in OMPL that
  // reads the fraction rather than validSegmentCount.
  si->setStateValidityCheckingResolution(su.step / space->getMaximumExtent());
  // OMPL's own validator for this space: the discrete one, keeping the curve between
  // checks instead of recomputing it for every check point.
  si->setMotionValidator(std::make_shared<ob::ReedsSheppMotionValidator>(si));
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  set_pose(start.get(), sc.starts[0]);
  set_pose(goal.get(), sc.goals[0]);
  pdef->setStartAndGoalStates(start, goal, 1e-9);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));

  ob::PlannerPtr planner;
  if (planner_name == "rrtconnect")
    planner = std::make_shared<og::RRTConnect>(si);
  else if (planner_name == "rrtstar")
    planner = std::make_shared<og::RRTstar>(si);
  else
    planner = std::make_shared<og::BITstar>(si);
  planner->setProblemDefinition(pdef);
  planner->setup();

  const auto t0 = clock_type::now();
  auto since = [&t0] { return std::chrono::duration<double>(clock_type::now() - t0).count(); };
  double first = -1;
  pdef->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost&) {
        if (first < 0) first = since();
      });
  const ob::PlannerStatus status = planner->solve(ob::timedPlannerTerminationCondition(budget));
  const double solve_seconds = since();
  const bool exact = status == ob::PlannerStatus::EXACT_SOLUTION;
  // RRTConnect stops at its first solution: that is its time to it.
  if (planner_name == "rrtconnect" && exact) first = solve_seconds;

  double length = -1, interpolated_length = -1;
  long bad = 0, samples = 0;
  double nearest = -1;
  bool ends = false;
  std::size_t states = 0;
  if (exact) {
    og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
    if (planner_name == "rrtconnect") {
      // The simplifier gets what is left of the same budget. One simplify() stops when a
      // round changes nothing, in a few tens of milliseconds; its shortcuts are random, so
      // it is called again until the budget is spent.
      og::PathSimplifier simplifier(si, pdef->getGoal(), pdef->getOptimizationObjective());
      while (since() < budget) {
        const ob::PlannerTerminationCondition left =
            ob::timedPlannerTerminationCondition(budget - since());
        simplifier.simplify(path, left, false);
      }
    }
    // The length is that of the Reeds-Shepp curves between the path's states, the curves
    // the motion validator checked and the car drives. The same sum after
    // path.interpolate() (states every 0.02 along those curves) is kept too, but it is
    // not the length of the same path: OMPL 1.5's reedsShepp() misses the straight word for
    // some short straight hops (0.02 along heading 0.807 comes back as a 0.048 curve),
    // which adds up to 5 units over a path of 31 (README.md).
    length = path.length();
    bad = colliding_samples(su, *space, path, samples, nearest);
    ends = same_pose(path.getState(0), sc.starts[0]) &&
           same_pose(path.getState(path.getStateCount() - 1), sc.goals[0]);
    path.interpolate(); // every 0.02 of arc length (validSegmentCount above)
    states = path.getStateCount();
    interpolated_length = path.length();
  }
  const double total = since();
  std::printf("{\"scenario\": \"%s\", \"planner\": \"%s\", \"budget\": %g, \"seed\": %u, "
              "\"solved\": %s, \"length\": %.6f, \"length_interpolated\": %.6f, "
              "\"first_solution_s\": %.6f, \"solve_s\": %.6f, \"total_s\": %.6f, "
              "\"checked_samples\": %ld, \"colliding_samples\": %ld, \"exact_ends\": %s, "
              "\"interpolated_states\": %zu, \"clearance\": %g, \"nearest_sample\": %g}\n",
              sc.source.c_str(), planner_name.c_str(), budget, seed, exact ? "true" : "false",
              length, interpolated_length, first, solve_seconds, total, samples, bad,
              ends ? "true" : "false", states, su.clearance, nearest);
  std::fflush(stdout);
  if (bad > 0)
    std::fprintf(stderr,
                 "bench_carlike_ompl: %s %s seed %u: %ld of %ld samples of the path collide\n",
                 sc.source.c_str(), planner_name.c_str(), seed, bad, samples);
}

} // namespace

int main(int argc, char** argv) {
  std::string file, planner, clearance;
  double budget = 0;
  setup su;
  std::vector<unsigned> seeds;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage("a value after " + a);
      return argv[++i];
    };
    if (a == "--planner") {
      planner = value();
      if (planner != "rrtconnect" && planner != "rrtstar" && planner != "bitstar")
        usage("--planner rrtconnect, rrtstar or bitstar, got '" + planner + "'");
    } else if (a == "--budget")
      budget = number(value(), "--budget SECONDS > 0");
    else if (a == "--step")
      su.step = number(value(), "--step > 0");
    else if (a == "--clearance") {
      clearance = value();
      if (clearance != "wenn")
        su.clearance = number(clearance.c_str(), "--clearance C > 0 or wenn");
    } else if (a == "--seed") {
      const char* v = value();
      char* end = nullptr;
      const unsigned long s = std::strtoul(v, &end, 10);
      // OMPL refuses seed 0 (it would pick a random one).
      if (end == v || *end != '\0' || s == 0 || s > 4294967295UL)
        usage(std::string("--seed a whole number 1..4294967295, got '") + v + "'");
      seeds.push_back(static_cast<unsigned>(s));
    } else if (!a.empty() && a[0] == '-')
      usage("an option --planner, --budget, --seed, --step or --clearance, got '" + a + "'");
    else if (file.empty())
      file = a;
    else
      usage("one scenario file, got a second: '" + a + "'");
  }
  if (file.empty() || planner.empty() || budget <= 0 || seeds.empty())
    usage("SCENARIO --planner P --budget SECONDS --seed N [--seed N ...]");
  try {
    su.sc = wenn::scenario::read(file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  if (su.sc.settings.kinematics != "carlike") {
    std::fprintf(stderr, "%s: expected 'kinematics carlike', got '%s'\n", file.c_str(),
                 su.sc.settings.kinematics.c_str());
    return 2;
  }
  geometry::workspace ws{su.sc.xmin, su.sc.xmax, su.sc.ymin, su.sc.ymax, {}};
  for (const auto& o : su.sc.obstacles) ws.obstacles.push_back(polygon_of(o));
  su.checker = std::make_unique<geometry::exact_collision_checker>(ws, polygon_of(su.sc.robots[0]));
  // What a certified wenn curve keeps everywhere (carlike.hpp, exact_certifier).
  if (clearance == "wenn")
    su.clearance = wenn::planning::default_clearance(su.checker->robot()) / 2;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  for (unsigned seed : seeds) run(su, planner, budget, seed);
  return 0;
}
