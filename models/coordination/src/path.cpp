// Paths resampled for the coordination space (section 4.6.3: "each robot's path is
// visualized as a parameterized line"): samples and the exact motion between them.
#include "wenn/coordination/coordination.hpp"

#include "wenn/engine/errors.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace wenn::coordination {

void robot_path::add_leg(leg l, double reference_length, double point_length, double spacing) {
  if (count_only_) {
    // The first leg's first sample, then one a sub-step (in double: may exceed an index).
    counted_ += (counted_ == 0 ? 1 : 0) + std::max(1.0, std::ceil(point_length / spacing));
    return;
  }
  // Enough sub-steps that no point of the robot travels more than `spacing` in one.
  l.steps = std::max<index_t>(1, static_cast<index_t>(std::ceil(point_length / spacing)));
  l.first = samples_.empty() ? 0 : size() - 1;
  const double n = static_cast<double>(l.steps);
  reference_step_ = std::max(reference_step_, reference_length / n);
  point_step_ = std::max(point_step_, point_length / n);
  length_ += reference_length;
  if (samples_.empty()) samples_.push_back(leg_at(l, 0));
  for (index_t i = 1; i <= l.steps; ++i) samples_.push_back(leg_at(l, static_cast<double>(i) / n));
  legs_.push_back(std::move(l));
}

kinematics::pose robot_path::leg_at(const leg& l, double u) const {
  if (l.straight) {
    // The holonomic motion: straight in x and y, theta the shorter way round.
    return {l.from.position + u * (l.to.position - l.from.position),
            l.from.theta + u * kinematics::wrap_angle(l.to.theta - l.from.theta)};
  }
  return l.curve.at(u * l.curve.length());
}

robot_path robot_path::from_curves(std::vector<kinematics::curve> curves,
                                   const kinematics::pose& goal, const geometry::polygon& robot,
                                   double spacing) {
  return curves_path(std::move(curves), goal, robot, spacing, false);
}

double robot_path::count_curves(std::vector<kinematics::curve> curves,
                                const geometry::polygon& robot, double spacing) {
  return std::max(1.0, curves_path(std::move(curves), {}, robot, spacing, true).counted_);
}

robot_path robot_path::from_rows(std::span<const double> rows, const geometry::polygon& robot,
                                 double spacing) {
  return rows_path(rows, robot, spacing, false);
}

double robot_path::count_rows(std::span<const double> rows, const geometry::polygon& robot,
                              double spacing) {
  return std::max(1.0, rows_path(rows, robot, spacing, true).counted_);
}

robot_path robot_path::curves_path(std::vector<kinematics::curve> curves,
                                   const kinematics::pose& goal, const geometry::polygon& robot,
                                   double spacing, bool count_only) {
  if (!(spacing > 0)) throw logic_error("coordination: spacing must be > 0");
  robot_path p;
  p.robot_ = robot;
  p.count_only_ = count_only;
  const double reach = geometry::reach(robot);
  for (auto& c : curves) {
    if (c.length() <= 0) continue;
    // Along a Reeds-Shepp curve the reference point moves at most the arc length and the
    // heading at most arc length / R, so a point within `reach` of the reference point
    // moves at most L (1 + reach / R) (a chord is no longer than its arc).
    const double len = c.length(), sweep = len * (1 + reach / c.radius());
    leg l;
    l.curve = std::move(c);
    p.add_leg(std::move(l), len, sweep, spacing);
  }
  if (p.samples_.empty()) p.samples_.push_back(goal); // start = goal: one sample
  p.samples_.back() = goal; // the exact goal, not the curve's rounding of it
  return p;
}

robot_path robot_path::rows_path(std::span<const double> rows, const geometry::polygon& robot,
                                 double spacing, bool count_only) {
  if (!(spacing > 0)) throw logic_error("coordination: spacing must be > 0");
  if (rows.size() < 3 || rows.size() % 3 != 0)
    throw logic_error("coordination: a holonomic path needs K x 3 rows, K >= 1");
  robot_path p;
  p.robot_ = robot;
  p.count_only_ = count_only;
  const double reach = geometry::reach(robot);
  auto row = [&](std::size_t k) {
    return kinematics::pose{Eigen::Vector2d(rows[3 * k], rows[3 * k + 1]), rows[3 * k + 2]};
  };
  const std::size_t K = rows.size() / 3;
  for (std::size_t k = 0; k + 1 < K; ++k) {
    leg l;
    l.straight = true;
    l.from = row(k);
    l.to = row(k + 1);
    const double d = (l.to.position - l.from.position).norm();
    const double turn = std::abs(kinematics::wrap_angle(l.to.theta - l.from.theta));
    if (d == 0 && turn == 0) continue;
    // Translation d plus a rotation by `turn` about the reference point: a point within
    // `reach` of it moves at most d + reach * turn.
    p.add_leg(std::move(l), d, d + reach * turn, spacing);
  }
  if (p.samples_.empty()) p.samples_.push_back(row(0));
  return p;
}

kinematics::pose robot_path::at(double t) const {
  if (!(t > 0)) return samples_.front();
  if (t >= static_cast<double>(size() - 1)) return samples_.back();
  if (t == std::floor(t)) return samples_[static_cast<std::size_t>(t)];
  // The leg holding t: legs are in order of `first`.
  auto it = std::upper_bound(legs_.begin(), legs_.end(), t, [](double v, const leg& l) {
    return v < static_cast<double>(l.first);
  });
  const leg& l = *std::prev(it);
  return leg_at(l, (t - static_cast<double>(l.first)) / static_cast<double>(l.steps));
}

double default_spacing(std::span<const geometry::polygon> robots) {
  double smallest = INFINITY;
  for (const auto& r : robots) {
    const Eigen::Vector2d lo =
        std::accumulate(r.begin(), r.end(), r.front(),
                        [](const auto& a, const auto& b) { return a.cwiseMin(b).eval(); });
    const Eigen::Vector2d hi =
        std::accumulate(r.begin(), r.end(), r.front(),
                        [](const auto& a, const auto& b) { return a.cwiseMax(b).eval(); });
    smallest = std::min({smallest, hi.x() - lo.x(), hi.y() - lo.y()});
  }
  return smallest / 10;
}

std::string robot_name(int r) {
  return "robot_" + std::to_string(r + 1);
}

} // namespace wenn::coordination
