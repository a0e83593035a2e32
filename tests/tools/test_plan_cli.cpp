// `wenn plan` end to end on the thesis cases 1-3: the run file holds the scenario, the
// field and a path that is free when tested exactly against the polygons, goes
// neighbour to neighbour down the activations to the goal's cell, and tells the case's
// story; sweep and event agree; `wenn verify` passes; no path exits 3 with the field
// written; bad scenarios exit 2 with one line and no file.
#include "wenn/kinematics/reeds_shepp.hpp"
#include "wenn/planning/holonomic.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/scenario/scenario.hpp"
#include "wenn/tools/paths.hpp"

#include "../models/soundness.hpp"
#include "cli_harness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

using namespace wenn;
namespace fs = std::filesystem;

namespace {

class plan_cli : public wenn::testing::cli_test {
protected:
  fs::path case_file(int k) const {
    return fs::path(WENN_SOURCE_DIR) / "scenarios" / ("case" + std::to_string(k) + ".ws");
  }
};

struct path_rows {
  std::vector<double> rows; // K x 3
  std::size_t size() const { return rows.size() / 3; }
  double x(std::size_t k) const { return rows[3 * k]; }
  double y(std::size_t k) const { return rows[3 * k + 1]; }
  double theta(std::size_t k) const { return rows[3 * k + 2]; }
};

// The stored path against an independent check: exact polygon tests at every row and
// between rows (the motion the file's `motion` attribute names), grid steps, strictly
// falling activations, the goal cell at the end.
path_rows check_plan_file(const fs::path& run, const fs::path& scenario_path) {
  const run_file_reader rd(run);
  const auto sc = scenario::read(scenario_path);
  EXPECT_EQ(rd.scenario().value(), sc.text);
  const field_data d = rd.read_field("robot_1");
  const auto cs = planning::build_cspace(scenario::load(sc), 0);
  EXPECT_EQ(d.occupancy, cs.occupancy);
  EXPECT_EQ(d.meta.goal, cs.goal.coords);
  EXPECT_EQ(d.meta.start.value(), cs.start.coords);
  path_rows p{wenn::tools::read_path(rd, "robot_1", "holonomic").value()};
  EXPECT_GE(p.size(), 2u);
  const geometry::exact_collision_checker exact(cs.workspace, cs.robot);
  const auto& g = cs.grid;
  std::vector<index_t> prev;
  std::int32_t prev_x = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_FALSE(exact.in_collision(p.x(k), p.y(k), p.theta(k))) << "row " << k;
    // Back to grid coordinates, from the file's own cell_size / first_centre.
    std::vector<index_t> c = {
        std::llround((p.x(k) - d.meta.first_centre[0]) / d.meta.cell_size[0]),
        std::llround((p.y(k) - d.meta.first_centre[1]) / d.meta.cell_size[1])};
    if (cs.three_d()) {
      const double steps = (p.theta(k) - d.meta.first_centre[2]) / d.meta.cell_size[2];
      c.push_back(((std::llround(steps) % g.ntheta) + g.ntheta) % g.ntheta);
    } else {
      EXPECT_NEAR(p.theta(k), d.meta.fixed_theta.value(), 1e-12);
    }
    const std::int32_t xk = d.activation[static_cast<std::size_t>(cs.field_shape.linear(c))];
    EXPECT_GT(xk, 0);
    if (k > 0) {
      EXPECT_LT(xk, prev_x) << "row " << k;
      int changed = 0;
      for (std::size_t a = 0; a < c.size(); ++a) {
        index_t diff = std::abs(c[a] - prev[a]);
        if (a == 2) diff = std::min(diff, g.ntheta - diff);
        EXPECT_LE(diff, 1) << "row " << k << " axis " << a;
        changed += diff != 0;
      }
      EXPECT_TRUE(changed >= 1 && changed <= 2) << "row " << k;
    }
    prev = c;
    prev_x = xk;
  }
  EXPECT_EQ(prev, d.meta.goal);
  EXPECT_EQ(prev_x, 1);
  const auto motion = wenn::testing::path_motion_collides(cs.workspace, cs.robot, p.rows, 24);
  EXPECT_EQ(motion.count, 0) << motion.first;
  return p;
}

