// The thesis's cases 5 to 8 (section 5.3) end to end through the libraries: each robot's
// holonomic field and path, its car-like conversion, the coordination field and its
// schedule; then every step and the motion between steps checked with exact polygon
// tests against the other robots and the obstacles.
#include "wenn/coordination/coordination.hpp"
#include "wenn/planning/carlike.hpp"
#include "wenn/planning/holonomic.hpp"
#include "wenn/sapf/setup.hpp"
#include "wenn/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

namespace wenn {
namespace {

kinematics::pose pose_of(const scenario::pose& p) {
  return {Eigen::Vector2d(p.x, p.y), p.theta_degrees * std::numbers::pi / 180.0};
}

struct planned {
  std::vector<coordination::robot_path> paths;
  std::vector<geometry::workspace> workspaces; // one per robot (the same obstacles)
  coordination::schedule_result schedule;
};

// Every robot's field, holonomic path and (for car-like scenarios) car-like path, then
// the coordination field and schedule: what `wenn plan` does, through the libraries.
// spacing 0: the default.
planned plan_scenario(const scenario::scenario& sc, const std::string& file, double spacing = 0) {
  const execution_context ctx(2);
  run_options opt;
  opt.mode = stepper_mode::event;
  planned p;
  std::vector<geometry::polygon> robots;
  for (std::size_t r = 0; r < sc.robots.size(); ++r) {
    const auto cs = planning::build_cspace(scenario::load(sc), r);
    robots.push_back(cs.robot);
  }
  if (spacing == 0) spacing = coordination::default_spacing(robots);
  for (std::size_t r = 0; r < sc.robots.size(); ++r) {
    const auto cs = planning::build_cspace(scenario::load(sc), r);
    sapf::sapf_field f(cs.field_shape, cs.neighbourhood);
    sapf::map_cspace(f, cs.occupancy, cs.goal.cell);
    run(f, ctx, opt);
    const auto rows = planning::to_world(
        cs, planning::descend(cs.field_shape, f.activation(), cs.start.cell, cs.neighbourhood));
    p.workspaces.push_back(cs.workspace);
    if (sc.settings.kinematics != "carlike") {
      EXPECT_GE(rows.size(), 3u) << file << " robot " << r << " has no path";
      p.paths.push_back(coordination::robot_path::from_rows(rows, cs.robot, spacing));
      continue;
    }
    planning::carlike_options co;
    co.radius = sc.settings.turning_radius;
    co.step = planning::default_step(cs, co.radius);
    co.shortcut_iterations = sc.settings.shortcut_iterations;
    co.seed = static_cast<std::uint64_t>(sc.settings.seed);
    co.reverse_cost = sc.settings.reverse_cost;
    co.reversal_cost = sc.settings.reversal_cost;
    const auto car =
        planning::to_carlike(cs, rows, pose_of(sc.starts[r]), pose_of(sc.goals[r]), co);
    EXPECT_TRUE(car.found) << file << " robot " << r << ": " << car.why;
    p.paths.push_back(
        coordination::robot_path::from_curves(car.pieces, pose_of(sc.goals[r]), cs.robot, spacing));
  }
  const auto d = coordination::build_diagram(p.paths,
                                             sc.settings.coordination == "polygons"
                                                 ? coordination::collision_test::polygons
                                                 : coordination::collision_test::circles,
                                             sc.settings.coordination_moves == "single" ? 1 : 0);
  sapf::sapf_field f(d.grid, d.order);
  sapf::map_cspace(f, d.occupancy, d.grid.size() - 1);
  run(f, ctx, opt);
  p.schedule = coordination::schedule(d, f.activation());
  return p;
}

planned plan_case(const std::string& file) {
  return plan_scenario(scenario::read(std::string(WENN_SOURCE_DIR) + "/scenarios/" + file), file);
}

// The schedule at every step and at 3 points on the way to the next, each robot on its
// own path's exact motion: no two robots overlap, none touches an obstacle or the
// border (exact polygon tests); every robot advances or waits. Returns the checks made.
int check_all_the_way(const planned& p, bool straight) {
  const auto& s = p.schedule;
  const int k = static_cast<int>(p.paths.size());
  const index_t T = s.length();
  auto idx = [&](index_t t, int a) { return s.steps[static_cast<std::size_t>(t * k + a)]; };
  std::vector<geometry::exact_collision_checker> obstacles;
  for (int a = 0; a < k; ++a)
    obstacles.emplace_back(p.workspaces[static_cast<std::size_t>(a)],
                           p.paths[static_cast<std::size_t>(a)].robot());
  int checks = 0;
  for (index_t t = 0; t < T; ++t) {
    for (int a = 0; a < k; ++a) {
      EXPECT_GE(idx(t, a), t ? idx(t - 1, a) : 0);
      EXPECT_LE(idx(t, a), t ? idx(t - 1, a) + 1 : 0);
      if (::testing::Test::HasFailure()) return checks;
    }
    // At the step and at 3 points on the way to the next, each robot on its own curve.
    for (int q = 0; q < (t + 1 < T ? 4 : 1); ++q) {
      std::vector<geometry::polygon> polys;
      for (int a = 0; a < k; ++a) {
        const auto& path = p.paths[static_cast<std::size_t>(a)];
        const double from = static_cast<double>(idx(t, a));
        const double to = t + 1 < T ? static_cast<double>(idx(t + 1, a)) : from;
        const double t_a = from + (to - from) * q / 4.0;
        // Holonomic legs: straight between samples, computed here from the samples.
        const auto lo = path.sample(static_cast<index_t>(std::floor(t_a)));
        const auto hi = path.sample(
            std::min<index_t>(static_cast<index_t>(std::floor(t_a)) + 1, path.size() - 1));
        const double u = t_a - std::floor(t_a);
        const kinematics::pose pose =
            straight ? kinematics::pose{lo.position + u * (hi.position - lo.position),
                                        lo.theta + u * std::remainder(hi.theta - lo.theta,
                                                                      2 * std::numbers::pi)}
                     : path.at(t_a);
        EXPECT_FALSE(obstacles[static_cast<std::size_t>(a)].in_collision(
            pose.position.x(), pose.position.y(), pose.theta))
            << "robot " << a << " hits an obstacle or the border at step " << t << " + " << q
            << "/4";
        if (::testing::Test::HasFailure()) return checks;
        polys.push_back(
            geometry::place(path.robot(), pose.position.x(), pose.position.y(), pose.theta));
      }
      for (int a = 0; a < k; ++a)
        for (int b = a + 1; b < k; ++b) {
          EXPECT_FALSE(geometry::intersects(polys[static_cast<std::size_t>(a)],
                                            polys[static_cast<std::size_t>(b)]))
              << "robots " << a << " and " << b << " overlap at step " << t << " + " << q << "/4";
          if (::testing::Test::HasFailure()) return checks;
          ++checks;
        }
    }
  }
  return checks;
}

class ThesisCase : public ::testing::TestWithParam<const char*> {};

TEST_P(ThesisCase, ScheduleKeepsEveryRobotApartAndOffTheObstaclesAllTheWay) {
  const planned p = plan_case(GetParam());
  const auto& s = p.schedule;
  ASSERT_EQ(s.status, coordination::outcome::found) << s.why;
  const int k = static_cast<int>(p.paths.size());
  ASSERT_EQ(k, 3);
  const index_t T = s.length();
  auto idx = [&](index_t t, int a) { return s.steps[static_cast<std::size_t>(t * k + a)]; };
  EXPECT_GT(check_all_the_way(p, false), 3 * 4 * 100);
  // Every robot ends at its exact goal.
  const auto sc = scenario::read(std::string(WENN_SOURCE_DIR) + "/scenarios/" + GetParam());
  for (int a = 0; a < k; ++a) {
    const auto& end = p.paths[static_cast<std::size_t>(a)].sample(idx(T - 1, a));
    const auto goal = pose_of(sc.goals[static_cast<std::size_t>(a)]);
    EXPECT_EQ(end.position, goal.position);
    EXPECT_EQ(end.theta, goal.theta);
  }
}

// One robot at a time (`coordination_moves single`), cases 5-8 tell the story of
// section 5.3.2: robot 3 moves from its start and stops a few steps before its goal
// (robot 1's start) while robots 1 and 2 stand; then robot 2 drives from its start to
// its goal (robot 3's start, now empty); then robot 1 from its start to its goal (robot
// 2's start); then robot 3 finishes, once robot 1 has left its goal. Each step moves
// exactly one robot, and the schedule is sound all the way.
TEST_P(ThesisCase, OneRobotAtATimeTellsTheStoryOfSection532) {
  const std::string file = std::string(WENN_SOURCE_DIR) + "/scenarios/" + GetParam();
  const auto plain = scenario::read(file);
  const auto sc = scenario::parse(plain.text + "coordination_moves single\n", file);
  const planned p = plan_scenario(sc, file);
  const auto& s = p.schedule;
  ASSERT_EQ(s.status, coordination::outcome::found) << s.why;
  const int k = static_cast<int>(p.paths.size());
  ASSERT_EQ(k, 3);
  EXPECT_GT(check_all_the_way(p, false), 3 * 4 * 100);
  // The runs of steps moving the same robot: (robot, its sample after the run).
  std::vector<std::pair<int, index_t>> runs;
  for (index_t t = 1; t < s.length(); ++t) {
    int movers = 0, who = -1;
    for (int a = 0; a < k; ++a)
      if (s.steps[static_cast<std::size_t>(t * k + a)] !=
          s.steps[static_cast<std::size_t>((t - 1) * k + a)]) {
        ++movers;
        who = a;
      }
    ASSERT_EQ(movers, 1) << "step " << t;
    const index_t at = s.steps[static_cast<std::size_t>(t * k + who)];
    if (runs.empty() || runs.back().first != who)
      runs.emplace_back(who, at);
    else
      runs.back().second = at;
  }
  auto last = [&](int a) { return p.paths[static_cast<std::size_t>(a)].size() - 1; };
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].first, 2);                    // robot 3 first,
  EXPECT_LT(runs[0].second, last(2));             // short of its goal,
  EXPECT_GT(runs[0].second, last(2) / 2);         // most of its way
  EXPECT_EQ(runs[1], std::make_pair(1, last(1))); // robot 2, start to goal
  EXPECT_EQ(runs[2], std::make_pair(0, last(0))); // robot 1, start to goal
  EXPECT_EQ(runs[3], std::make_pair(2, last(2))); // robot 3 finishes
}

