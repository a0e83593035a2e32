// Reeds-Shepp curves (models/kinematics): every curve reaches its goal, by the closed
// form and by an independent numerical integration; known lengths; the shortest is the
// minimum of valid candidates; the symmetries the 48 words imply; sampling; and, as an
// independent reference, OMPL's ReedsSheppStateSpace.
#include "wenn/kinematics/reeds_shepp.hpp"

#include "wenn/engine/errors.hpp"

#include <gtest/gtest.h>

#ifdef WENN_HAVE_OMPL
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#endif

#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

using namespace wenn::kinematics;
using Eigen::Vector2d;

namespace {

constexpr double pi = std::numbers::pi;

pose make(double x, double y, double theta) {
  pose p;
  p.position = Vector2d(x, y);
  p.theta = theta;
  return p;
}

struct query {
  pose from, to;
  double radius;
};

// Random pairs with a fixed seed: a third generic, a third nearly equal configurations
// (differences from 1e-12 to 1e-2 R), a third with headings within 1e-12..1e-3 of +-pi;
// radii log-uniform in [0.05, 20], positions in [-10, 10].
std::vector<query> random_queries(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  auto uni = [&](double a, double b) { return a + (b - a) * unit(rng); };
  auto near_pi = [&] {
    const double side = unit(rng) < 0.5 ? -1 : 1;
    const double off = std::pow(10, uni(-12, -3)) * (unit(rng) < 0.5 ? -1 : 1);
    return side * pi + off;
  };
  std::vector<query> qs;
  for (int i = 0; i < n; ++i) {
    query q;
    q.radius = std::exp(uni(std::log(0.05), std::log(20)));
    q.from = make(uni(-10, 10), uni(-10, 10), uni(-pi, pi));
    switch (i % 3) {
    case 0:
      q.to = make(uni(-10, 10), uni(-10, 10), uni(-pi, pi));
      break;
    case 1: {
      const double d = std::pow(10, uni(-12, -2)) * q.radius;
      q.to = make(q.from.position.x() + d * uni(-1, 1), q.from.position.y() + d * uni(-1, 1),
                  q.from.theta + d / q.radius * uni(-1, 1));
      if (i % 9 == 1) q.to = q.from; // exactly equal
      break;
    }
    default:
      q.from.theta = near_pi();
      q.to = make(uni(-10, 10), uni(-10, 10), near_pi());
      if (i % 6 == 2) q.to.position = q.from.position + Vector2d(uni(-1, 1), uni(-1, 1)) * 1e-6;
    }
    qs.push_back(q);
  }
  return qs;
}

double heading_error(double a, double b) {
  return std::abs(wrap_angle(a - b));
}

double position_error(const pose& a, const pose& b) {
  return (a.position - b.position).norm();
}

// The end of a curve by classical RK4 on the car's equations x' = d cos(theta),
// y' = d sin(theta), theta' = d k / R (d the direction, k = +1, 0, -1), with at most
// `h` R per step: independent of the closed form under test.
pose integrate_numerically(const curve& c, double h) {
  double x = c.start().position.x(), y = c.start().position.y(), th = c.start().theta;
  for (const segment& sg : c.segments()) {
    const double k = sg.type == steer::left ? 1 : sg.type == steer::right ? -1 : 0;
    const int n = std::max(1, static_cast<int>(std::ceil(sg.length / (h * c.radius()))));
    const double ds = sg.length / n;
    const double d = sg.direction, w = d * k / c.radius();
    for (int i = 0; i < n; ++i) {
      // theta' does not depend on the state, so each stage's theta is exact.
      const double k1x = d * std::cos(th), k1y = d * std::sin(th);
      const double tm = th + w * ds / 2;
      const double k2x = d * std::cos(tm), k2y = d * std::sin(tm);
      const double te = th + w * ds;
      const double k4x = d * std::cos(te), k4y = d * std::sin(te);
      x += ds / 6 * (k1x + 4 * k2x + k4x);
      y += ds / 6 * (k1y + 4 * k2y + k4y);
      th = te;
    }
  }
  return make(x, y, th);
}

int reversals(const curve& c) {
  int n = 0;
  const auto s = c.segments();
  for (std::size_t i = 1; i < s.size(); ++i) n += s[i].direction != s[i - 1].direction;
  return n;
}

double sum_of_segments(const curve& c) {
  double l = 0;
  for (const segment& sg : c.segments()) l += sg.length;
  return l;
}

} // namespace