double degrees(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

} // namespace

TEST_F(plan_cli, thesis_cases_plan_verify_and_agree_across_steppers) {
  for (int k = 1; k <= 3; ++k) {
    SCOPED_TRACE("case " + std::to_string(k));
    std::vector<double> rows[2];
    int m = 0;
    for (const std::string mode : {"sweep", "event"}) {
      const fs::path run = dir / ("case" + std::to_string(k) + "_" + mode + ".h5");
      const auto r =
          wenn("plan " + case_file(k).string() + " --mode " + mode + " --out " + run.string());
      ASSERT_EQ(r.code, 0) << r.out << r.err;
      EXPECT_NE(r.out.find("path   "), std::string::npos) << r.out;
      rows[m++] = check_plan_file(run, case_file(k)).rows;
      const auto v = wenn("verify " + run.string());
      EXPECT_EQ(v.code, 0) << v.out << v.err;
    }
    EXPECT_EQ(rows[0], rows[1]);
  }
}

// The stories of sections 5.1.1-5.1.3, as far as a path can show them.
TEST_F(plan_cli, thesis_cases_tell_their_stories) {
  std::vector<path_rows> paths;
  for (int k = 1; k <= 3; ++k) {
    const fs::path run = dir / ("case" + std::to_string(k) + ".h5");
    ASSERT_EQ(wenn("plan " + case_file(k).string() + " --out " + run.string()).code, 0);
    paths.push_back(check_plan_file(run, case_file(k)));
  }
  // Case 1: the point robot passes left of obstacle 3 (x < 7 while y < 11), goes up
  // the channel between obstacles 1 and 2 (10.45 < x < 14.05) and rounds the top-left
  // corner of obstacle 2 (14.05, 20): it is above y = 20 before it is right of x = 14.05.
  const auto& p1 = paths[0];
  bool in_channel = false, above_first = true;
  for (std::size_t k = 0; k < p1.size(); ++k) {
    if (p1.y(k) < 11) {
      EXPECT_LT(p1.x(k), 7) << k;
    }
    if (p1.x(k) > 10.45 && p1.x(k) < 14.05 && p1.y(k) > 16 && p1.y(k) < 20) in_channel = true;
    if (p1.x(k) > 14.05 && p1.y(k) < 20) above_first = false;
  }
  EXPECT_TRUE(in_channel);
  EXPECT_TRUE(above_first);
  // Case 2: the rectangle keeps 20 degrees, and at that orientation the channel is too
  // narrow: it goes round obstacle 2 on the right instead (x > 23.5 somewhere).
  const auto& p2 = paths[1];
  bool right_of_2 = false;
  for (std::size_t k = 0; k < p2.size(); ++k) {
    EXPECT_NEAR(degrees(p2.theta(k)), 20, 1e-9);
    if (p2.x(k) > 10.45 && p2.x(k) < 14.05) {
      EXPECT_FALSE(p2.y(k) > 16 && p2.y(k) < 20) << k;
    }
    right_of_2 = right_of_2 || p2.x(k) > 23.5;
  }
  EXPECT_TRUE(right_of_2);
  // Case 3: the rectangle turns anticlockwise to pass between obstacles 1 and 2 (near
  // 90 degrees in the channel), then clockwise back to 20 degrees at the goal.
  const auto& p3 = paths[2];
  double max_theta = 0;
  std::size_t at_max = 0;
  bool through_channel = false;
  for (std::size_t k = 0; k < p3.size(); ++k) {
    const double t = degrees(p3.theta(k));
    if (t > max_theta) max_theta = t, at_max = k;
    if (p3.x(k) > 10.45 && p3.x(k) < 14.05 && p3.y(k) > 16 && p3.y(k) < 20) {
      through_channel = true;
      EXPECT_GE(t, 60) << "row " << k << " in the channel at " << t << " degrees";
    }
  }
  EXPECT_TRUE(through_channel);
  EXPECT_GE(max_theta, 80);
  EXPECT_GT(at_max, 0u);
  EXPECT_LT(at_max, p3.size() - 1);
  EXPECT_NEAR(degrees(p3.theta(0)), 20, 1e-9);
  EXPECT_NEAR(degrees(p3.theta(p3.size() - 1)), 20, 1e-9);
  EXPECT_LT(path_rows(p3).size(), p2.size()); // turning is the shorter way
}

