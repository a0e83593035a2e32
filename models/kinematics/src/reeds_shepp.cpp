// Reeds-Shepp curves (thesis sections 4.6.2, 5.2). The formulas are those of Reeds and
// Shepp (1990), section 8, for a goal (x, y, phi) seen from a start at the origin with
// heading 0 and unit turning radius: eight base words, each with closed-form segment
// lengths, and three transforms of the goal that turn one base word into up to eight:
// time-flip (every direction reversed), reflection (left and right swapped) and
// backwards (the word read in reverse order).
#include "wenn/kinematics/reeds_shepp.hpp"

#include "wenn/engine/errors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace wenn::kinematics {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double two_pi = 2 * pi;
constexpr double half_pi = pi / 2;
// Normalised (R = 1) slack of the sign conditions of the words, and the length under
// which a segment is rounding residue: a goal on the boundary between two words gives
// segments of +-1e-16 that must neither reject the word nor print as a reversal.
constexpr double tol = 1e-12;

// Into [-pi, pi]: the words' sign conditions are written for angles in that range.
// Nearly every angle here is within 3 pi, where one exact subtraction (Sterbenz) gives
// what fmod would, at a fraction of its cost.
double mod2pi(double a) {
  if (a >= -pi && a <= pi) return a;
  if (a > -3 * pi && a < 3 * pi) return a > 0 ? a - two_pi : a + two_pi;
  a = std::fmod(a, two_pi);
  if (a < -pi)
    a += two_pi;
  else if (a > pi)
    a -= two_pi;
  return a;
}

// The goal in the start's frame, scaled by 1 / R, with sin and cos of its heading.
struct frame {
  double x, y, phi, s, c;
  double len_tol; // tol, relative to the goal's distance, for straight lengths
};

// A word with signed normalised lengths (negative: reverse).
struct raw {
  std::array<steer, 5> type{};
  std::array<double, 5> t{};
  int n = 0;
  double length() const {
    double l = 0;
    for (int i = 0; i < n; ++i) l += std::abs(t[i]);
    return l;
  }
};

constexpr steer L = steer::left, S = steer::straight, R = steer::right;

void set(raw& r, std::initializer_list<steer> types, std::initializer_list<double> lengths) {
  r.n = static_cast<int>(types.size());
  std::copy(types.begin(), types.end(), r.type.begin());
  std::copy(lengths.begin(), lengths.end(), r.t.begin());
}

// True only when atan2(y, x) < -tol, decided without atan2 (most of a query's time):
// the lower left quadrant, or below -atan(2 tol), which is below -tol.
bool angle_below_tol(double y, double x) {
  return y < 0 && (x <= 0 || -y > 2 * tol * x);
}

// --- The eight base words (Reeds and Shepp 1990, section 8; formula numbers there). ---

// CSC, 8.1: L+ S+ L+. The straight joins the two left circles' common tangent.
bool lsl(const frame& f, double bound, raw& r) {
  const double xi = f.x - f.s, eta = f.y - 1 + f.c;
  if (angle_below_tol(eta, xi)) return false;
  const double u = std::sqrt(xi * xi + eta * eta);
  if (u > bound) return false;
  const double t = std::atan2(eta, xi);
  if (t < -tol) return false;
  const double v = mod2pi(f.phi - t);
  if (v < -tol) return false;
  set(r, {L, S, L}, {t, u, v});
  return true;
}

// CSC, 8.2: L+ S+ R+, the inner tangent of a left and a right circle (centres >= 2R
// apart).
bool lsr(const frame& f, double bound, raw& r) {
  const double xi = f.x + f.s, eta = f.y - 1 - f.c;
  const double u1sq = xi * xi + eta * eta;
  if (u1sq < 4) return false;
  const double u = std::sqrt(u1sq - 4);
  if (u > bound) return false;
  // t = angle(xi, eta) + angle(u, 2), one atan2 of the product of the two directions.
  const double ty = eta * u + 2 * xi, tx = xi * u - 2 * eta;
  if (angle_below_tol(ty, tx)) return false;
  const double t = std::atan2(ty, tx);
  const double v = mod2pi(t - f.phi);
  if (t < -tol || v < -tol) return false;
  set(r, {L, S, R}, {t, u, v});
  return true;
}