TEST(reeds_shepp, known_lengths) {
  const double r = 2.5;
  {
    const curve c = shortest(make(1, 2, 0), make(6, 2, 0), r);
    EXPECT_EQ(c.word(), "S+");
    EXPECT_NEAR(c.length(), 5, 1e-12);
  }
  {
    // Pure reversal, heading 30 degrees.
    const double th = pi / 6;
    const curve c = shortest(make(0, 0, th), make(-3 * std::cos(th), -3 * std::sin(th), th), r);
    EXPECT_EQ(c.word(), "S-");
    EXPECT_NEAR(c.length(), 3, 1e-12);
  }
  {
    // Half turn: L+ or L- of pi (both end at (0, 2R) facing back).
    const curve c = shortest(make(0, 0, 0), make(0, 2 * r, pi), r);
    EXPECT_NEAR(c.length(), pi * r, 1e-12);
    ASSERT_EQ(c.segments().size(), 1u);
    EXPECT_EQ(c.segments()[0].type, steer::left);
  }
  {
    const curve c = shortest(make(0, 0, 0), make(r, r, pi / 2), r);
    EXPECT_EQ(c.word(), "L+");
    EXPECT_NEAR(c.length(), pi / 2 * r, 1e-12);
  }
  {
    const curve c = shortest(make(0, 0, 0), make(r, -r, -pi / 2), r);
    EXPECT_EQ(c.word(), "R+");
    EXPECT_NEAR(c.length(), pi / 2 * r, 1e-12);
  }
  {
    // Quarter turn in reverse: backing to the left-rear.
    const curve c = shortest(make(0, 0, 0), make(-r, r, -pi / 2), r);
    EXPECT_EQ(c.word(), "L-");
    EXPECT_NEAR(c.length(), pi / 2 * r, 1e-12);
  }
  {
    // A quarter turn then 4 straight: L+ S+.
    const curve c = shortest(make(0, 0, 0), make(r, r + 4, pi / 2), r);
    EXPECT_EQ(c.word(), "L+ S+");
    EXPECT_NEAR(c.length(), pi / 2 * r + 4, 1e-12);
  }
  {
    const curve c = shortest(make(3, 4, 1), make(3, 4, 1), r);
    EXPECT_EQ(c.word(), "");
    EXPECT_EQ(c.length(), 0);
  }
}

TEST(reeds_shepp, shortest_reaches_the_goal_closed_form_and_numerically) {
  int i = 0;
  double worst_closed = 0, worst_numeric = 0;
  for (const query& q : random_queries(3000, 11)) {
    SCOPED_TRACE(i++);
    const curve c = shortest(q.from, q.to, q.radius);
    ASSERT_LE(c.segments().size(), 5u);
    EXPECT_LE(reversals(c), 2);
    EXPECT_NEAR(sum_of_segments(c), c.length(), 1e-12 * (1 + c.length()));
    const pose end = c.at(c.length());
    EXPECT_LT(position_error(end, q.to), 1e-9) << c.word();
    EXPECT_LT(heading_error(end.theta, q.to.theta), 1e-9) << c.word();
    EXPECT_EQ(c.at(0).position, q.from.position);
    const pose num = integrate_numerically(c, 0.01);
    EXPECT_LT(position_error(num, q.to), 1e-7 * q.radius) << c.word();
    EXPECT_LT(heading_error(num.theta, q.to.theta), 1e-9) << c.word();
    worst_closed = std::max(worst_closed, position_error(end, q.to));
    worst_numeric = std::max(worst_numeric, position_error(num, q.to) / q.radius);
  }
  std::printf("worst closed-form position error %.3g, numeric %.3g R\n", worst_closed,
              worst_numeric);
}

