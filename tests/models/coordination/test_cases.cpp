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

planned plan_case(const std::string& file) {
  const auto sc = scenario::read(std::string(WENN_SOURCE_DIR) + "/scenarios/" + file);
  const execution_context ctx(2);
  run_options opt;
  opt.mode = stepper_mode::event;
  planned p;
  std::vector<geometry::polygon> robots;
  for (std::size_t r = 0; r < sc.robots.size(); ++r) {
    const auto cs = planning::build_cspace(sc, r);
    robots.push_back(cs.robot);
  }
  const double spacing = coordination::default_spacing(robots);
  for (std::size_t r = 0; r < sc.robots.size(); ++r) {
    const auto cs = planning::build_cspace(sc, r);
    sapf::sapf_field f(cs.field_shape, cs.neighbourhood);
    sapf::map_cspace(f, cs.occupancy, cs.goal.cell);
    run(f, ctx, opt);
    const auto rows = planning::to_world(
        cs, planning::descend(cs.field_shape, f.activation(), cs.start.cell, cs.neighbourhood));
    planning::carlike_options co;
    co.radius = sc.settings.turning_radius;
    co.step = planning::default_step(cs, co.radius);
    co.shortcut_iterations = sc.settings.shortcut_iterations;
    co.seed = static_cast<std::uint64_t>(sc.settings.seed);
    const auto car = planning::to_carlike(cs, rows, pose_of(sc.starts[r]), pose_of(sc.goals[r]), co);
    EXPECT_TRUE(car.found) << file << " robot " << r << ": " << car.why;
    p.paths.push_back(
        coordination::robot_path::from_curves(car.pieces, pose_of(sc.goals[r]), cs.robot, spacing));
    p.workspaces.push_back(cs.workspace);
  }
  const auto d = coordination::build_diagram(p.paths, coordination::collision_test::circles);
  sapf::sapf_field f(d.grid, d.order);
  sapf::map_cspace(f, d.occupancy, d.grid.size() - 1);
  run(f, ctx, opt);
  p.schedule = coordination::schedule(d, f.activation());
  return p;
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
  std::vector<geometry::exact_collision_checker> obstacles;
  for (int a = 0; a < k; ++a)
    obstacles.emplace_back(p.workspaces[static_cast<std::size_t>(a)],
                           p.paths[static_cast<std::size_t>(a)].robot());
  int checks = 0;
  for (index_t t = 0; t < T; ++t) {
    for (int a = 0; a < k; ++a) {
      ASSERT_GE(idx(t, a), t ? idx(t - 1, a) : 0);
      ASSERT_LE(idx(t, a), t ? idx(t - 1, a) + 1 : 0);
    }
    // At the step and at 3 points on the way to the next, each robot on its own curve.
    for (int q = 0; q < (t + 1 < T ? 4 : 1); ++q) {
      std::vector<geometry::polygon> polys;
      for (int a = 0; a < k; ++a) {
        const auto& path = p.paths[static_cast<std::size_t>(a)];
        const double from = static_cast<double>(idx(t, a));
        const double to = t + 1 < T ? static_cast<double>(idx(t + 1, a)) : from;
        const auto pose = path.at(from + (to - from) * q / 4.0);
        ASSERT_FALSE(obstacles[static_cast<std::size_t>(a)].in_collision(
            pose.position.x(), pose.position.y(), pose.theta))
            << "robot " << a << " hits an obstacle or the border at step " << t << " + " << q
            << "/4";
        polys.push_back(geometry::place(path.robot(), pose.position.x(), pose.position.y(),
                                        pose.theta));
      }
      for (int a = 0; a < k; ++a)
        for (int b = a + 1; b < k; ++b) {
          ASSERT_FALSE(geometry::intersects(polys[static_cast<std::size_t>(a)],
                                            polys[static_cast<std::size_t>(b)]))
              << "robots " << a << " and " << b << " overlap at step " << t << " + " << q << "/4";
          ++checks;
        }
    }
  }
  EXPECT_GT(checks, 3 * 4 * 100);
  // Every robot ends at its exact goal.
  const auto sc = scenario::read(std::string(WENN_SOURCE_DIR) + "/scenarios/" + GetParam());
  for (int a = 0; a < k; ++a) {
    const auto& end = p.paths[static_cast<std::size_t>(a)].sample(idx(T - 1, a));
    const auto goal = pose_of(sc.goals[static_cast<std::size_t>(a)]);
    EXPECT_EQ(end.position, goal.position);
    EXPECT_EQ(end.theta, goal.theta);
  }
}

INSTANTIATE_TEST_SUITE_P(Section53, ThesisCase,
                         ::testing::Values("case5.ws", "case6.ws", "case7.ws", "case8.ws"));

} // namespace
} // namespace wenn