TEST_F(plan_cli, no_path_exits_3_and_keeps_the_field) {
  // A wall across the workspace: the goal's side is cut off.
  write("in_cut.ws", "Workspace:\n0 10\n0 10\nObstacles:\n1\nRectangle\n4 0\n6 0\n6 10\n4 "
                     "10\nRobot:\n1\nRectangle\n"
                     ".2 -.1\n.2 .1\n-.2 .1\n-.2 -.1\nStart:\n1 1 0\nGoal:\n8 8 0\n");
  const auto r =
      wenn("plan " + (dir / "in_cut.ws").string() + " --out " + (dir / "cut.h5").string());
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("never reached the start"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const run_file_reader rd(dir / "cut.h5");
  EXPECT_EQ(rd.field_names(), std::vector<std::string>{"robot_1"});
  EXPECT_FALSE(wenn::tools::read_path(rd, "robot_1", "holonomic").has_value());
  // The start inside an obstacle: said as such.
  write("in_hit.ws", "Workspace:\n0 10\n0 10\nObstacles:\n1\nRectangle\n4 0\n6 0\n6 10\n4 "
                     "10\nRobot:\n1\nRectangle\n"
                     ".2 -.1\n.2 .1\n-.2 .1\n-.2 -.1\nStart:\n5 5 0\nGoal:\n9 9 0\n");
  const auto h =
      wenn("plan " + (dir / "in_hit.ws").string() + " --out " + (dir / "hit.h5").string());
  EXPECT_EQ(h.code, 3);
  EXPECT_NE(h.out.find("start is in collision"), std::string::npos) << h.out;
  EXPECT_TRUE(fs::exists(dir / "hit.h5"));
}

// Walls thinner than a cell (0.4 on a 0.5 grid, between the centres at 9.75 and 10.25):
// closed, there is no path; with a gap, the path goes through the gap.
TEST_F(plan_cli, a_wall_thinner_than_a_cell_closes_the_workspace) {
  const std::string head = "Workspace:\n0 20\n0 10\nObstacles:\n";
  const std::string tail = "Robot:\n1\nRectangle\n.01 -.01\n.01 .01\n-.01 .01\n-.01 -.01\n"
                           "Start:\n2 5 0\nGoal:\n18 5 0\n";
  for (const std::string layer : {"0", "1"}) {
    SCOPED_TRACE("protective_layer " + layer);
    write("in_wall.ws", head + "1\nRectangle\n9.8 0\n10.2 0\n10.2 10\n9.8 10\n" + tail +
                            "Settings:\nprotective_layer " + layer + "\n");
    const auto r =
        wenn("plan " + (dir / "in_wall.ws").string() + " --out " + (dir / "wall.h5").string());
    EXPECT_EQ(r.code, 3) << r.out << r.err;
    EXPECT_NE(r.out.find("never reached the start"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("that the centre test alone would have left free"), std::string::npos)
        << r.out;
    EXPECT_TRUE(fs::exists(dir / "wall.h5"));
    // The gap: y in [3.5, 6.5] open, the wall in two pieces. 3 wide, since each
    // protective layer takes a cell from either side.
    write("in_gap.ws", head + "2\nRectangle\n9.8 0\n10.2 0\n10.2 3.5\n9.8 3.5\n" +
                           "Rectangle\n9.8 6.5\n10.2 6.5\n10.2 10\n9.8 10\n" + tail +
                           "Settings:\nprotective_layer " + layer + "\n");
    const fs::path gap = dir / "gap.h5";
    const auto g = wenn("plan " + (dir / "in_gap.ws").string() + " --out " + gap.string());
    ASSERT_EQ(g.code, 0) << g.out << g.err;
    const auto p = check_plan_file(gap, dir / "in_gap.ws");
    bool crossed_in_gap = false;
    for (std::size_t k = 0; k < p.size(); ++k)
      if (p.x(k) > 9.5 && p.x(k) < 10.5) {
        EXPECT_GT(p.y(k), 3.5) << k;
        EXPECT_LT(p.y(k), 6.5) << k;
        crossed_in_gap = true;
      }
    EXPECT_TRUE(crossed_in_gap);
    // The file names the motion the guarantee covers, readable by h5dump.
    const fs::path attr = dir / "motion.txt";
    const std::string dump =
        "h5dump -a /paths/robot_1/holonomic/motion " + gap.string() + " > " + attr.string();
    EXPECT_EQ(std::system(dump.c_str()), 0);
    EXPECT_NE(wenn::testing::slurp(attr).find("theta the shorter way round"), std::string::npos);
  }
}

TEST_F(plan_cli, bad_scenarios_get_one_line_exit_2_and_no_file) {
  write("in_bad.ws", "Workspace:\n0 10\n0 10\nObstacles:\n1\nTriangle\n1 1\n2 2\nRobot:\n1\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"plan " + (dir / "in_missing.ws").string() + " --out " + (dir / "o.h5").string(),
       "in_missing.ws"},
      {"plan " + (dir / "in_bad.ws").string() + " --out " + (dir / "o.h5").string(),
       "in_bad.ws:9: expected vertex 3"},
      {"plan " + case_file(1).string() + " --mode quick --out " + (dir / "o.h5").string(), "mode"},
      {"plan " + case_file(1).string(), "out"},
  };
  for (const auto& [args, expect] : cases) {
    SCOPED_TRACE(args);
    const auto r = wenn(args);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "o.h5"));
  }
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().extension() == ".tmp", false) << e.path();
}