// CCC, 8.3/8.4: L+ R- L(+-), three circles in a row (outer centres <= 4R apart).
bool lrl(const frame& f, double bound, raw& r) {
  const double xi = f.x - f.s, eta = f.y - 1 + f.c;
  if (xi * xi + eta * eta > 16) return false;
  const double u1 = std::sqrt(xi * xi + eta * eta);
  if (u1 > 4) return false;
  const double u = -2 * std::asin(u1 / 4);
  if (-u > bound) return false;
  const double theta = std::atan2(eta, xi);
  const double t = mod2pi(theta + u / 2 + pi);
  const double v = mod2pi(f.phi - t + u);
  if (t < -tol || u > tol) return false;
  set(r, {L, R, L}, {t, u, v});
  return true;
}

// Shared by the two CCCC words: the first and last arcs once the middle two (u, v) are
// known (8.7, 8.8).
void tau_omega(double u, double v, double xi, double eta, double phi, double& tau, double& omega) {
  const double delta = mod2pi(u - v);
  const double a = std::sin(u) - std::sin(delta);
  const double b = std::cos(u) - std::cos(delta) - 1;
  const double t1 = std::atan2(eta * a - xi * b, xi * a + eta * b);
  const double t2 = 2 * (std::cos(delta) - std::cos(v) - std::cos(u)) + 3;
  tau = t2 < 0 ? mod2pi(t1 + pi) : mod2pi(t1);
  omega = mod2pi(tau - u + v - phi);
}

// CCCC, 8.7: L+ R+ L- R-, the middle arcs of equal length u.
bool lrlr_equal(const frame& f, double bound, raw& r) {
  const double xi = f.x + f.s, eta = f.y - 1 - f.c;
  const double rho = 0.25 * (2 + std::sqrt(xi * xi + eta * eta));
  if (rho > 1) return false;
  const double u = std::acos(rho);
  if (2 * u > bound) return false;
  double t, v;
  tau_omega(u, -u, xi, eta, f.phi, t, v);
  if (t < -tol || v > tol) return false;
  set(r, {L, R, L, R}, {t, u, -u, v});
  return true;
}

// CCCC, 8.8: L+ R- L- R+, the middle arcs of equal length u <= pi/2.
bool lrlr_opposed(const frame& f, double bound, raw& r) {
  const double xi = f.x + f.s, eta = f.y - 1 - f.c;
  const double rho = (20 - xi * xi - eta * eta) / 16;
  if (rho < 0 || rho > 1) return false;
  const double u = -std::acos(rho);
  if (u < -half_pi || -2 * u > bound) return false;
  double t, v;
  tau_omega(u, u, xi, eta, f.phi, t, v);
  if (t < -tol || v < -tol) return false;
  set(r, {L, R, L, R}, {t, u, u, v});
  return true;
}

// CCSC, 8.9: L+ R-(pi/2) S- L-.
bool lrsl(const frame& f, double bound, raw& r) {
  const double xi = f.x - f.s, eta = f.y - 1 + f.c;
  const double rho_sq = xi * xi + eta * eta;
  if (rho_sq < 4) return false;
  const double w = std::sqrt(rho_sq - 4);
  const double u = 2 - w;
  if (u > f.len_tol || half_pi - u > bound) return false;
  // t = angle(xi, eta) + angle(-2, w), as one atan2.
  const double ty = eta * -2 + xi * w, tx = xi * -2 - eta * w;
  if (angle_below_tol(ty, tx)) return false;
  const double t = std::atan2(ty, tx);
  const double v = mod2pi(f.phi - half_pi - t);
  if (t < -tol || u > f.len_tol || v > tol) return false;
  set(r, {L, R, S, L}, {t, -half_pi, u, v});
  return true;
}

// CCSC, 8.10: L+ R-(pi/2) S- R-.
bool lrsr(const frame& f, double bound, raw& r) {
  const double xi = f.x + f.s, eta = f.y - 1 - f.c;
  if (xi * xi + eta * eta < 4 || angle_below_tol(xi, -eta)) return false;
  const double rho = std::sqrt(xi * xi + eta * eta);
  const double u = 2 - rho;
  if (rho < 2 || half_pi - u > bound) return false;
  const double t = std::atan2(xi, -eta);
  const double v = mod2pi(t + half_pi - f.phi);
  if (t < -tol || u > f.len_tol || v > tol) return false;
  set(r, {L, R, S, R}, {t, -half_pi, u, v});
  return true;
}

