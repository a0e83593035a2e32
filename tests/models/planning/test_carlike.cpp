// The car-like converter (section 4.6.2) on random scenarios and hand-made ones: along
// every path found the curvature never exceeds 1/R, samples move along their heading
// (no sideways motion, no turning on the spot), the robot touches no obstacle at any
// sample or between samples (exact polygon tests, never the cells), and the path runs
// from the exact start to the exact goal; shortcutting never lengthens it and a seed
// repeats it. The certifier blocks what it must. A pocket needing a turn tighter than
// R has a holonomic path and no car-like one.
#include "wenn/planning/carlike.hpp"
#include "wenn/sapf/setup.hpp"
#include "wenn/scenario/scenario.hpp"

#include "../soundness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

using namespace wenn;

namespace {

constexpr double pi = std::numbers::pi;

kinematics::pose pose_of(const scenario::pose& p) {
  return {Eigen::Vector2d(p.x, p.y), p.theta_degrees * pi / 180.0};
}

// The holonomic path of robot 0 (empty when there is none).
std::vector<double> holonomic_rows(const planning::cspace& cs) {
  if (!cs.start_free || !cs.goal_free) return {};
  sapf::sapf_field f(cs.field_shape, cs.neighbourhood);
  sapf::map_cspace(f, cs.occupancy, cs.goal.cell);
  const execution_context ctx(1);
  run(f, ctx, run_options{});
  const auto cells =
      planning::descend(cs.field_shape, f.activation(), cs.start.cell, cs.neighbourhood);
  return planning::to_world(cs, cells);
}

struct converted {
  planning::cspace cs;
  std::vector<double> holonomic;
  planning::carlike_path car;
  planning::carlike_options opt;
};

// Robot r's holonomic path made car-like.
converted convert_robot(const scenario::scenario& sc, std::size_t r, int iterations,
                        std::uint64_t seed, bool chain_search = true) {
  converted c{planning::build_cspace(scenario::load(sc), r), {}, {}, {}};
  c.holonomic = holonomic_rows(c.cs);
  c.opt.radius = sc.settings.turning_radius;
  c.opt.step = planning::default_step(c.cs, c.opt.radius);
  c.opt.clearance = planning::default_clearance(c.cs.robot);
  c.opt.shortcut_iterations = iterations;
  c.opt.seed = seed;
  c.opt.chain_search = chain_search;
  if (!chain_search) { // the thesis's converter alone
    c.opt.refine_rounds = 0;
    c.opt.polish = false;
  }
  c.opt.reverse_cost = sc.settings.reverse_cost;
  c.opt.reversal_cost = sc.settings.reversal_cost;
  if (!c.holonomic.empty())
    c.car =
        planning::to_carlike(c.cs, c.holonomic, pose_of(sc.starts[r]), pose_of(sc.goals[r]), c.opt);
  return c;
}

converted convert(const scenario::scenario& sc, int iterations, std::uint64_t seed,
                  bool chain_search = true) {
  return convert_robot(sc, 0, iterations, seed, chain_search);
}

// How far the robot at q is from the nearest obstacle (Boost.Geometry's distance) or the
// border (its vertices' distances to the sides): independent of the certifier's own.
double distance_to_nearest(const planning::cspace& cs, const kinematics::pose& q) {
  const auto placed = geometry::place(cs.robot, q.position.x(), q.position.y(), q.theta);
  const auto& ws = cs.workspace;
  double d = std::numeric_limits<double>::infinity();
  for (const auto& v : placed)
    d = std::min({d, v.x() - ws.xmin, ws.xmax - v.x(), v.y() - ws.ymin, ws.ymax - v.y()});
  double xmin = d, xmax = -d, ymin = d, ymax = -d;
  for (const auto& v : placed) {
    xmin = std::min(xmin, v.x()), xmax = std::max(xmax, v.x());
    ymin = std::min(ymin, v.y()), ymax = std::max(ymax, v.y());
  }
  for (const auto& o : ws.obstacles) {
    // An obstacle whose bounding box is no nearer than d is no nearer either.
    double oxmin = o[0].x(), oxmax = oxmin, oymin = o[0].y(), oymax = oymin;
    for (const auto& v : o) {
      oxmin = std::min(oxmin, v.x()), oxmax = std::max(oxmax, v.x());
      oymin = std::min(oymin, v.y()), oymax = std::max(oymax, v.y());
    }
    const double dx = std::max({0.0, oxmin - xmax, xmin - oxmax});
    const double dy = std::max({0.0, oymin - ymax, ymin - oymax});
    if (std::hypot(dx, dy) >= d) continue;
    d = std::min(d, geometry::distance(placed, o));
  }
  return d;
}

// What must hold along a car-like path, from its sampled rows (K x 4) and its curves,
// checked without the cells.
void check_car(const converted& c, const scenario::scenario& sc, std::size_t r = 0) {
  const auto& car = c.car;
  ASSERT_TRUE(car.found) << car.why;
  const double R = c.opt.radius;
  const auto rows = planning::sample_rows(car, c.opt.step);
  ASSERT_EQ(rows.size() % 4, 0u);
  const std::size_t K = rows.size() / 4;
  ASSERT_GE(K, 2u);
  // Exact start and goal.
  const auto s = pose_of(sc.starts[r]), g = pose_of(sc.goals[r]);
  EXPECT_EQ(rows[0], s.position.x());
  EXPECT_EQ(rows[1], s.position.y());
  EXPECT_NEAR(std::remainder(rows[2] - s.theta, 2 * pi), 0, 1e-12);
  EXPECT_EQ(rows[4 * K - 4], g.position.x());
  EXPECT_EQ(rows[4 * K - 3], g.position.y());
  EXPECT_NEAR(std::remainder(rows[4 * K - 2] - g.theta, 2 * pi), 0, 1e-9);

  const geometry::exact_collision_checker exact(c.cs.workspace, c.cs.robot);
  for (std::size_t k = 0; k < K; ++k) {
    const double* a = &rows[4 * k];
    EXPECT_FALSE(exact.in_collision(a[0], a[1], a[2])) << "sample " << k;
    EXPECT_TRUE(a[3] == 1 || a[3] == -1);
    if (k + 1 == K) break;
    const double* b = a + 4;
    const Eigen::Vector2d d(b[0] - a[0], b[1] - a[1]);
    const double turn = std::remainder(b[2] - a[2], 2 * pi);
    const double chord = d.norm();
    EXPECT_LE(chord, 0.5 * c.cs.grid.cell + 1e-12) << "samples " << k << " too far apart";
    // On an arc of radius r the chord is 2 r sin(turn / 2): curvature <= 1 / R; a turn
    // with no chord would be a turn on the spot.
    EXPECT_LE(2 * std::sin(std::abs(turn) / 2), chord / R * (1 + 1e-9) + 1e-12)
        << "sample " << k << ": curvature above 1/R";
    if (chord < 1e-12) continue;
    // The chord of an arc or a line runs at the mean heading, in the direction of travel.
    const double mid = a[2] + turn / 2;
    const Eigen::Vector2d h(std::cos(mid), std::sin(mid));
    EXPECT_LE(std::abs(h.x() * d.y() - h.y() * d.x()), 1e-9 * std::max(1.0, chord))
        << "sample " << k << ": sideways motion";
    EXPECT_GT(a[3] * h.dot(d), 0) << "sample " << k << ": against its direction of travel";
  }
  // Between samples: the curves themselves, exactly, at ten points per step; certified
  // on the exact polygons, also at least half the clearance from every obstacle
  // (Boost.Geometry's distance) and the border, at one point per step.
  const bool by_polygons = c.opt.certify == planning::carlike_options::certification::exact;
  for (const auto& piece : car.pieces) {
    const int n = static_cast<int>(std::ceil(piece.length() / (c.opt.step / 10))) + 1;
    for (int i = 0; i <= n; ++i) {
      const auto q = piece.at(piece.length() * i / n);
      EXPECT_FALSE(exact.in_collision(q.position.x(), q.position.y(), q.theta))
          << piece.word() << " at " << piece.length() * i / n;
      if (by_polygons && i % 10 == 0) {
        EXPECT_GE(distance_to_nearest(c.cs, q), 0.5 * c.opt.clearance - 1e-9)
            << piece.word() << " at " << piece.length() * i / n;
      }
    }
  }
  // Pieces join up.
  for (std::size_t i = 1; i < car.pieces.size(); ++i) {
    const auto& e = car.pieces[i - 1].at(car.pieces[i - 1].length());
    const auto& f = car.pieces[i].start();
    EXPECT_LT((e.position - f.position).norm(), 1e-9);
    EXPECT_NEAR(std::remainder(e.theta - f.theta, 2 * pi), 0, 1e-9);
  }
  EXPECT_LE(car.length(), car.length_before_shortcut + 1e-9);
}

std::string random_scenario(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::ostringstream s;
  s.precision(17);
  s << "Workspace:\n0 20\n0 16\nObstacles:\n";
  const int n = 1 + static_cast<int>(u(rng) * 3);
  s << n << "\n";
  for (int i = 0; i < n; ++i) {
    const double cx = 4 + 12 * u(rng), cy = 4 + 8 * u(rng), rx = 0.5 + 2 * u(rng),
                 ry = 0.5 + 2 * u(rng);
    s << "Rectangle\n"
      << cx - rx << " " << cy - ry << "\n"
      << cx + rx << " " << cy - ry << "\n"
      << cx + rx << " " << cy + ry << "\n"
      << cx - rx << " " << cy + ry << "\n";
  }
  const double hl = 0.3 + 0.4 * u(rng), hw = 0.2 + 0.2 * u(rng);
  s << "Robot:\n1\nRectangle\n"
    << hl << " " << -hw << "\n"
    << hl << " " << hw << "\n"
    << -hl << " " << hw << "\n"
    << -hl << " " << -hw << "\n";
  s << "Start:\n" << 1.5 + 3 * u(rng) << " " << 1.5 + 13 * u(rng) << " " << 360 * u(rng) << "\n";
  s << "Goal:\n" << 15.5 + 3 * u(rng) << " " << 1.5 + 13 * u(rng) << " " << 360 * u(rng) << "\n";
  s << "Settings:\nresolution 0.5\norientations 18\nprotective_layer 0\nkinematics carlike\n"
    << "turning_radius " << 0.5 + u(rng) << "\n";
  return s.str();
}

TEST(carlike, random_scenarios_give_drivable_free_paths) {
  std::mt19937_64 rng(20261216);
  int found = 0, chained = 0, shortened = 0, polished = 0;
  for (int t = 0; t < 16; ++t) {
    const auto text = random_scenario(rng);
    SCOPED_TRACE(text);
    const auto sc = scenario::parse(text, "random.ws");
    const auto c = convert(sc, 100, 7);
    if (c.holonomic.empty() || !c.car.found) continue;
    ++found;
    check_car(c, sc);
    shortened += c.car.length() < c.car.length_before_shortcut - 1e-9;
    // The polish never makes the path longer than the same conversion without it.
    auto rough = c.opt;
    rough.polish = false;
    const auto unpolished =
        planning::to_carlike(c.cs, c.holonomic, pose_of(sc.starts[0]), pose_of(sc.goals[0]), rough);
    ASSERT_TRUE(unpolished.found);
    EXPECT_LE(c.car.length(), unpolished.length() + 1e-9);
    polished += c.car.length() < unpolished.length() - 1e-9;
    // The same seed, the same path.
    const auto again = convert(sc, 100, 7);
    EXPECT_EQ(planning::sample_rows(again.car, c.opt.step),
              planning::sample_rows(c.car, c.opt.step));
    // Without the chain search and the shortcuts, the thesis's splitting alone: found
    // exactly where the splitting found a path (length_of_splitting 0: it did not, and
    // the chain found one where the thesis's converter has none).
    const auto thesis = convert(sc, 0, 7, false);
    EXPECT_EQ(thesis.car.found, c.car.length_of_splitting > 0);
    if (!thesis.car.found) continue;
    EXPECT_EQ(thesis.car.length(), c.car.length_of_splitting);
    EXPECT_EQ(thesis.car.length_before_shortcut, thesis.car.length_of_splitting);
    EXPECT_EQ(thesis.car.shortcuts, 0);
    // The chain is never longer than the splitting it starts from.
    EXPECT_LE(c.car.length_before_shortcut, c.car.length_of_splitting + 1e-9);
    chained += c.car.length_before_shortcut < c.car.length_of_splitting - 1e-9;
    // The chain search on its own, no shortcuts: no longer than the chain.
    const auto none = convert(sc, 0, 7);
    EXPECT_EQ(none.car.shortcuts, 0);
    EXPECT_EQ(none.car.length_before_shortcut, c.car.length_before_shortcut);
    EXPECT_LE(none.car.length(), none.car.length_before_shortcut + 1e-9);
  }
  // Most of these open scenarios must convert, or the checks above tested nothing; the
  // chain must beat the splitting somewhere, the rest shorten the chain somewhere, and
  // the polish shorten what comes before it somewhere.
  EXPECT_GE(found, 8);
  EXPECT_GE(chained, 1);
  EXPECT_GE(shortened, 1);
  EXPECT_GE(polished, 1);
}

// One robot in an empty 10 x 10 room: the whole path is one curve.
std::string room(double sx, double sy, double st, double gx, double gy, double gt,
                 const std::string& extra = "") {
  std::ostringstream s;
  s << "Workspace:\n0 10\n0 10\nObstacles:\n0\nRobot:\n1\nRectangle\n"
    << ".6 -.3\n.6 .3\n-.3 .3\n-.3 -.3\nStart:\n"
    << sx << " " << sy << " " << st << "\nGoal:\n"
    << gx << " " << gy << " " << gt
    << "\nSettings:\nresolution 0.5\norientations 18\nkinematics carlike\n"
    << extra;
  return s.str();
}

TEST(carlike, an_open_room_takes_the_shortest_curve_from_the_exact_start) {
  const auto sc = scenario::parse(room(2.1, 2.3, 10, 7.9, 6.7, 95), "room.ws");
  const auto c = convert(sc, 50, 1);
  check_car(c, sc);
  ASSERT_EQ(c.car.pieces.size(), 1u);
  const auto best = kinematics::shortest(pose_of(sc.starts[0]), pose_of(sc.goals[0]), 1.0);
  EXPECT_NEAR(c.car.length(), best.length(), 1e-12);
  EXPECT_EQ(c.car.words(), best.word());
}

TEST(carlike, the_certifier_needs_every_cell_its_box_meets) {
  const auto sc = scenario::parse(room(5, 5, 0, 6, 6, 0), "room.ws");
  auto cs = planning::build_cspace(scenario::load(sc), 0);
  const auto& g = cs.grid;
  const double ds = 0.1;
  // Cell (10, 10, 0) is centred at (5.25, 5.25, 0); block it.
  const auto cell = [&](index_t i, index_t j, index_t k) {
    return static_cast<std::size_t>((i * g.ny + j) * g.ntheta + k);
  };
  std::fill(cs.occupancy.begin(), cs.occupancy.end(), 0);
  cs.occupancy[cell(10, 10, 0)] = 1;
  const planning::cell_certifier cert(cs, cs.occupancy, 1.0, ds);
  auto q = [](double x, double y, double t) { return kinematics::pose{{x, y}, t}; };
  EXPECT_FALSE(cert.certified(q(5.25, 5.25, 0)));
  // Boxes of half side 0.05: one that stops short of the blocked cell's box and one
  // that reaches into it, in x and in y.
  EXPECT_TRUE(cert.certified(q(4.94, 5.25, 0)));
  EXPECT_FALSE(cert.certified(q(4.96, 5.25, 0)));
  EXPECT_TRUE(cert.certified(q(5.25, 5.56, 0)));
  EXPECT_FALSE(cert.certified(q(5.25, 5.54, 0)));
  // Theta: layer 0 covers [-10, 10] degrees; a heading box of +-0.05 rad (2.9 degrees)
  // reaches it from 12 degrees but not from 13, and wraps from 359.
  const double deg = pi / 180;
  EXPECT_FALSE(cert.certified(q(5.25, 5.25, 12 * deg)));
  EXPECT_TRUE(cert.certified(q(5.25, 5.25, 13 * deg)));
  EXPECT_FALSE(cert.certified(q(5.25, 5.25, 2 * pi - 1 * deg)));
  EXPECT_FALSE(cert.certified(q(5.25, 5.25, -1 * deg)));
  // Off the grid (half a box past the last cell's box) is not certified.
  EXPECT_TRUE(cert.certified(q(0.06, 0.06, 1)));
  EXPECT_FALSE(cert.certified(q(0.04, 3, 1)));
  EXPECT_FALSE(cert.certified(q(3, 9.97, 1)));
  // A straight curve over the blocked cell is refused, one beside it accepted.
  EXPECT_FALSE(cert.certified(kinematics::shortest(q(3, 5.3, 0), q(7, 5.3, 0), 1)));
  EXPECT_TRUE(cert.certified(kinematics::shortest(q(3, 4.6, 0), q(7, 4.6, 0), 1)));
}

// The certifier computes a curve's samples only as it tests them, coarse to fine: its
// verdict is that of testing every sample of kinematics::sample, on random curves
// (fixed seed) through a random field of blocked cells, blocked and free ones alike.
TEST(carlike, a_curve_is_certified_exactly_when_every_sample_is) {
  const auto sc = scenario::parse(room(5, 5, 0, 6, 6, 0), "room.ws");
  auto cs = planning::build_cspace(scenario::load(sc), 0);
  std::mt19937_64 rng(4711);
  std::bernoulli_distribution blocked(0.002);
  for (auto& o : cs.occupancy) o = blocked(rng) ? 1 : 0;
  std::uniform_real_distribution<double> at(0.5, 9.5), angle(-pi, pi), radius(0.3, 2.0);
  int free = 0, refused = 0;
  for (int t = 0; t < 400; ++t) {
    const double R = radius(rng), ds = 0.02 + 0.1 * (t % 5);
    const planning::cell_certifier cert(cs, cs.occupancy, R, ds);
    const kinematics::pose a{{at(rng), at(rng)}, angle(rng)}, b{{at(rng), at(rng)}, angle(rng)};
    for (const auto& c : kinematics::candidates(a, b, R)) {
      bool every = true;
      for (const auto& s : kinematics::sample(c, ds)) every = every && cert.certified(s.q);
      EXPECT_EQ(cert.certified(c), every) << c.word() << " R " << R << " ds " << ds;
      (every ? free : refused) += 1;
    }
  }
  EXPECT_GT(free, 100);
  EXPECT_GT(refused, 100);
}

// Driving forwards: in cases 5-8 robots 2 and 3 drive their whole way in reverse by the
// plain length; with reverse driving and reversals given a cost they drive forwards
// for all but a few units, their paths still sound, and no dearer than the plain
// length's paths under the same costs. Cases 5 (no obstacle) and 8 (three), robots 2 and
// 3 (robot 1 drives forwards either way).
TEST(carlike, a_reverse_cost_makes_the_cars_of_cases_5_to_8_drive_forwards) {
  for (int n : {5, 8}) {
    const auto file = std::string(WENN_SOURCE_DIR) + "/scenarios/case" + std::to_string(n) + ".ws";
    const auto plain = scenario::read(file);
    const auto costly = scenario::parse(plain.text + "reverse_cost 3\nreversal_cost 5\n", file);
    for (std::size_t r = 1; r < plain.robots.size(); ++r) {
      SCOPED_TRACE(file + " robot " + std::to_string(r + 1));
      auto by_length = convert_robot(plain, r, 200, 1);
      auto forwards = convert_robot(costly, r, 200, 1);
      ASSERT_TRUE(by_length.car.found && forwards.car.found);
      check_car(forwards, costly, r);
      EXPECT_LE(forwards.car.reverse_length(), 0.05 * forwards.car.length());
      EXPECT_LE(forwards.car.cost(3, 5), by_length.car.cost(3, 5) + 1e-9);
      EXPECT_GT(by_length.car.reverse_length(), 0.5 * by_length.car.length());
    }
  }
}

// A corridor turning at a right angle, two robots wide (or, narrow, 1.6 and 1.5 units
// for the 0.8 x 0.4 robot, and no protective layer): the robot can turn there on the
// spot, a car of turning radius 20 can only by many reversals.
std::string pocket(const std::string& radius = "20", bool narrow = false) {
  if (narrow)
    return "Workspace:\n0 10\n0 10\nObstacles:\n2\n"
           "Rectangle\n0 1.6\n8 1.6\n8 10\n0 10\n"
           "Rectangle\n9.5 0\n10 0\n10 10\n9.5 10\n"
           "Robot:\n1\nRectangle\n.4 -.2\n.4 .2\n-.4 .2\n-.4 -.2\n"
           "Start:\n1.5 0.8 0\nGoal:\n8.75 8.5 90\n"
           "Settings:\nresolution 0.25\norientations 18\nprotective_layer 0\n"
           "kinematics carlike\nturning_radius " +
           radius + "\n";
  return "Workspace:\n0 10\n0 10\nObstacles:\n2\n"
         "Rectangle\n0 2.5\n7.5 2.5\n7.5 10\n0 10\n"
         "Rectangle\n9.5 0\n10 0\n10 10\n9.5 10\n"
         "Robot:\n1\nRectangle\n.4 -.2\n.4 .2\n-.4 .2\n-.4 -.2\n"
         "Start:\n1.5 1.25 0\nGoal:\n8.5 8.5 90\n"
         "Settings:\nresolution 0.25\norientations 18\nprotective_layer 1\n"
         "kinematics carlike\nturning_radius " +
         radius + "\n";
}

// The narrow pocket's corner a car of radius 20 cannot turn (the converter finds no
// chain of certified curves through the holonomic path's configurations there).
TEST(carlike, a_turn_tighter_than_the_radius_has_no_car_path) {
  const auto sc = scenario::parse(pocket("20", true), "pocket.ws");
  const auto c = convert(sc, 10, 1);
  ASSERT_FALSE(c.holonomic.empty()) << "the holonomic robot must get through";
  EXPECT_FALSE(c.car.found);
  EXPECT_TRUE(c.car.pieces.empty());
  EXPECT_NE(c.car.why.find("no Reeds-Shepp curve"), std::string::npos) << c.car.why;
  // A car that turns tightly enough gets through; so does one of radius 3, cutting the
  // corner, and one of radius 8, with reversals: a chain that skips the holonomic turns
  // on the spot (the thesis's converter alone, bound to the holonomic steps, finds
  // neither).
  for (const char* r : {"0.3", "3", "8"}) {
    SCOPED_TRACE(r);
    const auto other = scenario::parse(pocket(r, true), "pocket.ws");
    const auto car = convert(other, 10, 1);
    check_car(car, other);
    if (std::string(r) != "0.3") {
      EXPECT_FALSE(convert(other, 10, 1, false).car.found);
    }
  }
}

// In the wide pocket the radius-20 car turns by many reversals on the exact polygons;
// on the cells, whose boxes leave less room, it finds no path, nor with the protective
// layer counted as obstacle.
TEST(carlike, the_exact_polygons_leave_room_the_cells_do_not) {
  const auto sc = scenario::parse(pocket(), "pocket.ws");
  const auto c = convert(sc, 10, 1);
  check_car(c, sc);
  EXPECT_GE(c.car.reversals(), 4);
  auto cells = c.opt;
  cells.certify = planning::carlike_options::certification::cells;
  const auto on_cells =
      planning::to_carlike(c.cs, c.holonomic, pose_of(sc.starts[0]), pose_of(sc.goals[0]), cells);
  EXPECT_FALSE(on_cells.found);
  EXPECT_NE(on_cells.why.find("no Reeds-Shepp curve"), std::string::npos) << on_cells.why;
  cells.certify_protective_layer = true;
  EXPECT_FALSE(
      planning::to_carlike(c.cs, c.holonomic, pose_of(sc.starts[0]), pose_of(sc.goals[0]), cells)
          .found);
}

TEST(carlike, an_exact_start_or_goal_the_cells_do_not_certify_is_refused) {
  // The start (2, 2) lies on the corner of four cells; block one of them at every
  // orientation: the start's own snapped cell may be free, its box is not.
  const auto sc = scenario::parse(room(2, 2, 0, 7, 7, 0), "room.ws");
  auto cs = planning::build_cspace(scenario::load(sc), 0);
  const auto& g = cs.grid;
  for (index_t k = 0; k < g.ntheta; ++k)
    cs.box_occupancy[static_cast<std::size_t>((4 * g.ny + 3) * g.ntheta + k)] = 1;
  planning::carlike_options opt;
  opt.certify = planning::carlike_options::certification::cells;
  const std::vector<double> rows = {2, 2, 0, 7, 7, 0};
  const auto car = planning::to_carlike(cs, rows, pose_of(sc.starts[0]), pose_of(sc.goals[0]), opt);
  EXPECT_FALSE(car.found);
  EXPECT_NE(car.why.find("exact start pose"), std::string::npos) << car.why;
  const auto back =
      planning::to_carlike(cs, rows, pose_of(sc.goals[0]), pose_of(sc.starts[0]), opt);
  EXPECT_FALSE(back.found);
  EXPECT_NE(back.why.find("exact goal pose"), std::string::npos) << back.why;
  // Unblocked, the same query converts.
  const auto cs_free = planning::build_cspace(scenario::load(sc), 0);
  EXPECT_TRUE(
      planning::to_carlike(cs_free, rows, pose_of(sc.starts[0]), pose_of(sc.goals[0]), opt).found);
}

// On the exact polygons: a start or goal pose closer to the border than the clearance is
// refused, one just farther converts.
TEST(carlike, an_exact_start_or_goal_within_the_clearance_is_refused) {
  // The robot's back edge is 0.3 behind its reference point: at x = 0.305 it is 0.005
  // from the border, at 0.315 0.015 (clearance 0.01).
  planning::carlike_options opt;
  opt.clearance = 0.01;
  for (const double x : {0.305, 0.315}) {
    const auto sc = scenario::parse(room(x, 5, 0, 7, 7, 0), "room.ws");
    const auto cs = planning::build_cspace(scenario::load(sc), 0);
    const std::vector<double> rows = {x, 5, 0, 7, 7, 0};
    const auto car =
        planning::to_carlike(cs, rows, pose_of(sc.starts[0]), pose_of(sc.goals[0]), opt);
    const auto back =
        planning::to_carlike(cs, rows, pose_of(sc.goals[0]), pose_of(sc.starts[0]), opt);
    EXPECT_EQ(car.found, x > 0.31) << car.why;
    EXPECT_EQ(back.found, x > 0.31) << back.why;
    if (x > 0.31) continue;
    EXPECT_NE(car.why.find("exact start pose"), std::string::npos) << car.why;
    EXPECT_NE(car.why.find("within 0.01 of an obstacle or the border"), std::string::npos)
        << car.why;
    EXPECT_NE(back.why.find("exact goal pose"), std::string::npos) << back.why;
  }
}

// The exact certifier on random curves (fixed seed) among random obstacles: a curve it
// certifies keeps at least half the clearance from every obstacle and the border at
// every point of a fine sampling (Boost.Geometry's distance, not the certifier's), and a
// curve that keeps 1.5 clearances everywhere (by the same sampling, less what the robot
// can move between its points) is certified.
TEST(carlike, an_exact_certified_curve_keeps_half_the_clearance_everywhere) {
  std::mt19937_64 rng(4712);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int certified = 0, refused = 0, roomy = 0;
  for (int scene = 0; scene < 6; ++scene) {
    std::ostringstream s;
    s.precision(17);
    s << "Workspace:\n0 10\n0 10\nObstacles:\n4\n";
    for (int i = 0; i < 4; ++i) {
      const double cx = 1 + 8 * u(rng), cy = 1 + 8 * u(rng), r = 0.3 + 0.7 * u(rng);
      // A triangle and three quadrilaterals, some non-convex (an arrow head).
      if (i == 0)
        s << "Polygon 3\n"
          << cx - r << " " << cy - r << "\n"
          << cx + r << " " << cy << "\n"
          << cx << " " << cy + r << "\n";
      else
        s << "Polygon 4\n"
          << cx - r << " " << cy - r << "\n"
          << cx + r << " " << cy - r << "\n"
          << cx + (i == 3 ? -0.5 : 1.0) * r * 0.8 << " " << cy << "\n"
          << cx << " " << cy + r << "\n";
    }
    s << "Robot:\n1\nRectangle\n.6 -.3\n.6 .3\n-.3 .3\n-.3 -.3\nStart:\n1 1 0\nGoal:\n9 9 "
         "0\nSettings:\nresolution 0.5\norientations 18\nkinematics carlike\n";
    const auto sc = scenario::parse(s.str(), "random.ws");
    const auto cs = planning::build_cspace(scenario::load(sc), 0);
    const geometry::exact_collision_checker exact(cs.workspace, cs.robot);
    for (int t = 0; t < 40; ++t) {
      const double R = 0.4 + 1.6 * u(rng), clearance = 0.005 + 0.1 * u(rng);
      const planning::exact_certifier cert(exact, R, clearance);
      const kinematics::pose a{{1 + 8 * u(rng), 1 + 8 * u(rng)}, 2 * pi * u(rng)};
      const kinematics::pose b{{a.position.x() + 4 * u(rng) - 2, a.position.y() + 4 * u(rng) - 2},
                               2 * pi * u(rng)};
      const double k = 1 + geometry::reach(cs.robot) / R;
      for (const auto& c : kinematics::candidates(a, b, R)) {
        if (c.length() > 12) continue;
        const double h = 0.005;
        const int n = static_cast<int>(std::ceil(c.length() / h)) + 1;
        double least = std::numeric_limits<double>::infinity();
        for (int i = 0; i <= n; ++i)
          least = std::min(least, distance_to_nearest(cs, c.at(c.length() * i / n)));
        if (cert.certified(c)) {
          ++certified;
          EXPECT_GE(least, 0.5 * clearance - 1e-9) << c.word() << " R " << R;
        } else {
          ++refused;
        }
        // Between the fine points the robot moves at most k h / 2.
        if (least - k * h / 2 >= 1.5 * clearance) {
          ++roomy;
          EXPECT_TRUE(cert.certified(c)) << c.word() << " R " << R << " least " << least;
        }
      }
    }
  }
  EXPECT_GT(certified, 150);
  EXPECT_GT(refused, 150);
  EXPECT_GT(roomy, 100);
}

} // namespace