// Scale normalisation: tiny and huge radii, the configurations scaled with them. Near
// equal configurations are ill-conditioned (the length grows like a root of the
// offset), so a decimal scale, whose rounding moves the goal, is only applied to the
// generic pairs; powers of two scale every pair exactly.
TEST(reeds_shepp, tiny_and_huge_radii_scale_the_length) {
  const auto qs = random_queries(600, 12);
  for (const double scale : {0x1p-20, 0x1p-10, 0x1p10, 0x1p20, 1e-6, 1e-3, 1e3, 1e6}) {
    SCOPED_TRACE(scale);
    const bool exact = std::ilogb(scale) == std::log2(scale);
    for (std::size_t i = 0; i < qs.size(); i += exact ? 1 : 3) {
      SCOPED_TRACE(i);
      const query& q = qs[i];
      const curve c = shortest(q.from, q.to, q.radius);
      pose a = q.from, b = q.to;
      a.position *= scale;
      b.position *= scale;
      const curve s = shortest(a, b, q.radius * scale);
      EXPECT_NEAR(s.length(), scale * c.length(), 1e-9 * scale * (q.radius + c.length()));
      const pose end = s.at(s.length());
      EXPECT_LT(position_error(end, b), 1e-9 * scale * (1 + q.radius)) << s.word();
      EXPECT_LT(heading_error(end.theta, b.theta), 1e-9) << s.word();
    }
  }
}

TEST(reeds_shepp, shortest_is_never_longer_than_any_candidate_and_every_candidate_reaches) {
  int i = 0;
  std::size_t total = 0;
  for (const query& q : random_queries(2000, 13)) {
    SCOPED_TRACE(i++);
    const curve best = shortest(q.from, q.to, q.radius);
    const std::vector<curve> all = candidates(q.from, q.to, q.radius);
    ASSERT_FALSE(all.empty());
    total += all.size();
    double min_len = INFINITY;
    for (const curve& c : all) {
      EXPECT_GE(c.length(), best.length() - 1e-12 * (1 + best.length())) << c.word();
      min_len = std::min(min_len, c.length());
      ASSERT_LE(c.segments().size(), 5u);
      EXPECT_LE(reversals(c), 2) << c.word();
      const pose end = c.at(c.length());
      EXPECT_LT(position_error(end, q.to), 1e-9) << c.word();
      EXPECT_LT(heading_error(end.theta, q.to.theta), 1e-9) << c.word();
    }
    EXPECT_NEAR(best.length(), min_len, 1e-12 * (1 + min_len));
  }
  EXPECT_GT(total, 2000u * 5); // many words solve a generic query, not one or two
}

// shortest_below is shortest under a limit: the same curve (word and segments) when
// the limit is at or above its length, nothing when below, on random queries with
// limits on either side of the length and far from it.
TEST(reeds_shepp, shortest_below_is_shortest_under_the_limit) {
  int i = 0, given = 0, refused = 0, zero = 0;
  for (const query& q : random_queries(1000, 14)) {
    SCOPED_TRACE(i++);
    const curve best = shortest(q.from, q.to, q.radius);
    const double l = best.length();
    if (l == 0) { // the same pose twice: the empty curve, at most any limit >= 0
      EXPECT_TRUE(shortest_below(q.from, q.to, q.radius, 0).has_value());
      ++zero;
      continue;
    }
    for (const double f : {0.5, 0.999, 1.001, 2.0}) {
      const auto c = shortest_below(q.from, q.to, q.radius, f * l);
      if (f < 1) {
        EXPECT_FALSE(c.has_value()) << best.word() << " limit " << f * l;
        refused += !c;
        continue;
      }
      ASSERT_TRUE(c.has_value()) << best.word() << " limit " << f * l;
      ++given;
      EXPECT_EQ(c->word(), best.word());
      ASSERT_EQ(c->segments().size(), best.segments().size());
      for (std::size_t k = 0; k < best.segments().size(); ++k)
        EXPECT_EQ(c->segments()[k].length, best.segments()[k].length);
    }
    EXPECT_TRUE(shortest_below(q.from, q.to, q.radius, INFINITY).has_value());
    EXPECT_FALSE(shortest_below(q.from, q.to, q.radius, -1).has_value());
  }
  EXPECT_EQ(given, 2 * (1000 - zero));
  EXPECT_EQ(refused, 2 * (1000 - zero));
  EXPECT_LT(zero, 200); // random_queries repeats a pose now and then
}