// CCSCC, 8.11: L+ R-(pi/2) S- L-(pi/2) R+.
bool lrslr(const frame& f, double bound, raw& r) {
  const double xi = f.x + f.s, eta = f.y - 1 - f.c;
  const double rho_sq = xi * xi + eta * eta;
  if (rho_sq < 4) return false;
  const double u = 4 - std::sqrt(rho_sq - 4);
  if (u > f.len_tol || pi - u > bound) return false;
  const double ty = (4 - u) * xi - 2 * eta, tx = -2 * xi + (u - 4) * eta;
  if (angle_below_tol(ty, tx)) return false;
  const double t = std::atan2(ty, tx);
  const double v = mod2pi(t - f.phi);
  if (t < -tol || v < -tol) return false;
  set(r, {L, R, S, L, R}, {t, -half_pi, u, -half_pi, v});
  return true;
}

// --- Transforms (Reeds and Shepp 1990, section 8: "timeflip", "reflect", and reading a
// word backwards). A base word solved for the transformed goal, transformed back,
// solves the goal itself. ---

constexpr int timeflip = 1, reflect = 2, backwards = 4;

frame transform(const frame& f, int variant) {
  frame g = f;
  if (variant & backwards) {
    // The goal's view of the start, time-flipped: a word from here, read in reverse
    // order with the same signs, goes from the start to the goal.
    g.x = f.x * f.c + f.y * f.s;
    g.y = f.x * f.s - f.y * f.c;
  }
  if (variant & timeflip) {
    g.x = -g.x;
    g.phi = -g.phi;
    g.s = -g.s;
  }
  if (variant & reflect) {
    g.y = -g.y;
    g.phi = -g.phi;
    g.s = -g.s;
  }
  return g;
}

void untransform(raw& r, int variant) {
  if (variant & timeflip)
    for (int i = 0; i < r.n; ++i) r.t[i] = -r.t[i];
  if (variant & reflect)
    for (int i = 0; i < r.n; ++i)
      if (r.type[i] != S) r.type[i] = r.type[i] == L ? R : L;
  if (variant & backwards) {
    std::reverse(r.type.begin(), r.type.begin() + r.n);
    std::reverse(r.t.begin(), r.t.begin() + r.n);
  }
}

// A base word's solution, or false when it has none (or when part of its length
// already exceeds `bound`, which spares the atan2 calls of words that cannot win).
using base_word = bool (*)(const frame&, double bound, raw&);
struct formula {
  base_word solve;
  int variant;
};

// The 44 formula evaluations that cover the 48 words: CSC 2 x 4 (8 words), CCC 1 x 8
// (12 words: L+R-L+ comes from both readings), CCCC 2 x 4 (8), CCSC 2 x 8 (16), CCSCC
// 1 x 4 (4).
constexpr std::array<formula, 44> formulas = [] {
  std::array<formula, 44> a{};
  std::size_t k = 0;
  auto add = [&](base_word w, int variants) {
    for (int v = 0; v < variants; ++v) a[k++] = {w, v};
  };
  add(lsl, 4);
  add(lsr, 4);
  add(lrl, 8);
  add(lrlr_equal, 4);
  add(lrlr_opposed, 4);
  add(lrsl, 8);
  add(lrsr, 8);
  add(lrslr, 4);
  return a;
}();

void check_inputs(const pose& from, const pose& to, double radius) {
  if (!(std::isfinite(radius) && radius > 0))
    throw input_error("expected a finite turning radius > 0, got " + std::to_string(radius));
  const bool finite = from.position.allFinite() && to.position.allFinite() &&
                      std::isfinite(from.theta) && std::isfinite(to.theta);
  if (!finite) throw input_error("expected finite poses for a Reeds-Shepp curve");
}