// Inputs a new user tried that once crashed, ran for hours or were silently ignored.
TEST_F(plan_cli, bad_inputs_found_by_trying_get_clear_errors) {
  const std::string box_robot = "Robot:\n1\nRectangle\n.2 -.1\n.2 .1\n-.2 .1\n-.2 -.1\n";
  const std::string ws = "Workspace:\n0 10\n0 10\nObstacles:\n0\n";
  struct bad {
    std::string name, text, expect;
  };
  const std::vector<bad> cases = {
      {"theta overflowing to NaN",
       ws + box_robot + "Start:\n0 0 1e308\nGoal:\n8 8 0\nSettings:\norientations 18\n",
       "in_case.ws:14: expected the start pose of robot 1 of 1 as 'x y theta_degrees' with every "
       "number within +-1e9"},
      {"misspelt key", ws + box_robot + "Start:\n1 1 0\nGoal:\n8 8 0\nSettings:\norientation 18\n",
       "in_case.ws:18: expected a known setting"},
      {"fixed orientation, goal turned", ws + box_robot + "Start:\n1 1 0\nGoal:\n8 8 45\n",
       "in_case.ws:16: expected robot 1's goal theta to equal its start theta"},
      {"robot that fits nowhere",
       ws + "Robot:\n1\nRectangle\n12 -1\n12 1\n-12 1\n-12 -1\nStart:\n5 5 0\nGoal:\n6 6 0\n",
       "in_case.ws:8: expected robot 1 to fit inside the workspace"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    write("in_case.ws", c.text);
    const auto r =
        wenn("plan " + (dir / "in_case.ws").string() + " --out " + (dir / "o.h5").string());
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "o.h5"));
  }
  // The largest polygons a scenario may hold, a 10000-vertex comb robot among a
  // 10000-vertex comb obstacle: decomposed (2501 pieces each) and refused before
  // rasterising, naming the robot's type line.
  {
    auto comb = [](double x0, double x1, double y0, double ytop, double ygap) {
      const int teeth = 2500;
      const double w = (x1 - x0) / (2 * teeth);
      std::ostringstream s;
      s << std::fixed << std::setprecision(6) << "Polygon 10000\n"
        << x0 << " " << y0 << "\n"
        << x1 << " " << y0 << "\n";
      double x = x1;
      for (int t = 0; t < teeth; ++t) {
        s << x << " " << ytop << "\n" << x - w << " " << ytop << "\n";
        if (t + 1 < teeth) s << x - w << " " << ygap << "\n" << x - 2 * w << " " << ygap << "\n";
        x -= 2 * w;
      }
      return s.str();
    };
    write("in_combs.ws", "Workspace:\n0 11\n0 20\nObstacles:\n1\n" + comb(1, 9, 1, 1.1, 1.02) +
                             "Robot:\n1\n" + comb(-0.4, 0.4, -0.005, 0.005, -0.003) +
                             "Start:\n1.4 15 0\nGoal:\n2.4 15 0\nSettings:\nresolution "
                             "0.5\norientations 18\n");
    const auto r =
        wenn("plan " + (dir / "in_combs.ws").string() + " --out " + (dir / "c.h5").string());
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("in_combs.ws:10009: expected at most 2e+06 C-obstacles to draw"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("got 2501 x 2501 x 18 x 4"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "c.h5"));
  }
  // A protective layer far beyond the grid ends as soon as a pass blocks nothing more:
  // here everything is blocked after a few passes, so there is no path (exit 3).
  write("in_layers.ws",
        ws + box_robot + "Start:\n1 1 0\nGoal:\n8 8 0\nSettings:\nprotective_layer 100000\n");
  const auto r =
      wenn("plan " + (dir / "in_layers.ws").string() + " --out " + (dir / "l.h5").string());
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("start is in collision"), std::string::npos) << r.out;
}