// scenarios/crossing.ws: two robots reaching the crossing of their paths at once; the
// default schedule, robots advancing together where they can, makes one wait for the
// other, and is sound all the way.
TEST(Crossing, TheDefaultScheduleMakesOneRobotWait) {
  const planned p = plan_case("crossing.ws");
  const auto& s = p.schedule;
  ASSERT_EQ(s.status, coordination::outcome::found) << s.why;
  EXPECT_GT(check_all_the_way(p, true), 100);
  const index_t T = s.length();
  std::vector<index_t> waits(2, 0);
  for (index_t t = 1; t < T; ++t)
    for (int a = 0; a < 2; ++a) {
      const index_t now = s.steps[static_cast<std::size_t>(t * 2 + a)],
                    before = s.steps[static_cast<std::size_t>((t - 1) * 2 + a)];
      if (now == before && now < p.paths[static_cast<std::size_t>(a)].size() - 1) ++waits[a];
    }
  // Exactly one of them waits, and for a while: long enough for the other to pass.
  EXPECT_EQ(std::min(waits[0], waits[1]), 0);
  EXPECT_GT(std::max(waits[0], waits[1]), 10);
}

// k robots (rectangles at fixed, random orientations) from the left of a 14 x 14 room
// to the right, in shuffled order so their paths cross, past two obstacles in the
// middle.
std::string random_scenario(int k, std::mt19937_64& rng, bool polygons) {
  std::uniform_real_distribution<double> side(0.5, 0.8), jitter(-0.2, 0.2), angle(0, 180);
  std::vector<int> order(static_cast<std::size_t>(k));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::ostringstream s;
  s << "Workspace:\n0 14\n0 14\nObstacles:\n2\nRectangle\n6 3\n8 3\n8 5\n6 5\n"
    << "Rectangle\n6 9\n8 9\n8 11\n6 11\nRobots:\n"
    << k << "\n";
  for (int a = 0; a < k; ++a) {
    const double w = side(rng) / 2, h = side(rng) / 2;
    s << "Rectangle\n"
      << w << " " << -h << "\n"
      << w << " " << h << "\n"
      << -w << " " << h << "\n"
      << -w << " " << -h << "\n";
  }
  const double slot = 11.0 / k;
  std::vector<double> theta;
  s << "Start:\n";
  for (int a = 0; a < k; ++a) {
    theta.push_back(angle(rng));
    s << 2 + jitter(rng) << " " << 1.5 + slot * (a + 0.5) + jitter(rng) << " " << theta.back()
      << "\n";
  }
  s << "Goal:\n";
  for (int a = 0; a < k; ++a)
    s << 12 + jitter(rng) << " "
      << 1.5 + slot * (order[static_cast<std::size_t>(a)] + 0.5) + jitter(rng) << " "
      << theta[static_cast<std::size_t>(a)] << "\n";
  s << "Settings:\nresolution 0.5\nprotective_layer 0\ncoordination "
    << (polygons ? "polygons" : "circles") << "\n";
  return s.str();
}