// The goal in the start's frame, scaled to R = 1 (so tiny and huge radii meet the same
// numbers).
frame normalise(const pose& from, const pose& to, double radius) {
  const Eigen::Vector2d d =
      Eigen::Rotation2Dd(-from.theta) * (to.position - from.position) / radius;
  frame f;
  f.x = d.x();
  f.y = d.y();
  f.phi = mod2pi(to.theta - from.theta);
  f.s = std::sin(f.phi);
  f.c = std::cos(f.phi);
  f.len_tol = tol * (1 + std::abs(f.x) + std::abs(f.y));
  if (!std::isfinite(f.x) || !std::isfinite(f.y))
    throw input_error("expected the distance between the poses, in turning radii, to be "
                      "finite");
  return f;
}

bool negligible(const raw& r, int i, const frame& f) {
  return std::abs(r.t[i]) <= (r.type[i] == S ? f.len_tol : tol);
}

int significant(const raw& r, const frame& f) {
  int n = 0;
  for (int i = 0; i < r.n; ++i) n += !negligible(r, i, f);
  return n;
}

curve make_curve(const pose& from, const pose& to, double radius, const raw& r, const frame& f) {
  std::array<segment, curve::max_segments> segs{};
  std::size_t n = 0;
  for (int i = 0; i < r.n; ++i) {
    if (negligible(r, i, f)) continue;
    segs[n++] = {r.type[i], r.t[i] < 0 ? -1 : 1, std::abs(r.t[i]) * radius};
  }
  return curve(from, to, radius, std::span<const segment>(segs.data(), n));
}

} // namespace

char letter(steer s) {
  return s == steer::left ? 'L' : s == steer::right ? 'R' : 'S';
}

double wrap_angle(double a) {
  a = std::fmod(a, two_pi);
  if (a <= -pi)
    a += two_pi;
  else if (a > pi)
    a -= two_pi;
  return a;
}

double wrap_2pi(double a) {
  a = std::fmod(a, two_pi);
  if (a < 0) a += two_pi;
  return a >= two_pi ? 0.0 : a;
}

pose advance(const pose& from, steer type, double signed_length, double radius) {
  pose p = from;
  const Eigen::Rotation2Dd heading(from.theta);
  if (type == steer::straight) {
    p.position += heading * Eigen::Vector2d(signed_length, 0);
    return p;
  }
  // An arc of angle a about the centre R to the left (right): in the start's frame it
  // ends at (R sin a, +-R (1 - cos a)), written with sin(a / 2) to keep small arcs exact.
  const double k = type == steer::left ? 1 : -1;
  const double a = signed_length / radius;
  const double h = std::sin(a / 2);
  p.position += heading * Eigen::Vector2d(radius * std::sin(a), k * 2 * radius * h * h);
  p.theta += k * a;
  return p;
}

curve::curve(const pose& start, const pose& goal, double radius, std::span<const segment> segments)
    : start_(start), goal_(goal), radius_(radius) {
  if (segments.size() > max_segments)
    throw logic_error("a Reeds-Shepp curve has at most 5 segments");
  pose q = start;
  for (const segment& sg : segments) {
    knots_[count_] = q;
    s0_[count_] = length_;
    segs_[count_++] = sg;
    q = advance(q, sg.type, sg.direction * sg.length, radius);
    length_ += sg.length;
  }
}

std::string curve::word() const {
  std::string w;
  for (std::size_t i = 0; i < count_; ++i) {
    if (i) w += ' ';
    w += letter(segs_[i].type);
    w += segs_[i].direction > 0 ? '+' : '-';
  }
  return w;
}

namespace {
// The segment holding arc length s; at a boundary the one starting there.
std::size_t segment_at(std::span<const double> s0, std::size_t count, double s) {
  std::size_t i = 0;
  while (i + 1 < count && s0[i + 1] <= s) ++i;
  return i;
}
} // namespace

pose curve::at(double s) const {
  if (count_ == 0) return start_;
  s = std::clamp(s, 0.0, length_);
  const std::size_t i = segment_at(s0_, count_, s);
  const segment& sg = segs_[i];
  const double d = std::min(s - s0_[i], sg.length);
  return advance(knots_[i], sg.type, sg.direction * d, radius_);
}