// --figures starts the viewer with an argument vector: a folder name with a quote and a
// command substitution is only a name.
TEST_F(plan_cli, figures_go_to_any_folder_name_and_run_nothing_else) {
  const fs::path figures = dir / "a'b $(touch x)";
  // The harness runs through a shell: quote for it, so that wenn gets the name as is.
  std::string quoted = "'";
  for (const char ch : figures.string())
    quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  quoted += "'";
  const auto r = wenn("plan " + case_file(1).string() + " --out " + (dir / "r.h5").string() +
                      " --figures " + quoted);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(figures / "path.png"));
  EXPECT_FALSE(fs::exists(fs::path("x")));
  EXPECT_FALSE(fs::exists(dir / "x"));
}

// --- car-like robots (section 4.6.2) ---------------------------------------------------

namespace {

// A car-like path from the run file (K x 4) against what a car can drive, checked
// without the cells: curvature at most 1/R, motion along the heading, no collision at
// the rows and on the arcs and lines between them (exact polygon tests), the exact
// start and goal at the ends, rows at most half a cell apart. Returns the rows.
std::vector<double> check_car_file(const fs::path& run, const fs::path& scenario_path) {
  const run_file_reader rd(run);
  const auto sc = scenario::read(scenario_path);
  const auto cs = planning::build_cspace(scenario::load(sc), 0);
  const double R = sc.settings.turning_radius, pi = std::numbers::pi;
  const auto rows = wenn::tools::read_path(rd, "robot_1", "carlike").value();
  EXPECT_EQ(rows.size() % 4, 0u);
  const std::size_t K = rows.size() / 4;
  EXPECT_GE(K, 2u);
  if (K < 2) return rows;
  const auto& s = sc.starts[0];
  const auto& g = sc.goals[0];
  EXPECT_EQ(rows[0], s.x);
  EXPECT_EQ(rows[1], s.y);
  EXPECT_NEAR(std::remainder(rows[2] - s.theta_degrees * pi / 180, 2 * pi), 0, 1e-12);
  EXPECT_EQ(rows[4 * K - 4], g.x);
  EXPECT_EQ(rows[4 * K - 3], g.y);
  EXPECT_NEAR(std::remainder(rows[4 * K - 2] - g.theta_degrees * pi / 180, 2 * pi), 0, 1e-9);
  const geometry::exact_collision_checker exact(cs.workspace, cs.robot);
  for (std::size_t k = 0; k < K; ++k) {
    const double* a = &rows[4 * k];
    EXPECT_FALSE(exact.in_collision(a[0], a[1], a[2])) << "row " << k;
    EXPECT_TRUE(a[3] == 1 || a[3] == -1) << "row " << k;
    if (k + 1 == K) break;
    const double* b = a + 4;
    const double dx = b[0] - a[0], dy = b[1] - a[1], chord = std::hypot(dx, dy);
    const double turn = std::remainder(b[2] - a[2], 2 * pi);
    EXPECT_LE(chord, 0.5 * sc.settings.resolution + 1e-12) << "rows " << k;
    // An arc of radius R has chord 2 R sin(turn / 2); a sharper turn, or one with no
    // chord (on the spot), is more than the car can do.
    EXPECT_LE(2 * std::sin(std::abs(turn) / 2), chord / R * (1 + 1e-9) + 1e-12) << "row " << k;
    EXPECT_GT(chord, 0) << "row " << k << ": a repeated row";
    if (chord <= 0) continue;
    // The chord of an arc or a line runs at the mean heading: no sideways motion.
    const double mid = a[2] + turn / 2;
    EXPECT_LE(std::abs(std::cos(mid) * dy - std::sin(mid) * dx), 1e-9) << "row " << k;
    EXPECT_GT(a[3] * (std::cos(mid) * dx + std::sin(mid) * dy), 0) << "row " << k;
    // Between the rows: the arc (or line) itself at four inner points.
    const kinematics::pose qa{Eigen::Vector2d(a[0], a[1]), a[2]};
    const bool arc = std::abs(turn) > 1e-12;
    const double len = arc ? R * std::abs(turn) : chord;
    const auto steer = !arc              ? kinematics::steer::straight
                       : turn * a[3] > 0 ? kinematics::steer::left
                                         : kinematics::steer::right;
    const auto end = kinematics::advance(qa, steer, a[3] * len, R);
    EXPECT_LT((end.position - Eigen::Vector2d(b[0], b[1])).norm(), 1e-6) << "row " << k;
    for (int i = 1; i <= 4; ++i) {
      const auto q = kinematics::advance(qa, steer, a[3] * len * i / 5.0, R);
      EXPECT_FALSE(exact.in_collision(q.position.x(), q.position.y(), q.theta))
          << "between rows " << k << " and " << k + 1;
    }
  }
  return rows;
}

} // namespace