TEST(RandomScenarios, TwoToFiveHolonomicRobotsAreScheduledApartAndOffTheObstacles) {
  std::mt19937_64 rng(13);
  int found = 0;
  const struct {
    int k, trials;
    double spacing;
  } plans[] = {{2, 4, 0.2}, {3, 3, 0.5}, {4, 2, 0.8}, {5, 2, 1.0}};
  for (const auto& plan : plans)
    for (int trial = 0; trial < plan.trials; ++trial) {
      const std::string text = random_scenario(plan.k, rng, trial % 2 == 1);
      SCOPED_TRACE(text);
      const auto sc = scenario::parse(text, "random.ws");
      const planned p = plan_scenario(sc, "random.ws", plan.spacing);
      if (::testing::Test::HasFailure()) return;
      if (p.schedule.status != coordination::outcome::found) {
        // A failure must name at least two robots; the library test checks it against
        // an independent search of the diagram.
        EXPECT_GE(p.schedule.robots.size(), 2u) << p.schedule.why;
        continue;
      }
      ++found;
      EXPECT_GT(check_all_the_way(p, true), 0);
      if (::testing::Test::HasFailure()) return;
    }
  EXPECT_GE(found, 8);
}

INSTANTIATE_TEST_SUITE_P(Section53, ThesisCase,
                         ::testing::Values("case5.ws", "case6.ws", "case7.ws", "case8.ws"));

} // namespace
} // namespace wenn