int curve::direction_at(double s) const {
  if (count_ == 0) return 1;
  return segs_[segment_at(s0_, count_, s)].direction;
}

namespace {

// The shortest word for f of normalised length at most about `limit` (none: n = 0).
raw shortest_word(const frame& f, double limit) {
  std::array<frame, 8> frames;
  for (int v = 0; v < 8; ++v) frames[v] = transform(f, v);
  raw best, r;
  double best_length = limit;
  int best_parts = 0;
  for (const formula& fm : formulas) {
    // Equal lengths within `tie` may still win on fewer segments.
    const double bound = best_length + 1e-14 * (1 + best_length);
    if (!fm.solve(frames[fm.variant], bound, r)) continue;
    const double l = r.length();
    // Words that degenerate to the same curve differ by rounding: of those, the one
    // with fewest segments left (a straight line from CSC, not from CCSC).
    const bool first = best.n == 0;
    const double tie = 1e-14 * (1 + best_length);
    if (l > best_length + tie) continue;
    const int parts = significant(r, f);
    if (first || l < best_length - tie || parts < best_parts) {
      best_length = l;
      best_parts = parts;
      untransform(r, fm.variant);
      best = r;
    }
  }
  return best;
}

} // namespace

curve shortest(const pose& from, const pose& to, double radius) {
  check_inputs(from, to, radius);
  const frame f = normalise(from, to, radius);
  const raw best = shortest_word(f, std::numeric_limits<double>::infinity());
  // The CSC words alone always have a solution (two circles always have an outer
  // tangent), so this is a bug of ours.
  if (best.n == 0) throw logic_error("no Reeds-Shepp word solved the query");
  return make_curve(from, to, radius, best, f);
}

std::optional<curve> shortest_below(const pose& from, const pose& to, double radius, double limit) {
  check_inputs(from, to, radius);
  if (!(limit >= 0)) return std::nullopt;
  const frame f = normalise(from, to, radius);
  const raw best = shortest_word(f, limit / radius);
  if (best.n == 0) return std::nullopt;
  return make_curve(from, to, radius, best, f);
}

std::vector<curve> candidates(const pose& from, const pose& to, double radius) {
  check_inputs(from, to, radius);
  const frame f = normalise(from, to, radius);
  std::vector<curve> out;
  raw r;
  for (const formula& fm : formulas) {
    if (!fm.solve(transform(f, fm.variant), std::numeric_limits<double>::infinity(), r)) continue;
    untransform(r, fm.variant);
    out.push_back(make_curve(from, to, radius, r, f));
  }
  return out;
}

std::vector<sample_point> sample(const curve& c, double step) {
  if (!(std::isfinite(step) && step > 0))
    throw input_error("expected a finite sampling step > 0, got " + std::to_string(step));
  const auto segs = c.segments();
  double pieces = 0;
  for (const segment& sg : segs) pieces += std::ceil(sg.length / step);
  if (pieces > 1e8) throw input_error("expected at most 1e8 samples, got a finer step");

  std::vector<sample_point> out;
  out.reserve(static_cast<std::size_t>(pieces) + 2);
  out.push_back({c.start(), 0, segs.empty() ? 1 : segs[0].direction});
  double s0 = 0;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const segment& sg = segs[i];
    const pose knot = c.at(s0);
    const double n = std::max(1.0, std::ceil(sg.length / step));
    // Evaluated from the segment's own start: equal pieces, the end exactly sg.length.
    for (double k = 1; k <= n; ++k) {
      const double d = k == n ? sg.length : sg.length * k / n;
      const int dir = k < n || i + 1 == segs.size() ? sg.direction : segs[i + 1].direction;
      out.push_back({advance(knot, sg.type, sg.direction * d, c.radius()), s0 + d, dir});
    }
    s0 += sg.length;
  }
  if (segs.empty()) out.push_back({c.start(), 0, 1});
  // The last point is the goal as asked for, its theta continuing the samples'.
  sample_point& last = out.back();
  const double turns = std::round((last.q.theta - c.goal().theta) / two_pi);
  last.q.position = c.goal().position;
  last.q.theta = c.goal().theta + turns * two_pi;
  last.s = c.length();
  return out;
}

} // namespace wenn::kinematics