TEST_F(plan_cli, case4_drives_the_car_from_start_to_goal) {
  const fs::path run = dir / "case4.h5";
  const auto r = wenn("plan " + case_file(4).string() + " --out " + run.string());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  for (const char* part : {"before shortcutting", "reversals", "pieces", "words"})
    EXPECT_NE(r.out.find(part), std::string::npos) << part << "\n" << r.out;
  // Lengths before and after shortcutting, as printed: never longer after.
  const auto at = r.out.find("world units before shortcutting");
  ASSERT_NE(at, std::string::npos);
  const double before = std::stod(r.out.substr(r.out.rfind(' ', at - 2) + 1));
  const auto after_at = r.out.find(" world units, ", at + 10);
  const double after = std::stod(r.out.substr(r.out.rfind(' ', after_at - 1) + 1));
  EXPECT_LE(after, before);
  EXPECT_GT(after, 0);
  check_plan_file(run, case_file(4)); // the holonomic path under it, as for cases 1-3
  const auto rows = check_car_file(run, case_file(4));
  // Section 5.2.2: left of obstacle 3 while below its top (x < 7 while y < 11), through
  // the channel between obstacles 1 and 2, and a right turn at the end.
  bool in_channel = false;
  for (std::size_t k = 0; k < rows.size() / 4; ++k) {
    const double x = rows[4 * k], y = rows[4 * k + 1];
    if (y < 11) {
      EXPECT_LT(x, 7) << k;
    }
    in_channel = in_channel || (x > 10.45 && x < 14.05 && y > 16 && y < 20);
  }
  EXPECT_TRUE(in_channel);
  // The same seed, the same path.
  const fs::path again = dir / "case4_again.h5";
  ASSERT_EQ(wenn("plan " + case_file(4).string() + " --mode event --out " + again.string()).code,
            0);
  EXPECT_EQ(wenn::tools::read_path(run_file_reader(again), "robot_1", "carlike").value(), rows);
  const auto v = wenn("verify " + run.string());
  EXPECT_EQ(v.code, 0) << v.out << v.err;
}