// The formulas between them produce exactly the 48 words of Reeds and Shepp.
TEST(reeds_shepp, candidates_cover_the_48_words) {
  std::set<std::string> words;
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 20000; ++i) {
    // Goals within a few R, where the short words with cusps solve.
    const pose to = make(4 * u(rng), 4 * u(rng), pi * u(rng));
    for (const curve& c : candidates(make(0, 0, 0), to, 1))
      if (c.segments().size() >= 3) words.insert(c.word());
  }
  EXPECT_EQ(words.size(), 48u);
  for (const char* w : {"L+ S+ L+", "R- S- L-", "L+ R- L+", "L+ R- L-", "L- R- L+", "L+ R+ L- R-",
                        "L+ R- L- R+", "L+ R- S- L-", "L- S- R- L+", "L+ R- S- R-", "R- S- R- L+",
                        "L+ R- S- L- R+", "R- L+ S+ R+ L-"})
    EXPECT_EQ(words.count(w), 1u) << w;
}

TEST(reeds_shepp, symmetries) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(-1, 1);
  int i = 0;
  for (const query& q : random_queries(2000, 16)) {
    const int k = i++;
    SCOPED_TRACE(k);
    const double l = shortest(q.from, q.to, q.radius).length();
    const double tol = 1e-9 * (1 + l);
    // Reversibility: the path driven backwards in time.
    EXPECT_NEAR(shortest(q.to, q.from, q.radius).length(), l, tol);
    // Reflection about the x axis.
    const auto mirror = [](pose p) {
      p.position.y() = -p.position.y();
      p.theta = -p.theta;
      return p;
    };
    EXPECT_NEAR(shortest(mirror(q.from), mirror(q.to), q.radius).length(), l, tol);
    // Time-flip: in the start's frame, (x, y, phi) and (-x, y, -phi).
    const Eigen::Rotation2Dd to_start(-q.from.theta);
    const Vector2d g = to_start * (q.to.position - q.from.position);
    const double phi = q.to.theta - q.from.theta;
    EXPECT_NEAR(shortest(make(0, 0, 0), make(-g.x(), g.y(), -phi), q.radius).length(), l, tol);
    // A rigid motion of both.
    const Eigen::Isometry2d m =
        Eigen::Translation2d(100 * u(rng), 100 * u(rng)) * Eigen::Rotation2Dd(pi * u(rng));
    const double turn = Eigen::Rotation2Dd(m.rotation()).angle();
    const auto moved = [&](pose p) {
      p.position = m * p.position;
      p.theta += turn;
      return p;
    };
    EXPECT_NEAR(shortest(moved(q.from), moved(q.to), q.radius).length(), l, 1e-9 * (100 + l));
    // Scaling R and the configurations together (by a power of two but for generic
    // pairs, as in tiny_and_huge_radii_scale_the_length).
    const double s = k % 3 == 0 ? std::exp(3 * u(rng)) : std::exp2(std::round(8 * u(rng)));
    pose a = q.from, b = q.to;
    a.position *= s;
    b.position *= s;
    EXPECT_NEAR(shortest(a, b, s * q.radius).length(), s * l, 1e-9 * s * (1 + l));
  }
}

