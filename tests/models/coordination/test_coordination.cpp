// Path coordination (section 4.6.3) checked against exact polygon tests: at every step
// of a schedule and between steps no two robots overlap; every robot ends at its goal
// and only advances or waits; failures match an independent search of the diagram.
#include "wenn/coordination/coordination.hpp"

#include "wenn/engine/execution.hpp"
#include "wenn/engine/stepper.hpp"
#include "wenn/sapf/setup.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <numbers>
#include <random>
#include <sstream>

namespace wenn {
namespace {

using coordination::collision_test;
using coordination::outcome;
using coordination::robot_path;
using kinematics::pose;

geometry::polygon rect(double w, double h) {
  return {{w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}, {-w / 2, -h / 2}};
}

// The holonomic motion between two samples, computed here: straight in x and y,
// theta the shorter way round.
pose lerp(const pose& a, const pose& b, double u) {
  return {a.position + u * (b.position - a.position),
          a.theta + u * std::remainder(b.theta - a.theta, 2 * std::numbers::pi)};
}

// Robot a's pose at real parameter t: for straight (holonomic) paths from the samples
// alone; for car-like ones from the path's curves.
pose pose_at(const robot_path& p, double t, bool straight) {
  if (!straight) return p.at(t);
  const double i = std::floor(t);
  if (i >= static_cast<double>(p.size() - 1)) return p.sample(p.size() - 1);
  return lerp(p.sample(static_cast<index_t>(i)), p.sample(static_cast<index_t>(i) + 1), t - i);
}

geometry::polygon placed(const robot_path& p, const pose& q) {
  return geometry::place(p.robot(), q.position.x(), q.position.y(), q.theta);
}

// Every rule a schedule must keep, checked at every step and at `between` points of each
// step's way; returns the first broken rule, empty when none.
std::string schedule_problem(const std::vector<robot_path>& paths,
                             const coordination::schedule_result& s, bool straight,
                             const geometry::collision_checker* obstacles_of_robot0 = nullptr,
                             int between = 4, bool backs = false) {
  const int k = static_cast<int>(paths.size());
  const index_t T = s.length();
  if (T < 1) return "empty schedule";
  auto idx = [&](index_t t, int a) { return s.steps[static_cast<std::size_t>(t * k + a)]; };
  for (int a = 0; a < k; ++a) {
    if (idx(0, a) != 0) return "robot " + std::to_string(a) + " does not start at sample 0";
    if (idx(T - 1, a) != paths[static_cast<std::size_t>(a)].size() - 1)
      return "robot " + std::to_string(a) + " does not end at its last sample";
    for (index_t t = 1; t < T; ++t) {
      const index_t d = idx(t, a) - idx(t - 1, a);
      if (d != 0 && d != 1 && !(backs && d == -1))
        return "robot " + std::to_string(a) + " jumps or goes back";
    }
  }
  for (index_t t = 0; t < T; ++t)
    for (int q = 0; q < (t + 1 < T ? between : 1); ++q) {
      const double tau = static_cast<double>(q) / between;
      std::vector<geometry::polygon> polys;
      for (int a = 0; a < k; ++a) {
        const double from = static_cast<double>(idx(t, a));
        const double to = t + 1 < T ? static_cast<double>(idx(t + 1, a)) : from;
        const auto& p = paths[static_cast<std::size_t>(a)];
        const pose qa = pose_at(p, from + tau * (to - from), straight);
        polys.push_back(placed(p, qa));
        if (a == 0 && obstacles_of_robot0 &&
            obstacles_of_robot0->in_collision(qa.position.x(), qa.position.y(), qa.theta))
          return "robot 0 hits an obstacle";
      }
      for (int a = 0; a < k; ++a)
        for (int b = a + 1; b < k; ++b)
          if (geometry::intersects(polys[static_cast<std::size_t>(a)],
                                   polys[static_cast<std::size_t>(b)])) {
            std::ostringstream m;
            m << "robots " << a << " and " << b << " overlap at step " << t << " + " << tau;
            return m.str();
          }
    }
  return {};
}

// The diagram's free cells searched here, independently of coordination.cpp: connected
// from the start to the goal over the full neighbourhood, and by advancing only.
struct reachability {
  bool connected = false, monotone = false;
};
reachability search(const coordination::diagram& d) {
  const shape& g = d.grid;
  const int k = g.rank();
  const index_t N = g.size();
  std::vector<index_t> c(static_cast<std::size_t>(k)), n(static_cast<std::size_t>(k));
  reachability r;
  if (d.occupancy[0] || d.occupancy[static_cast<std::size_t>(N - 1)]) return r;
  for (int monotone = 0; monotone < 2; ++monotone) {
    std::vector<std::uint8_t> seen(static_cast<std::size_t>(N), 0);
    std::deque<index_t> queue{0};
    seen[0] = 1;
    int lo = monotone ? 0 : -1;
    while (!queue.empty()) {
      const index_t i = queue.front();
      queue.pop_front();
      g.coords(i, c);
      int offsets = 1;
      for (int a = 0; a < k; ++a) offsets *= 2 - lo;
      for (int o = 0; o < offsets; ++o) {
        int rest = o;
        bool inside = true, moves = false;
        int moving = 0;
        for (int a = 0; a < k; ++a) {
          const int delta = rest % (2 - lo) + lo;
          rest /= 2 - lo;
          n[static_cast<std::size_t>(a)] = c[static_cast<std::size_t>(a)] + delta;
          moves = moves || delta != 0;
          moving += delta != 0;
          inside = inside && n[static_cast<std::size_t>(a)] >= 0 &&
                   n[static_cast<std::size_t>(a)] < g.dim(a);
        }
        if (!inside || !moves || moving > d.order) continue;
        const index_t j = g.linear(n);
        if (d.occupancy[static_cast<std::size_t>(j)] || seen[static_cast<std::size_t>(j)]) continue;
        seen[static_cast<std::size_t>(j)] = 1;
        queue.push_back(j);
      }
    }
    (monotone ? r.monotone : r.connected) = seen[static_cast<std::size_t>(N - 1)] != 0;
  }
  return r;
}

// The WENN field over a diagram (goal at the last index of every path), run by `mode`.
std::vector<std::int32_t> field_of(const coordination::diagram& d, stepper_mode mode) {
  sapf::sapf_field f(d.grid, d.order);
  sapf::map_cspace(f, d.occupancy, d.grid.size() - 1);
  const execution_context ctx(2);
  run_options opt;
  opt.mode = mode;
  run(f, ctx, opt);
  return {f.activation().begin(), f.activation().end()};
}

// k random rectangles crossing a small square along straight holonomic paths (turning on
// the way), with starts and goals apart.
std::vector<robot_path> random_paths(int k, double spacing, std::mt19937_64& rng, double room = 6) {
  std::uniform_real_distribution<double> side(0.6, 1.4), at(0.0, room),
      angle(-std::numbers::pi, std::numbers::pi);
  for (;;) {
    std::vector<robot_path> paths;
    std::vector<double> reach;
    std::vector<Eigen::Vector2d> starts, goals;
    for (int a = 0; a < k; ++a) {
      const auto robot = rect(side(rng), side(rng));
      const double rows[6] = {at(rng), at(rng), angle(rng), at(rng), at(rng), angle(rng)};
      paths.push_back(robot_path::from_rows(rows, robot, spacing));
      reach.push_back(geometry::reach(robot));
      starts.emplace_back(rows[0], rows[1]);
      goals.emplace_back(rows[3], rows[4]);
    }
    bool apart = true;
    for (int a = 0; a < k; ++a)
      for (int b = a + 1; b < k; ++b) {
        const double need =
            reach[static_cast<std::size_t>(a)] + reach[static_cast<std::size_t>(b)] + spacing;
        apart =
            apart &&
            (starts[static_cast<std::size_t>(a)] - starts[static_cast<std::size_t>(b)]).norm() >
                need &&
            (goals[static_cast<std::size_t>(a)] - goals[static_cast<std::size_t>(b)]).norm() > need;
      }
    if (apart) return paths;
  }
}

TEST(RobotPath, SamplesAreAtMostTheSpacingApartAndEndExactly) {
  const auto robot = rect(2, 1);
  const double rows[9] = {0, 0, 0, 3, 4, 1.0, 3, 4, -2.5};
  const auto p = robot_path::from_rows(rows, robot, 0.3);
  EXPECT_EQ(p.sample(0).position, Eigen::Vector2d(0, 0));
  EXPECT_EQ(p.sample(p.size() - 1).position, Eigen::Vector2d(3, 4));
  EXPECT_NEAR(p.length(), 5, 1e-12);
  const double r = geometry::reach(robot);
  for (index_t i = 0; i + 1 < p.size(); ++i) {
    // Every vertex moves at most point_step between samples, itself at most the spacing.
    const auto a = placed(p, p.sample(i)), b = placed(p, p.sample(i + 1));
    for (std::size_t v = 0; v < a.size(); ++v)
      EXPECT_LE((a[v] - b[v]).norm(), p.point_step() + 1e-12);
    EXPECT_LE((p.sample(i).position - p.sample(i + 1).position).norm(), p.reference_step() + 1e-12);
  }
  EXPECT_LE(p.point_step(), 0.3 + 1e-12);
  EXPECT_GT(p.point_step(), 0.3 * 0.5); // not needlessly fine
  EXPECT_GT(r, 0);
}

TEST(RobotPath, CarlikeSamplesFollowTheCurvesAndEndAtTheExactGoal) {
  const pose a{{0, 0}, 0}, b{{4, 3}, 1.2}, c{{1, 6}, 3.0};
  const auto c1 = kinematics::shortest(a, b, 1.5), c2 = kinematics::shortest(b, c, 1.5);
  const auto p = robot_path::from_curves({c1, c2}, c, rect(1, 0.6), 0.25);
  EXPECT_EQ(p.sample(p.size() - 1).position, c.position);
  EXPECT_EQ(p.sample(p.size() - 1).theta, c.theta);
  EXPECT_NEAR(p.length(), c1.length() + c2.length(), 1e-9);
  // The motion between samples is the curves': the pose at t sweeps c1 then c2.
  const index_t n1 = static_cast<index_t>(
      std::ceil(c1.length() * (1 + geometry::reach(rect(1, 0.6)) / 1.5) / 0.25));
  for (int q = 0; q <= 20; ++q) {
    const double u = q / 20.0;
    const auto expect = c1.at(u * c1.length());
    const auto got = p.at(u * static_cast<double>(n1));
    EXPECT_NEAR((got.position - expect.position).norm(), 0, 1e-9) << u;
  }
}

// The memory guard counts a path's samples before they are made: the count is the
// number made, on random holonomic and car-like paths (fixed seed), spacings from coarse
// to fine, and a path that stays where it is.
TEST(RobotPath, CountedSamplesAreTheSamplesMade) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> at(0.0, 20.0), angle(-std::numbers::pi, std::numbers::pi),
      side(0.3, 3.0);
  for (int trial = 0; trial < 60; ++trial) {
    const auto robot = rect(side(rng), side(rng));
    const double spacing = std::pow(10.0, std::uniform_real_distribution<double>(-2, 1)(rng));
    std::vector<double> rows;
    const int k = 1 + trial % 6;
    for (int i = 0; i < k; ++i) {
      rows.push_back(at(rng));
      rows.push_back(at(rng));
      rows.push_back(angle(rng));
    }
    if (trial % 10 == 0) rows.insert(rows.end(), rows.end() - 3, rows.end()); // stays put
    SCOPED_TRACE(trial);
    EXPECT_EQ(robot_path::count_rows(rows, robot, spacing),
              static_cast<double>(robot_path::from_rows(rows, robot, spacing).size()));
    std::vector<kinematics::curve> curves;
    for (std::size_t i = 0; i + 1 < rows.size() / 3; ++i)
      curves.push_back(kinematics::shortest({{rows[3 * i], rows[3 * i + 1]}, rows[3 * i + 2]},
                                            {{rows[3 * i + 3], rows[3 * i + 4]}, rows[3 * i + 5]},
                                            side(rng)));
    const pose goal{{rows[rows.size() - 3], rows[rows.size() - 2]}, rows.back()};
    EXPECT_EQ(robot_path::count_curves(curves, robot, spacing),
              static_cast<double>(robot_path::from_curves(curves, goal, robot, spacing).size()));
  }
  // Too fine to make: counted all the same, past what an index holds.
  const double rows[6] = {0, 0, 0, 100, 0, 0};
  EXPECT_GT(robot_path::count_rows(rows, rect(1, 1), 1e-300), 1e300);
}

TEST(PairTable, FreeCellsKeepTheRobotsApartOverTheirWholeBoxes) {
  std::mt19937_64 rng(7);
  for (const auto test : {collision_test::circles, collision_test::polygons}) {
    int free = 0, blocked = 0;
    for (int trial = 0; trial < 6; ++trial) {
      const auto paths = random_paths(2, 0.3, rng);
      const auto t = coordination::pair_table(paths[0], paths[1], test);
      const index_t na = paths[0].size(), nb = paths[1].size();
      for (index_t i = 0; i < na; ++i)
        for (index_t j = 0; j < nb; ++j) {
          if (t[static_cast<std::size_t>(i * nb + j)]) {
            ++blocked;
            continue;
          }
          ++free;
          // Anywhere within half a sample of (i, j): 5 x 5 points of the box.
          for (int u = -2; u <= 2; ++u)
            for (int v = -2; v <= 2; ++v) {
              const auto qa = pose_at(paths[0], std::clamp(i + u / 4.0, 0.0, na - 1.0), true);
              const auto qb = pose_at(paths[1], std::clamp(j + v / 4.0, 0.0, nb - 1.0), true);
              ASSERT_FALSE(geometry::intersects(placed(paths[0], qa), placed(paths[1], qb)))
                  << "cell (" << i << ", " << j << ") free but robots overlap at offsets " << u
                  << "/4, " << v << "/4";
            }
        }
    }
    EXPECT_GT(free, 100);
    EXPECT_GT(blocked, 0);
  }
}

TEST(PairTable, PolygonsBlockNoCellCirclesLeaveFreeAndFreeSomeTheyBlock) {
  // Long thin robots: their bounding circles are far larger than they are.
  const double ra[6] = {0, 0, 0, 10, 0, 0},
               rb[6] = {5, -3, std::numbers::pi / 2, 5, 3, std::numbers::pi / 2};
  const auto a = robot_path::from_rows(ra, rect(3, 0.4), 0.2);
  const auto b = robot_path::from_rows(rb, rect(3, 0.4), 0.2);
  const auto circles = coordination::pair_table(a, b, collision_test::circles);
  const auto polygons = coordination::pair_table(a, b, collision_test::polygons);
  std::size_t freed = 0;
  for (std::size_t c = 0; c < circles.size(); ++c) {
    EXPECT_FALSE(polygons[c] && !circles[c]) << c;
    freed += circles[c] && !polygons[c];
  }
  EXPECT_GT(freed, 50u);
}

TEST(Schedule, RandomScenariosOfTwoToFiveRobotsAreSoundOrFailAsTheDiagramSays) {
  std::mt19937_64 rng(2026);
  int found = 0, waited = 0, failed = 0;
  const struct {
    int k, trials;
    double spacing;
  } plans[] = {{2, 16, 0.25}, {3, 8, 0.4}, {4, 4, 0.7}, {5, 3, 1.0}};
  for (const auto& plan : plans)
    for (int trial = 0; trial < plan.trials; ++trial) {
      SCOPED_TRACE("k = " + std::to_string(plan.k) + ", trial " + std::to_string(trial));
      const auto paths = random_paths(plan.k, plan.spacing, rng);
      const auto test = trial % 2 ? collision_test::polygons : collision_test::circles;
      const auto d = coordination::build_diagram(paths, test);
      const auto act = field_of(d, stepper_mode::event);
      if (plan.k <= 3) {
        ASSERT_EQ(act, field_of(d, stepper_mode::sweep));
      }
      const auto s = coordination::schedule(d, act);
      const auto truth = search(d);
      if (s.status == outcome::found) {
        ASSERT_TRUE(truth.monotone);
        ASSERT_EQ(schedule_problem(paths, s, true), "");
        ++found;
        const int k = plan.k;
        bool someone_waits = false;
        for (index_t t = 1; t < s.length(); ++t)
          for (int a = 0; a < k; ++a) {
            const index_t now = s.steps[static_cast<std::size_t>(t * k + a)];
            someone_waits =
                someone_waits || (now == s.steps[static_cast<std::size_t>((t - 1) * k + a)] &&
                                  now != paths[static_cast<std::size_t>(a)].size() - 1);
          }
        waited += someone_waits;
      } else {
        ++failed;
        ASSERT_FALSE(truth.monotone) << s.why;
        ASSERT_EQ(s.status == outcome::blocked, !truth.connected) << s.why;
        ASSERT_EQ(s.status == outcome::must_back_up, truth.connected) << s.why;
        ASSERT_GE(s.robots.size(), 2u) << s.why;
      }
    }
  // The cases must exercise what they claim to: schedules found, some with a robot
  // waiting for another.
  EXPECT_GE(found, 20);
  EXPECT_GE(waited, 5);
  RecordProperty("failed", failed);
}

// A diagram made by hand from one pair table (1 = collision), for the failure modes.
coordination::diagram hand_made(const std::vector<std::string>& rows) {
  coordination::diagram d;
  const auto na = static_cast<index_t>(rows.size()), nb = static_cast<index_t>(rows[0].size());
  d.grid = shape({na, nb});
  d.order = 2;
  std::vector<std::uint8_t> t;
  for (const auto& r : rows)
    for (const char ch : r) t.push_back(ch == '#' ? 1 : 0);
  d.occupancy = t;
  d.pairs = {t};
  d.pair_robots = {{0, 1}};
  return d;
}

TEST(Schedule, AWallAcrossTheDiagramIsBlockedForGoodNamingBothRobots) {
  const auto d = hand_made({"....", "....", "####", "...."});
  const auto s = coordination::schedule(d, field_of(d, stepper_mode::event));
  EXPECT_EQ(s.status, outcome::blocked);
  EXPECT_EQ(s.robots, (std::vector<int>{0, 1}));
  EXPECT_NE(s.why.find("robot_1 and robot_2 block each other for good"), std::string::npos)
      << s.why;
  EXPECT_TRUE(s.steps.empty());
}

TEST(Schedule, ARouteThatNeedsAStepBackIsRefusedNotTaken) {
  // Robot 1 (rows) must reach row 10 to get past the first wall (robot 2 at columns 3
  // and 4), then go back to row 9 to get past the second: connected, but not by
  // advancing alone.
  std::vector<std::string> rows(10, "...##.......");
  rows.insert(rows.end(), 2, "......####..");
  const auto d = hand_made(rows);
  const auto truth = search(d);
  ASSERT_TRUE(truth.connected);
  ASSERT_FALSE(truth.monotone);
  const auto s = coordination::schedule(d, field_of(d, stepper_mode::event));
  EXPECT_EQ(s.status, outcome::must_back_up) << s.why;
  EXPECT_EQ(s.robots, (std::vector<int>{0, 1}));
  EXPECT_NE(s.why.find("move back"), std::string::npos) << s.why;
}

TEST(Schedule, AllowedToBackUpTheRouteThatNeedsAStepBackIsTaken) {
  std::vector<std::string> rows(10, "...##.......");
  rows.insert(rows.end(), 2, "......####..");
  auto d = hand_made(rows);
  d.axes = {coordination::axis_cells::fine(12), coordination::axis_cells::fine(12)};
  const auto act = field_of(d, stepper_mode::event);
  const auto s = coordination::schedule(d, act, true);
  ASSERT_EQ(s.status, outcome::found) << s.why;
  EXPECT_GT(s.backs, 0);
  // Every cell on the way is free, every step a neighbour of the field's order, the
  // activation one less each step (the field's gradient), from the start to the goal.
  const index_t T = s.length();
  ASSERT_GE(T, 2);
  EXPECT_EQ(s.steps[0], 0);
  EXPECT_EQ(s.steps[1], 0);
  EXPECT_EQ(s.steps[static_cast<std::size_t>(2 * T - 2)], 11);
  EXPECT_EQ(s.steps[static_cast<std::size_t>(2 * T - 1)], 11);
  index_t back_steps = 0;
  for (index_t t = 0; t < T; ++t) {
    const index_t i = s.steps[static_cast<std::size_t>(2 * t)],
                  j = s.steps[static_cast<std::size_t>(2 * t + 1)];
    ASSERT_EQ(d.occupancy[static_cast<std::size_t>(i * 12 + j)], 0) << t;
    if (t == 0) continue;
    const index_t di = i - s.steps[static_cast<std::size_t>(2 * t - 2)],
                  dj = j - s.steps[static_cast<std::size_t>(2 * t - 1)];
    ASSERT_TRUE(std::abs(di) <= 1 && std::abs(dj) <= 1 && (di || dj)) << t;
    back_steps += (di < 0) + (dj < 0);
    ASSERT_EQ(act[static_cast<std::size_t>(i * 12 + j)] + t, act[0]) << t;
  }
  EXPECT_EQ(back_steps, s.backs);
  // The same in samples (one cell a sample): unchanged.
  EXPECT_EQ(coordination::to_samples(d, s).steps, s.steps);
}

TEST(Schedule, RobotsOverlappingAtTheirStartsOrGoalsAreNamed) {
  auto d = hand_made({"#...", "....", "...."});
  auto s = coordination::schedule(d, field_of(d, stepper_mode::event));
  EXPECT_EQ(s.status, outcome::start_collides);
  EXPECT_NE(s.why.find("robot_1 and robot_2 collide at their starts"), std::string::npos);
  d = hand_made({"....", "....", "...#"});
  s = coordination::schedule(d, field_of(d, stepper_mode::event));
  EXPECT_EQ(s.status, outcome::goal_collides);
}

TEST(Schedule, TwoRobotsSwappingAlongOneLineBlockEachOtherForGood) {
  // A corridor swap: each robot's path runs through the other's start.
  const double ra[6] = {0, 0, 0, 8, 0, 0}, rb[6] = {8, 0, 0, 0, 0, 0};
  std::vector<robot_path> paths{robot_path::from_rows(ra, rect(1, 1), 0.25),
                                robot_path::from_rows(rb, rect(1, 1), 0.25)};
  for (const auto test : {collision_test::circles, collision_test::polygons}) {
    const auto d = coordination::build_diagram(paths, test);
    const auto s = coordination::schedule(d, field_of(d, stepper_mode::event));
    EXPECT_EQ(s.status, outcome::blocked);
    EXPECT_EQ(s.robots, (std::vector<int>{0, 1}));
  }
}

TEST(Schedule, AThirdRobotClearOfTheSwapStillNamesOnlyThePair) {
  const double ra[6] = {0, 0, 0, 8, 0, 0}, rb[6] = {8, 0, 0, 0, 0, 0}, rc[6] = {0, 10, 0, 8, 10, 0};
  std::vector<robot_path> paths{robot_path::from_rows(ra, rect(1, 1), 0.5),
                                robot_path::from_rows(rb, rect(1, 1), 0.5),
                                robot_path::from_rows(rc, rect(1, 1), 0.5)};
  const auto d = coordination::build_diagram(paths, collision_test::circles);
  const auto s = coordination::schedule(d, field_of(d, stepper_mode::event));
  EXPECT_EQ(s.status, outcome::blocked);
  EXPECT_EQ(s.robots, (std::vector<int>{0, 1})) << s.why;
}

TEST(Schedule, ARobotCrossingAnotherWaitsOrGoesFirstAndNeitherOverlaps) {
  // Two robots crossing at right angles through the same point at the same speed: going
  // together they would meet, so one must wait.
  const double ra[6] = {-5, 0, 0, 5, 0, 0},
               rb[6] = {0, -5, std::numbers::pi / 2, 0, 5, std::numbers::pi / 2};
  std::vector<robot_path> paths{robot_path::from_rows(ra, rect(1, 1), 0.25),
                                robot_path::from_rows(rb, rect(1, 1), 0.25)};
  const auto d = coordination::build_diagram(paths, collision_test::polygons);
  const auto s = coordination::schedule(d, field_of(d, stepper_mode::event));
  ASSERT_EQ(s.status, outcome::found) << s.why;
  EXPECT_EQ(schedule_problem(paths, s, true, nullptr, 16), "");
  // Going together would take 40 steps; the crossing costs some.
  EXPECT_GT(s.length() - 1, 40);
}

// The paths' coordination the way `wenn plan` runs it: the coupled groups, each group's
// space (axes `kind`, at most `budget` cells) as a field, its schedule in samples, and
// the groups side by side. Also returns the groups.
coordination::schedule_result coordinated(const std::vector<robot_path>& paths, collision_test test,
                                          coordination::axes_kind kind, double budget,
                                          std::vector<std::vector<int>>* groups_out = nullptr) {
  const auto groups = coordination::coupled_groups(paths);
  if (groups_out) *groups_out = groups;
  std::vector<coordination::schedule_result> schedules;
  for (const auto& g : groups) {
    if (g.size() == 1) {
      schedules.emplace_back();
      continue;
    }
    std::vector<robot_path> gp;
    for (const int r : g) gp.push_back(paths[static_cast<std::size_t>(r)]);
    auto d = coordination::build_diagram(coordination::plan_diagram(gp, test, kind, budget));
    d.names = g;
    auto s =
        coordination::to_samples(d, coordination::schedule(d, field_of(d, stepper_mode::event)));
    if (s.status != outcome::found) return s;
    schedules.push_back(std::move(s));
  }
  std::vector<index_t> sizes;
  for (const auto& p : paths) sizes.push_back(p.size());
  return coordination::side_by_side(groups, schedules, sizes);
}

TEST(Groups, RobotsOfDifferentGroupsNeverMeetAndTheMergedSchedulesAreSound) {
  std::mt19937_64 rng(25);
  int scenarios_with_groups = 0, found = 0;
  for (int trial = 0; trial < 12; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const int k = 3 + trial % 4;
    const double spacing = 0.5;
    // Random paths in a room 16 wide: some pairs far apart, some crossing.
    const auto paths = random_paths(k, spacing, rng, 16);
    std::vector<std::vector<int>> groups;
    const auto test = trial % 2 ? collision_test::polygons : collision_test::circles;
    const auto s = coordinated(paths, test, coordination::axes_kind::conflicts, 1e6, &groups);
    scenarios_with_groups += groups.size() > 1;
    // Independently: robots of different groups have no blocked pair of samples at all,
    // and every robot of a group of several meets someone of it.
    std::vector<int> group_of(static_cast<std::size_t>(k), -1);
    for (std::size_t g = 0; g < groups.size(); ++g)
      for (const int r : groups[g]) group_of[static_cast<std::size_t>(r)] = static_cast<int>(g);
    for (int a = 0; a < k; ++a) {
      ASSERT_GE(group_of[static_cast<std::size_t>(a)], 0);
      bool meets_own = false;
      for (int b = 0; b < k; ++b) {
        if (a == b) continue;
        const auto t =
            coordination::pair_table(paths[static_cast<std::size_t>(a)],
                                     paths[static_cast<std::size_t>(b)], collision_test::polygons);
        const bool meet = std::find(t.begin(), t.end(), 1) != t.end();
        if (group_of[static_cast<std::size_t>(a)] != group_of[static_cast<std::size_t>(b)]) {
          ASSERT_FALSE(meet) << a << " and " << b << " meet in different groups";
        }
        meets_own = meets_own || meet;
      }
      if (groups[static_cast<std::size_t>(group_of[static_cast<std::size_t>(a)])].size() > 1) {
        EXPECT_TRUE(meets_own) << a;
      }
    }
    if (s.status == outcome::found) {
      ++found;
      ASSERT_EQ(schedule_problem(paths, s, true, nullptr, 8), "");
    } else {
      ASSERT_GE(s.robots.size(), 2u) << s.why;
      for (const int r : s.robots) {
        const int g = group_of[static_cast<std::size_t>(r)];
        EXPECT_EQ(g, group_of[static_cast<std::size_t>(s.robots[0])]) << s.why;
        EXPECT_NE(s.why.find(coordination::robot_name(r)), std::string::npos) << s.why;
      }
    }
  }
  EXPECT_GE(scenarios_with_groups, 6);
  EXPECT_GE(found, 6);
}

TEST(Groups, TwoFarApartPairsAreTwoGroups) {
  // Two crossings 40 units apart, each of two unit squares meeting at its middle.
  const double a0[6] = {-5, 0, 0, 5, 0, 0},
               a1[6] = {0, -5, std::numbers::pi / 2, 0, 5, std::numbers::pi / 2},
               b0[6] = {35, 0, 0, 45, 0, 0},
               b1[6] = {40, -5, std::numbers::pi / 2, 40, 5, std::numbers::pi / 2};
  std::vector<robot_path> paths;
  for (const double* rows : {a0, b0, a1, b1})
    paths.push_back(robot_path::from_rows(std::span<const double>(rows, 6), rect(1, 1), 0.25));
  std::vector<std::vector<int>> groups;
  const auto s = coordinated(paths, collision_test::polygons, coordination::axes_kind::conflicts,
                             1e6, &groups);
  EXPECT_EQ(groups, (std::vector<std::vector<int>>{{0, 2}, {1, 3}}));
  ASSERT_EQ(s.status, outcome::found) << s.why;
  EXPECT_EQ(schedule_problem(paths, s, true, nullptr, 16), "");
  // Each pair crosses as the two-robot diagram alone would have it: one waits.
  EXPECT_GT(s.length() - 1, 40);
}

TEST(Axes, CellsCoverEachPathAndFreeStretchesAreOneCell) {
  const double ra[6] = {-10, 0, 0, 10, 0, 0},
               rb[6] = {0, -10, std::numbers::pi / 2, 0, 10, std::numbers::pi / 2};
  std::vector<robot_path> paths{robot_path::from_rows(ra, rect(1, 1), 0.25),
                                robot_path::from_rows(rb, rect(1, 1), 0.25)};
  const auto plan = coordination::plan_diagram(paths, collision_test::polygons,
                                               coordination::axes_kind::conflicts);
  const auto fine = coordination::pair_table(paths[0], paths[1], collision_test::polygons);
  for (int a = 0; a < 2; ++a) {
    const auto& ax = plan.axes[static_cast<std::size_t>(a)];
    ASSERT_EQ(ax.first.front(), 0);
    ASSERT_EQ(ax.first.back(), paths[static_cast<std::size_t>(a)].size());
    // A free stretch before and after the crossing, the crossing a cell a sample.
    EXPECT_EQ(ax.last_sample(0) > 0, true);
    EXPECT_EQ(ax.cells(), 2 + (ax.first[ax.first.size() - 2] - ax.first[1]));
  }
  // A pair of cells is blocked exactly when some pair of their samples is.
  const auto& xa = plan.axes[0];
  const auto& xb = plan.axes[1];
  const index_t nb = paths[1].size();
  for (index_t i = 0; i < xa.cells(); ++i)
    for (index_t j = 0; j < xb.cells(); ++j) {
      bool any = false;
      for (index_t p = xa.first[static_cast<std::size_t>(i)]; p <= xa.last_sample(i); ++p)
        for (index_t q = xb.first[static_cast<std::size_t>(j)]; q <= xb.last_sample(j); ++q)
          any = any || fine[static_cast<std::size_t>(p * nb + q)];
      ASSERT_EQ(plan.pairs[0][static_cast<std::size_t>(i * xb.cells() + j)], any) << i << " " << j;
    }
  // A budget makes the crossing's cells longer until it is met.
  const auto small = coordination::plan_diagram(paths, collision_test::polygons,
                                                coordination::axes_kind::conflicts, 100);
  EXPECT_LE(small.cells, 100);
  EXPECT_GT(small.chunk[0] * small.chunk[1], 1);
}

// Non-uniform axes against the fine diagram on random 2- and 3-robot scenarios. With no
// budget only free stretches are merged, which loses no schedule: each finds one exactly
// when the other does. With a tight budget the conflict stretches' cells grow and some
// schedules are lost, never gained (a coarse cell is blocked wherever a fine one in it is).
TEST(Axes, ConflictAxesFindASchedulePreciselyWhenTheFineDiagramDoes) {
  std::mt19937_64 rng(2525);
  struct tally {
    int both = 0, fine_only = 0, coarse_only = 0, neither = 0;
    double fine_steps = 0, coarse_steps = 0;
  };
  std::map<std::string, tally> tallies;
  for (int trial = 0; trial < 40; ++trial) {
    const int k = 2 + trial % 2;
    SCOPED_TRACE("trial " + std::to_string(trial));
    const auto paths = random_paths(k, k == 2 ? 0.25 : 0.4, rng);
    const auto test = trial % 4 < 2 ? collision_test::polygons : collision_test::circles;
    const auto fine = coordinated(paths, test, coordination::axes_kind::fine, 0);
    for (const double budget : {0.0, 400.0, 100.0}) {
      const auto s = coordinated(paths, test, coordination::axes_kind::conflicts, budget);
      if (s.status == outcome::found) {
        ASSERT_EQ(schedule_problem(paths, s, true, nullptr, 8), "");
      }
      auto& t = tallies[std::to_string(k) + " robots, budget " + std::to_string(int(budget))];
      const bool f = fine.status == outcome::found, c = s.status == outcome::found;
      (f && c ? t.both : f ? t.fine_only : c ? t.coarse_only : t.neither)++;
      if (f && c) {
        t.fine_steps += static_cast<double>(fine.length() - 1);
        t.coarse_steps += static_cast<double>(s.length() - 1);
      }
      if (budget == 0) {
        EXPECT_EQ(f, c);
      }
      EXPECT_FALSE(c && !f) << "a coarser diagram found what the fine one did not";
    }
  }
  for (const auto& [what, t] : tallies) {
    std::printf("[ axes     ] %s: both %d, fine only %d, conflicts only %d, neither %d; "
                "mean makespan where both: fine %.1f, conflicts %.1f\n",
                what.c_str(), t.both, t.fine_only, t.coarse_only, t.neither,
                t.both ? t.fine_steps / t.both : 0.0, t.both ? t.coarse_steps / t.both : 0.0);
    RecordProperty(what + " fine only", t.fine_only);
  }
}

// Random scenarios whose only schedules move a robot back: allowed to back up, each gets
// a schedule, checked with exact polygons at and between steps (a step back is the same
// motion as one forward, reversed), on the fine axes and on the conflict axes.
TEST(Schedule, RandomScenariosThatMustBackUpAreScheduledSoundlyWhenAllowed) {
  std::mt19937_64 rng(4625);
  int backed = 0;
  for (int trial = 0; trial < 3000 && backed < 6; ++trial) {
    const int k = 2 + trial % 2;
    const auto paths = random_paths(k, k == 2 ? 0.25 : 0.4, rng);
    const auto test = trial % 4 < 2 ? collision_test::polygons : collision_test::circles;
    const auto fine = coordination::build_diagram(paths, test);
    const auto act = field_of(fine, stepper_mode::event);
    if (coordination::schedule(fine, act).status != outcome::must_back_up) continue;
    SCOPED_TRACE("trial " + std::to_string(trial));
    ++backed;
    const auto s = coordination::schedule(fine, act, true);
    ASSERT_EQ(s.status, outcome::found) << s.why;
    EXPECT_GT(s.backs, 0);
    ASSERT_EQ(schedule_problem(paths, s, true, nullptr, 8, true), "");
    auto d = coordination::build_diagram(
        coordination::plan_diagram(paths, test, coordination::axes_kind::conflicts));
    const auto sc = coordination::to_samples(
        d, coordination::schedule(d, field_of(d, stepper_mode::event), true));
    ASSERT_EQ(sc.status, outcome::found) << sc.why;
    ASSERT_EQ(schedule_problem(paths, sc, true, nullptr, 8, true), "");
  }
  EXPECT_GE(backed, 3);
}

} // namespace
} // namespace wenn