TEST_F(plan_cli, a_car_that_cannot_turn_in_the_pocket_exits_3) {
  // A corridor 1.6 and 1.5 units wide turning at a right angle: the 0.8 x 0.4 robot
  // turns there on the spot, a car of turning radius 20 cannot (one of radius 3 cuts the
  // corner, one of 8 turns there with reversals: test_carlike).
  const std::string pocket = "Workspace:\n0 10\n0 10\nObstacles:\n2\n"
                             "Rectangle\n0 1.6\n8 1.6\n8 10\n0 10\n"
                             "Rectangle\n9.5 0\n10 0\n10 10\n9.5 10\n"
                             "Robot:\n1\nRectangle\n.4 -.2\n.4 .2\n-.4 .2\n-.4 -.2\n"
                             "Start:\n1.5 0.8 0\nGoal:\n8.75 8.5 90\n"
                             "Settings:\nresolution 0.25\norientations 18\nprotective_layer 0\n"
                             "kinematics carlike\nturning_radius 20\n";
  write("in_pocket.ws", pocket);
  const auto r =
      wenn("plan " + (dir / "in_pocket.ws").string() + " --out " + (dir / "pocket.h5").string());
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("car    none (turning radius 20): no Reeds-Shepp curve"), std::string::npos)
      << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const run_file_reader rd(dir / "pocket.h5");
  EXPECT_TRUE(wenn::tools::read_path(rd, "robot_1", "holonomic").has_value());
  EXPECT_FALSE(wenn::tools::read_path(rd, "robot_1", "carlike").has_value());
  // The same pocket with a car that turns tightly enough.
  std::string tight = pocket;
  tight.replace(tight.find("turning_radius 20"), 17, "turning_radius 0.3");
  write("in_tight.ws", tight);
  const auto t =
      wenn("plan " + (dir / "in_tight.ws").string() + " --out " + (dir / "tight.h5").string());
  ASSERT_EQ(t.code, 0) << t.out << t.err;
  check_car_file(dir / "tight.h5", dir / "in_tight.ws");
}

TEST_F(plan_cli, a_car_with_a_fixed_orientation_is_bad_input) {
  std::string text = wenn::testing::slurp(case_file(4));
  text.replace(text.find("orientations 18"), 15, "orientations 1");
  write("in_fixed_car.ws", text);
  const auto r =
      wenn("plan " + (dir / "in_fixed_car.ws").string() + " --out " + (dir / "o.h5").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("in_fixed_car.ws:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("a car must turn"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o.h5"));
}

// The planner's phases are logged at info: silent by default, on stderr with -v, the
// summary on stdout unchanged.
TEST_F(plan_cli, minus_v_logs_the_planner_phases) {
  const std::string args = "plan " + case_file(1).string() + " --out " + (dir / "r.h5").string();
  const auto quiet = wenn(args);
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  const auto verbose = wenn(args + " -v");
  ASSERT_EQ(verbose.code, 0) << verbose.err;
  for (const char* phase : {"plan: robot_1: building the C-space", "simulating the field",
                            "plan: robot_1: field done", "descending"})
    EXPECT_NE(verbose.err.find(phase), std::string::npos) << phase << "\n" << verbose.err;
  // Only the timings differ between the two summaries.
  auto without_times = [](std::string s) {
    std::string out;
    std::istringstream in(s);
    for (std::string l; std::getline(in, l);)
      if (l.find(" s") == std::string::npos) out += l + "\n";
    return out;
  };
  EXPECT_EQ(without_times(verbose.out), without_times(quiet.out));
}