TEST(reeds_shepp, sampling_follows_the_car) {
  int i = 0;
  for (const query& q : random_queries(600, 17)) {
    SCOPED_TRACE(i++);
    const curve c = shortest(q.from, q.to, q.radius);
    const double step = q.radius * 0.1 + 0.01;
    const std::vector<sample_point> pts = sample(c, step);
    ASSERT_GE(pts.size(), 2u);
    EXPECT_EQ(pts.front().q.position, q.from.position);
    EXPECT_EQ(pts.front().q.theta, q.from.theta);
    EXPECT_EQ(pts.front().s, 0);
    EXPECT_EQ(pts.back().q.position, q.to.position);
    EXPECT_LT(heading_error(pts.back().q.theta, q.to.theta), 1e-15);
    EXPECT_EQ(pts.back().s, c.length());
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
      const sample_point &a = pts[k], &b = pts[k + 1];
      const double ds = b.s - a.s;
      ASSERT_GE(ds, 0);
      EXPECT_LE(ds, step * (1 + 1e-12));
      // Curvature at most 1 / R, theta continuous.
      EXPECT_LE(std::abs(b.q.theta - a.q.theta) * q.radius, ds + 1e-9);
      // No sideways motion: on an arc or a line the chord is parallel to the mean heading;
      // its sign is the direction of travel.
      const Vector2d chord = b.q.position - a.q.position;
      const double mean = (a.q.theta + b.q.theta) / 2;
      const Vector2d head(std::cos(mean), std::sin(mean));
      EXPECT_NEAR(head.x() * chord.y() - head.y() * chord.x(), 0, 1e-9);
      if (ds > 1e-9) {
        EXPECT_GT(a.direction * head.dot(chord), 0) << k;
        EXPECT_EQ(a.direction, c.direction_at((a.s + b.s) / 2)) << k;
      }
      // The chord is no longer than the arc, and the sample is the closed form's pose.
      EXPECT_LE(chord.norm(), ds + 1e-9);
      const pose at = c.at(a.s);
      EXPECT_LT(position_error(at, a.q), 1e-9);
      EXPECT_LT(std::abs(at.theta - a.q.theta), 1e-9);
    }
    // Every cusp is a sample.
    double s = 0;
    for (const segment& sg : c.segments()) {
      s += sg.length;
      bool found = false;
      for (const sample_point& p : pts) found = found || std::abs(p.s - s) < 1e-12 * (1 + s);
      EXPECT_TRUE(found) << s;
    }
  }
}

TEST(reeds_shepp, evaluation_along_a_known_curve) {
  // L+ of pi/2 then S+ 4 with R = 2: the pose at every s in closed form by hand.
  const double r = 2;
  const curve c = shortest(make(0, 0, 0), make(r, r + 4, pi / 2), r);
  ASSERT_EQ(c.word(), "L+ S+");
  for (double s = 0; s <= c.length(); s += 0.01) {
    const pose p = c.at(s);
    const double a = std::min(s, pi / 2 * r) / r;
    const Vector2d expect = s <= pi / 2 * r ? Vector2d(r * std::sin(a), r * (1 - std::cos(a)))
                                            : Vector2d(r, r + (s - pi / 2 * r));
    EXPECT_LT((p.position - expect).norm(), 1e-12) << s;
    EXPECT_NEAR(p.theta, a, 1e-12) << s;
    EXPECT_EQ(c.direction_at(s), 1);
  }
}

TEST(reeds_shepp, bad_input_is_refused) {
  const pose a = make(0, 0, 0), b = make(1, 1, 1);
  EXPECT_THROW(shortest(a, b, 0), wenn::input_error);
  EXPECT_THROW(shortest(a, b, -1), wenn::input_error);
  EXPECT_THROW(shortest(a, b, NAN), wenn::input_error);
  EXPECT_THROW(shortest(a, b, INFINITY), wenn::input_error);
  EXPECT_THROW(shortest(a, make(NAN, 0, 0), 1), wenn::input_error);
  EXPECT_THROW(shortest(a, make(0, 0, INFINITY), 1), wenn::input_error);
  EXPECT_THROW(candidates(a, b, 0), wenn::input_error);
  EXPECT_THROW(sample(shortest(a, b, 1), 0), wenn::input_error);
}

#ifdef WENN_HAVE_OMPL
// OMPL (libompl-dev), an independent implementation of the same formulas: the lengths
// agree. OMPL's path lengths are for R = 1; its distance is that times R.
TEST(reeds_shepp, lengths_match_ompl) {
  using ompl::base::ReedsSheppStateSpace;
  using ompl::base::SE2StateSpace;
  int i = 0;
  for (const query& q : random_queries(5000, 18)) {
    SCOPED_TRACE(i++);
    ReedsSheppStateSpace space(q.radius);
    auto* a = space.allocState()->as<SE2StateSpace::StateType>();
    auto* b = space.allocState()->as<SE2StateSpace::StateType>();
    a->setXY(q.from.position.x(), q.from.position.y());
    a->setYaw(q.from.theta);
    b->setXY(q.to.position.x(), q.to.position.y());
    b->setYaw(q.to.theta);
    const double theirs = space.reedsShepp(a, b).length() * q.radius;
    space.freeState(a);
    space.freeState(b);
    const curve c = shortest(q.from, q.to, q.radius);
    EXPECT_NEAR(c.length(), theirs, 1e-9 * (1 + theirs)) << c.word();
  }
}
#endif
