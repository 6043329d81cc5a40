#include "omni_control/path_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "omni_description/validation.hpp"

namespace omni_control {

using omni_description::formatNumber;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// A segment shorter than this is a turn in place.
constexpr double kMinLength = 1e-9;
// σ per radian of a turn in place (m/rad): it only sets how densely the turn is sampled.
constexpr double kSpinScale = 0.1;
// Direction changes below this are straight through (rad).
constexpr double kStraight = 1e-6;
// Every piece gets at least this many speed samples, so no interval lies between two stops.
constexpr int kMinIntervals = 4;
// Body-axis components smaller than this do not move the axis (its speed stays ~0).
constexpr double kTiny = 1e-12;

Eigen::Vector2d unit(double theta) { return {std::cos(theta), std::sin(theta)}; }
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

bool finitePose(const Pose2D& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw); }

// Per-axis constraints on the path acceleration σ̈ at one sample, for a given x = σ̇²:
// each axis j (body x, body y, yaw) has rate u_j σ̇ and acceleration u_j σ̈ + c_j σ̇²,
// which must stay inside [lo_j, hi_j]. Solved for σ̈ they are l0 + k x <= σ̈ <= u0 + k x.
// Stored per sample for both passes; single precision keeps the table small enough (tens of
// kB) for planning to stay off fresh pages, and is far finer than the limits' tolerance.
struct Bounds {
  float l0[3], u0[3], k[3];  // both bounds share the slope k_j = −c_j / u_j
  double x_max = kInf;       // largest σ̇² allowed here (velocities, lateral, and σ̈ feasibility)
  double lower(double x) const {
    return std::max({l0[0] + k[0] * x, l0[1] + k[1] * x, l0[2] + k[2] * x});
  }
  double upper(double x) const {
    return std::min({u0[0] + k[0] * x, u0[1] + k[1] * x, u0[2] + k[2] * x});
  }
};

struct AxisRates {
  double u[3];  // rate per unit σ̇
  double c[3];  // acceleration per unit σ̇²
};

// Body-frame rates of the motion at a point of the path: v_b = R(−ψ) p' σ̇ and its derivative
// R(−ψ)(p' σ̈ + (p'' − ψ' J p') σ̇²), the last term because the body frame turns with ψ.
template <typename G>
AxisRates axisRates(const G& g) {
  const double c = std::cos(g.yaw), s = std::sin(g.yaw);
  const Eigen::Vector2d w(g.ddp.x() + g.dyaw * g.dp.y(), g.ddp.y() - g.dyaw * g.dp.x());
  AxisRates r;
  r.u[0] = c * g.dp.x() + s * g.dp.y();
  r.u[1] = -s * g.dp.x() + c * g.dp.y();
  r.u[2] = g.dyaw;
  r.c[0] = c * w.x() + s * w.y();
  r.c[1] = -s * w.x() + c * w.y();
  r.c[2] = g.ddyaw;
  return r;
}

template <typename G>
double lateralFactor(const G& g) {
  const double n = g.dp.norm();
  return n > kTiny ? std::abs(cross(g.dp, g.ddp)) / n : 0.0;  // lateral acceleration per σ̇²
}

template <typename G>
Bounds boundsAt(const G& g, const PathLimits& limits) {
  const AxisRates r = axisRates(g);
  const AxisLimits* axis[3] = {&limits.axes.linear, &limits.axes.linear, &limits.axes.angular};
  Bounds b;
  for (int j = 0; j < 3; ++j) {
    const double u = r.u[j], c = r.c[j];
    const double acc = axis[j]->max_acceleration, dec = axis[j]->max_deceleration;
    if (std::abs(u) <= kTiny) {
      // The axis is not moving: any acceleration speeds it up, and only σ̇² drives it.
      b.l0[j] = -HUGE_VALF, b.u0[j] = HUGE_VALF, b.k[j] = 0.0f;
      if (std::abs(c) > kTiny) b.x_max = std::min(b.x_max, acc / std::abs(c));
      continue;
    }
    // One division per axis: planning is bound by their throughput.
    const double inv = 1.0 / u;
    const double v = axis[j]->max_velocity * inv;
    b.x_max = std::min(b.x_max, v * v);
    // Moving along +u, a positive axis acceleration speeds the axis up.
    const double lo = u > 0.0 ? -dec : -acc, hi = u > 0.0 ? acc : dec;
    b.l0[j] = static_cast<float>((u > 0.0 ? lo : hi) * inv);
    b.u0[j] = static_cast<float>((u > 0.0 ? hi : lo) * inv);
    b.k[j] = static_cast<float>(-c * inv);
  }
  const double along = g.dp.norm();
  if (limits.max_speed > 0.0 && along > kTiny) b.x_max = std::min(b.x_max, std::pow(limits.max_speed / along, 2));
  const double lateral = lateralFactor(g);
  if (lateral > kTiny) b.x_max = std::min(b.x_max, limits.max_lateral_acceleration / lateral);
  // Where the lower and upper bounds on σ̈ cross, no σ̈ keeps every axis inside its limits
  // (divided out only where that crossing comes below the speed limit already found).
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) {
      if (j == k || !std::isfinite(b.l0[j]) || !std::isfinite(b.u0[k])) continue;
      const double slope = double(b.k[j]) - b.k[k];
      const double gap = b.u0[k] - b.l0[j];
      if (slope > 0.0 && gap < b.x_max * slope) b.x_max = std::min(b.x_max, gap / slope);
    }
  b.x_max = std::max(0.0, b.x_max);
  return b;
}

// Time to cover `ds` from speed v at constant acceleration a (inf when it never gets there).
double stepTime(double v, double a, double ds) {
  const double end2 = v * v + 2.0 * a * ds;
  const double sum = v + std::sqrt(std::max(0.0, end2));
  return sum > 0.0 && end2 >= 0.0 ? 2.0 * ds / sum : kInf;
}

// The largest a <= a_hi with a <= a_prev + jerk · (time of the step at a): the acceleration
// may rise by at most jerk × the step's own duration. w_hi and t_hi are the speed at the
// step's end and its duration at a_hi; rate_guess a guess of 1 / the duration at the answer;
// inv_2ds = 1 / (2 ds).
inline double jerkLimited(double v, double ds, double inv_2ds, double a_prev, double jerk, double a_hi, double w_hi,
                          double t_hi, double rate_guess) {
  const double u_hi = v + w_hi;
  if (u_hi <= 0.0 || a_hi <= a_prev + jerk * t_hi) return a_hi;
  // In u = v + w, w the speed at the step's end, the bound a − a_prev = jerk · 2 ds / u
  // with a = u (u − 2v) / (2 ds) is the cubic f(u) = u³ − 2v u² − 2 ds a_prev u − 4 jerk ds²,
  // increasing and convex from its root up to u_hi (where f > 0): Newton's steps need no
  // square root, and from a start below the root (where f rises) the first one lands above it,
  // after which they descend to it. The guess (exact for steps split at that duration) saves
  // most of the steps down from u_hi; the cap at u_hi keeps a poor one from overshooting.
  const double c1 = -2.0 * v, c2 = -2.0 * ds * a_prev, c3 = -4.0 * jerk * ds * ds;
  double u = u_hi;
  const double u_guess = 2.0 * ds * rate_guess;
  if (u_guess < u_hi && (3.0 * u_guess + 2.0 * c1) * u_guess + c2 > 0.0) u = u_guess;
  for (int it = 0; it < 12; ++it) {
    const double f = ((u + c1) * u + c2) * u + c3;
    const double df = (3.0 * u + 2.0 * c1) * u + c2;
    if (!(df > 0.0)) break;
    const double step = f / df;
    u = std::min(u - step, u_hi);
    if (std::abs(step) <= 1e-12 * u) break;
  }
  const double a = u * (u - 2.0 * v) * inv_2ds;
  // Never above the limit, never below the previous acceleration.
  return std::clamp(a, std::min(a_prev, a_hi), a_hi);
}

// Monotone cubic Hermite on [0, h] with values y0, y1 and end slopes m0, m1.
struct Hermite {
  double value, slope, curvature;
};
Hermite hermite(double y0, double y1, double m0, double m1, double h, double s) {
  if (h <= 0.0) return {y0, 0.0, 0.0};
  const double t = std::clamp(s / h, 0.0, 1.0), t2 = t * t, t3 = t2 * t;
  Hermite r;
  r.value = (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * h * m0 + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * h * m1;
  r.slope = (6 * t2 - 6 * t) / h * (y0 - y1) + (3 * t2 - 4 * t + 1) * m0 + (3 * t2 - 2 * t) * m1;
  r.curvature = (12 * t - 6) / (h * h) * (y0 - y1) + ((6 * t - 4) * m0 + (6 * t - 2) * m1) / h;
  return r;
}

// Slope at an interior knot that keeps the cubic monotone (harmonic mean of the secants,
// zero at an extremum).
double monotoneSlope(double d0, double d1) {
  if (d0 * d1 <= 0.0) return 0.0;
  return 2.0 * d0 * d1 / (d0 + d1);
}

}  // namespace

std::string validate(const PathLimits& limits) {
  using omni_description::checkAtLeast;
  using omni_description::checkPositive;
  return omni_description::firstError({validate(limits.axes),
                                       checkPositive("path/max_lateral_acceleration", limits.max_lateral_acceleration),
                                       checkAtLeast("path/max_jerk", limits.max_jerk, 0.0),
                                       checkAtLeast("path/max_speed", limits.max_speed, 0.0)});
}

std::string validate(const PathOptions& options) {
  using omni_description::checkAtLeast;
  using omni_description::checkPositive;
  return omni_description::firstError(
      {omni_description::checkRange("path/corner_angle", options.corner_angle, 0.0, M_PI, false),
       checkAtLeast("path/corner_tolerance", options.corner_tolerance, 0.0),
       checkPositive("path/gentle_tolerance", options.gentle_tolerance),
       checkPositive("path/sample_spacing", options.sample_spacing),
       checkAtLeast("path/max_samples", options.max_samples, 10.0)});
}

std::string PathTrajectory::check(const Pose2D& start, const std::vector<PathWaypoint>& waypoints,
                                  const PathLimits& limits, const PathOptions& options) {
  try {
    PathTrajectory trajectory(start, waypoints, limits, options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

PathTrajectory::PathTrajectory(const Pose2D& start, const std::vector<PathWaypoint>& waypoints,
                               const PathLimits& limits, const PathOptions& options) {
  const std::string error = omni_description::firstError({validate(limits), validate(options)});
  if (!error.empty()) throw std::invalid_argument(error);
  if (waypoints.empty()) throw std::invalid_argument("path: no waypoints");
  if (!finitePose(start)) throw std::invalid_argument("path: the start pose is not finite");
  double last_time = 0.0;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (!finitePose(waypoints[i].pose))
      throw std::invalid_argument("path: waypoint " + std::to_string(i) + " is not finite");
    if (!options.timed) continue;
    const double t = waypoints[i].time;
    if (!std::isfinite(t) || !(t > last_time))
      throw std::invalid_argument("path: waypoint " + std::to_string(i) + " time is " + formatNumber(t) +
                                  " s; allowed: later than " + formatNumber(last_time) +
                                  " s (times strictly increase from the start at 0)");
    last_time = t;
  }
  build(start, waypoints, options);
  is_timed_ = options.timed;
  if (is_timed_)
    timed(waypoints, limits);
  else
    timeOptimal(limits, options);
}

void PathTrajectory::build(const Pose2D& start, const std::vector<PathWaypoint>& waypoints,
                           const PathOptions& options) {
  const std::size_t n = waypoints.size();
  origin_ = {start.x, start.y};
  std::vector<Eigen::Vector2d> points(n + 1);
  std::vector<double> yaw(n + 1);
  points[0] = origin_;
  yaw[0] = start.yaw;
  for (std::size_t k = 0; k < n; ++k) {
    points[k + 1] = {waypoints[k].pose.x, waypoints[k].pose.y};
    yaw[k + 1] = yaw[k] + wrapAngle(waypoints[k].pose.yaw - yaw[k]);  // unwrapped: the short way
  }
  std::vector<double> seg_length(n), seg_theta(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d d = points[k + 1] - points[k];
    seg_length[k] = d.norm();
    if (seg_length[k] > kMinLength) seg_theta[k] = std::atan2(d.y(), d.x());
  }

  // What each point is: the ends, corners without tolerance and the ends of turns in place
  // are rests; other turns are rounded by an arc (a blend) unless straight through.
  enum class Vertex { Rest, Through, Blend };
  std::vector<Vertex> kind(n + 1, Vertex::Rest);
  std::vector<double> turn(n + 1, 0.0), cut(n + 1, 0.0);
  for (std::size_t v = 1; v < n; ++v) {
    if (seg_length[v - 1] <= kMinLength || seg_length[v] <= kMinLength) continue;
    turn[v] = wrapAngle(seg_theta[v] - seg_theta[v - 1]);
    const double phi = std::abs(turn[v]);
    const bool corner = phi > options.corner_angle;
    if (phi < kStraight)
      kind[v] = Vertex::Through;
    else if (phi > M_PI - 1e-6 || (corner && options.corner_tolerance <= 0.0))
      kind[v] = Vertex::Rest;  // a reversal cannot be rounded
    else
      kind[v] = Vertex::Blend;
  }
  for (std::size_t v = 1; v < n; ++v) {
    if (kind[v] != Vertex::Blend) continue;
    const double phi = std::abs(turn[v]);
    // A segment is shared between the blends at its two ends.
    const double before = (kind[v - 1] == Vertex::Blend ? 0.5 : 1.0) * seg_length[v - 1];
    const double after = (kind[v + 1] == Vertex::Blend ? 0.5 : 1.0) * seg_length[v];
    const double tolerance = phi > options.corner_angle ? options.corner_tolerance : options.gentle_tolerance;
    // An arc of radius r tangent to both segments passes r (1/cos(φ/2) − 1) from the
    // waypoint and touches the segments r tan(φ/2) from it.
    const double radius = tolerance / (1.0 / std::cos(0.5 * phi) - 1.0);
    cut[v] = std::min({before, after, radius * std::tan(0.5 * phi)});
  }

  pieces_.clear();
  station_sigma_.assign(n + 1, 0.0);
  station_yaw_ = yaw;
  station_stops_.assign(n + 1, false);
  length_ = 0.0;
  double sigma = 0.0;
  const auto add = [&](Piece p) {
    if (p.length <= 0.0) return;
    p.sigma0 = sigma;
    p.dir0 = unit(p.theta0);
    sigma += p.length;
    if (p.kind != Piece::Kind::Spin) length_ += p.length;
    pieces_.push_back(p);
  };
  for (std::size_t k = 0; k < n; ++k) {
    if (seg_length[k] <= kMinLength) {
      Piece spin;
      spin.kind = Piece::Kind::Spin;
      spin.p0 = points[k];
      spin.length = kSpinScale * std::abs(yaw[k + 1] - yaw[k]);
      add(spin);
      station_sigma_[k + 1] = sigma;
      continue;
    }
    const Eigen::Vector2d dir = unit(seg_theta[k]);
    const double in = kind[k] == Vertex::Blend ? cut[k] : 0.0;
    const double out = kind[k + 1] == Vertex::Blend ? cut[k + 1] : 0.0;
    Piece line;
    line.p0 = points[k] + in * dir;
    line.theta0 = seg_theta[k];
    line.length = seg_length[k] - in - out;
    if (line.length > kMinLength) add(line);
    if (kind[k + 1] != Vertex::Blend) {
      station_sigma_[k + 1] = sigma;
      continue;
    }
    // The arc in two halves, so that the waypoint's station is a piece boundary.
    const double phi = std::abs(turn[k + 1]);
    const double radius = cut[k + 1] / std::tan(0.5 * phi);
    Piece arc;
    arc.kind = Piece::Kind::Arc;
    arc.curvature = (turn[k + 1] > 0.0 ? 1.0 : -1.0) / radius;
    arc.length = 0.5 * radius * phi;
    arc.p0 = points[k + 1] - cut[k + 1] * dir;
    arc.theta0 = seg_theta[k];
    add(arc);
    station_sigma_[k + 1] = sigma;
    const double theta_mid = arc.theta0 + arc.curvature * arc.length;
    arc.p0 += (Eigen::Vector2d(std::sin(theta_mid) - std::sin(arc.theta0), std::cos(arc.theta0) - std::cos(theta_mid))) /
              arc.curvature;
    arc.theta0 = theta_mid;
    add(arc);
  }
  total_sigma_ = sigma;
  for (std::size_t v = 0; v <= n; ++v) station_stops_[v] = kind[v] == Vertex::Rest;

  // Heading: cubic Hermite in σ through the stations. At rests the slopes either side are
  // the secants (linear between two rests, the lowest peak rate); elsewhere one monotone
  // slope, so the heading rate is continuous where the robot keeps moving.
  std::vector<double> secant(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double h = station_sigma_[k + 1] - station_sigma_[k];
    secant[k] = h > 0.0 ? (yaw[k + 1] - yaw[k]) / h : 0.0;
  }
  slope_in_.assign(n + 1, 0.0);
  slope_out_.assign(n + 1, 0.0);
  for (std::size_t v = 0; v <= n; ++v) {
    const double left = v > 0 ? secant[v - 1] : 0.0, right = v < n ? secant[v] : 0.0;
    if (station_stops_[v]) {
      slope_in_[v] = left;
      slope_out_[v] = right;
    } else {
      slope_in_[v] = slope_out_[v] = monotoneSlope(left, right);
    }
  }
}

std::size_t PathTrajectory::headingInterval(double sigma, bool from_left) const {
  // The last station at or before σ (or before it, from the left), over a non-empty interval.
  const std::size_t stations = station_sigma_.size();
  const auto it = from_left ? std::lower_bound(station_sigma_.begin(), station_sigma_.end(), sigma)
                            : std::upper_bound(station_sigma_.begin(), station_sigma_.end(), sigma);
  std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - station_sigma_.begin() - 1));
  k = std::min(k, stations - 2);
  while (k > 0 && station_sigma_[k + 1] <= station_sigma_[k]) --k;
  while (k + 2 < stations && station_sigma_[k + 1] <= station_sigma_[k] && sigma >= station_sigma_[k + 1]) ++k;
  return k;
}

PathTrajectory::Geometry PathTrajectory::derivativesAt(double sigma, const Piece& piece,
                                                       std::size_t interval) const {
  Geometry g;
  const std::size_t k = interval;
  const double h = station_sigma_[k + 1] - station_sigma_[k];
  const Hermite y = hermite(station_yaw_[k], station_yaw_[k + 1], slope_out_[k], slope_in_[k + 1], h,
                            sigma - station_sigma_[k]);
  g.yaw = y.value, g.dyaw = y.slope, g.ddyaw = y.curvature;
  pieceDerivatives(piece, std::clamp(sigma - piece.sigma0, 0.0, piece.length), g);
  return g;
}

void PathTrajectory::pieceDerivatives(const Piece& p, double s, Geometry& g) {
  switch (p.kind) {
    case Piece::Kind::Spin:
      g.dp.setZero();
      g.ddp.setZero();
      break;
    case Piece::Kind::Line:
      g.dp = p.dir0;
      g.ddp.setZero();
      break;
    case Piece::Kind::Arc:
      g.dp = unit(p.theta0 + p.curvature * s);
      g.ddp = p.curvature * Eigen::Vector2d(-g.dp.y(), g.dp.x());
      break;
  }
}

PathTrajectory::Geometry PathTrajectory::geometryAt(double sigma, bool from_left) const {
  Geometry g;
  sigma = std::clamp(sigma, 0.0, total_sigma_);
  if (station_sigma_.size() >= 2) {
    const std::size_t k = headingInterval(sigma, from_left);
    const double h = station_sigma_[k + 1] - station_sigma_[k];
    const Hermite y = hermite(station_yaw_[k], station_yaw_[k + 1], slope_out_[k], slope_in_[k + 1], h,
                              sigma - station_sigma_[k]);
    g.yaw = y.value, g.dyaw = y.slope, g.ddyaw = y.curvature;
  } else {
    g.yaw = station_yaw_.empty() ? 0.0 : station_yaw_.front();
  }

  g.p = origin_;
  g.dp.setZero();
  g.ddp.setZero();
  if (pieces_.empty()) return g;
  const auto it = from_left ? std::lower_bound(pieces_.begin(), pieces_.end(), sigma,
                                               [](const Piece& p, double s) { return p.sigma0 < s; })
                            : std::upper_bound(pieces_.begin(), pieces_.end(), sigma,
                                               [](double s, const Piece& p) { return s < p.sigma0; });
  const std::size_t i = static_cast<std::size_t>(
      std::clamp<std::ptrdiff_t>(it - pieces_.begin() - 1, 0, static_cast<std::ptrdiff_t>(pieces_.size()) - 1));
  const Piece& p = pieces_[i];
  const double s = std::clamp(sigma - p.sigma0, 0.0, p.length);
  pieceDerivatives(p, s, g);
  switch (p.kind) {
    case Piece::Kind::Spin:
      g.p = p.p0;
      break;
    case Piece::Kind::Line:
      g.p = p.p0 + s * g.dp;
      break;
    case Piece::Kind::Arc:
      // dir0 is (cos θ0, sin θ0).
      g.p = p.p0 + Eigen::Vector2d(g.dp.y() - p.dir0.y(), p.dir0.x() - g.dp.x()) / p.curvature;
      break;
  }
  return g;
}

namespace {
// A speed sample: σ, the bounds on its right (and on its left at piece boundaries) and
// x = σ̇², first its limit, then planned.
struct Node {
  double sigma = 0.0;
  double x = 0.0;
  Bounds right;
  double v = 0.0;  // √x, once planned
  int left = -1;   // index of the left-hand bounds, at piece boundaries
  std::size_t piece = 0;  // the piece starting at the sample or holding it
  bool rest = false;
};

// With a jerk limit the acceleration steps from one sample to the next, so a step must take
// at most this long (s) where the limit ramps the acceleration and on the step where the
// ramp ends: the steps then stay small over any window of a few of them. Longer steps are
// split as the passes plan them, so no pass is run twice; where the speed rides a limit
// curve the jerk is not bounded and the grid stays as it is.
constexpr double kJerkStep = 0.01;
// At most this many samples are added inside one interval of the grid.
constexpr int kMaxSplits = 64;
// Changes of σ̈ below this are no change (for splitting).
constexpr double kSteady = 1e-6;
// What splitting an interval did last: no part fitted (or a trial showed no ramp), the last
// part, or a part after which the ramp goes on.
enum class Part { None, Last, More };

// The acceleration a > 0 from speed v over ds as the jerk limit shapes it: no more than
// still closes a speed gap (to a curve whose own slope is `slope`) by the interval's end,
// a² = 2 J gap, and no more than a_prev + J × the step's duration (jerkLimited). The step's
// end speed and duration at a serve both, and jerkLimited too when the first does not bind.
// inv_2ds = 1 / (2 ds), computed while the step's speeds are still being planned.
double shapeStep(double jerk, double v, double ds, double inv_2ds, double a, double a_prev, double gap,
                 double slope) {
  const double w = std::sqrt(std::max(0.0, v * v + 2.0 * a * ds));
  const double sum = v + w;
  const double t = sum > 0.0 ? 2.0 * ds / sum : kInf;
  const double jt = jerk * std::min(t, 1.0);
  // The easing bound slope − jt + √(jt² + 2 J gap) is below a exactly when the root is
  // below a − slope + jt: squared, that needs no square root where it does not bind.
  const double root2 = jt * jt + 2.0 * jerk * std::max(0.0, gap), rhs = a - slope + jt;
  if (rhs > 0.0 && root2 < rhs * rhs) {
    const double eased = slope - jt + std::sqrt(root2);
    if (eased < a) {
      const double w_e = std::sqrt(std::max(0.0, v * v + 2.0 * eased * ds));
      const double t_e = v + w_e > 0.0 ? 2.0 * ds / (v + w_e) : kInf;
      return jerkLimited(v, ds, inv_2ds, a_prev, jerk, eased, w_e, t_e, 1.0 / kJerkStep);
    }
  }
  return jerkLimited(v, ds, inv_2ds, a_prev, jerk, a, w, t, 1.0 / kJerkStep);
}

// Where a step from speed v should end so that it lasts about kJerkStep at the most the
// jerk limit lets the acceleration rise after a_prev: the distance covered, or 0 for none.
double splitDistance(double v, double a_prev, double jerk) {
  const double a_step = a_prev + jerk * kJerkStep;
  return std::max(0.0, v * kJerkStep + 0.5 * a_step * kJerkStep * kJerkStep);
}
}  // namespace

void PathTrajectory::timeOptimal(const PathLimits& limits, const PathOptions& options) {
  // Samples of σ: each piece evenly, its ends included, so that every station is a sample.
  // Bounds on either side of each sample: an interval is checked with the right-hand
  // bounds at its start and the left-hand ones at its end, so that curvature or heading
  // changes at piece boundaries count for the pieces they belong to. The samples are made
  // from the end as the backward pass reaches them, so that only its output is stored.
  const double spacing = std::max(options.sample_spacing, total_sigma_ / options.max_samples);
  std::vector<int> intervals(pieces_.size());
  std::size_t grid_size = 1;
  for (std::size_t p = 0; p < pieces_.size(); ++p) {
    intervals[p] = std::max(kMinIntervals, static_cast<int>(std::ceil(pieces_[p].length / spacing)));
    grid_size += static_cast<std::size_t>(intervals[p]);
  }
  // Each piece's heading interval, so that samples inside a piece skip geometryAt's searches
  // (it is the one geometryAt finds wherever σ lies inside both; elsewhere it is searched).
  const bool known_intervals = station_sigma_.size() >= 2;
  std::vector<std::size_t> piece_heading(pieces_.size(), 0);
  if (known_intervals)
    for (std::size_t p = 0; p < pieces_.size(); ++p)
      piece_heading[p] = headingInterval(pieces_[p].sigma0 + 0.5 * pieces_[p].length, false);
  const auto insideGeometry = [&](double sigma, std::size_t piece) {
    const std::size_t k = piece_heading[piece];
    const double end = piece + 1 < pieces_.size() ? pieces_[piece + 1].sigma0 : total_sigma_;
    if (known_intervals && sigma >= pieces_[piece].sigma0 && sigma < end && sigma >= station_sigma_[k] &&
        sigma < station_sigma_[k + 1])
      return derivativesAt(sigma, pieces_[piece], k);
    return geometryAt(sigma);
  };
  std::vector<Bounds> left_bounds;
  left_bounds.reserve(pieces_.size() + 1);
  // Stations sit on piece boundaries, so a rest is a boundary sample at a stopping station.
  const auto stopsAtSigma = [&](double sigma) {
    for (auto it = std::lower_bound(station_sigma_.begin(), station_sigma_.end(), sigma);
         it != station_sigma_.end() && *it == sigma; ++it)
      if (station_stops_[static_cast<std::size_t>(it - station_sigma_.begin())]) return true;
    return false;
  };
  // A sample at σ, at the start of `piece` (boundary) or inside it.
  const auto sample = [&](double sigma, bool boundary, std::size_t piece) {
    Node n;
    n.sigma = sigma;
    n.piece = piece;
    if (boundary) {
      n.right = boundsAt(geometryAt(sigma), limits);
      n.left = static_cast<int>(left_bounds.size());
      left_bounds.push_back(boundsAt(geometryAt(sigma, true), limits));
      n.right.x_max = std::min(n.right.x_max, left_bounds.back().x_max);
      n.rest = sigma <= 0.0 || sigma >= total_sigma_ || stopsAtSigma(sigma);
    } else {
      n.right = boundsAt(insideGeometry(sigma, piece), limits);
    }
    n.x = n.rest ? 0.0 : n.right.x_max;
    return n;
  };

  const double jerk = limits.max_jerk;
  const auto leftOf = [&](const Node& n) -> const Bounds& { return n.left < 0 ? n.right : left_bounds[n.left]; };

  // Backward pass: every sample slow enough to brake into what follows. Its braking (−σ̈)
  // per step, for the jerk limit; the samples from the end, split where needed.
  std::vector<Node> back;
  back.reserve((jerk > 0.0 ? 3 : 1) * grid_size);
  back.push_back(sample(total_sigma_, true, pieces_.empty() ? 0 : pieces_.size() - 1));
  back.back().rest = true;
  back.back().x = back.back().v = 0.0;
  double back_prev = 0.0;
  // The step from the last sample in `back` to `to`: sets to.x, returns the braking;
  // `shaped` tells whether the jerk limit lowered it (a ramp, not a limit curve).
  bool shaped = false;
  const auto brake = [&](const Node& to, double& x) {
    shaped = false;
    const Node& next = back.back();
    const double ds = next.sigma - to.sigma;
    // Multiplying by it keeps divisions off the chain of steps, each waiting for the last.
    const double inv_2ds = 0.5 / ds;
    const double end_lower = leftOf(next).lower(next.x);
    double xi = std::min(to.x, next.x - 2.0 * ds * std::max(end_lower, to.right.lower(next.x)));
    xi = std::min(to.x, next.x - 2.0 * ds * std::max(end_lower, to.right.lower(std::max(0.0, xi))));
    xi = std::max(0.0, xi);
    double braking = (xi - next.x) * inv_2ds;
    if (jerk > 0.0 && braking > 0.0) {
      // Ease into the braking (seen backwards: ease out of it into the limit curve).
      const double slope = (to.right.x_max - next.right.x_max) * inv_2ds;
      const double unshaped = braking;
      braking = shapeStep(jerk, next.v, ds, inv_2ds, braking, back_prev, std::sqrt(to.right.x_max) - next.v, slope);
      xi = std::clamp(next.x + 2.0 * ds * braking, 0.0, xi);
      braking = (xi - next.x) * inv_2ds;
      shaped = braking < unshaped - kSteady;
    }
    x = xi;
    return braking;
  };
  // Braking only: where the speed rises the forward pass sets the acceleration, so a
  // braking ramp starts from zero (a rising step here would only hold the next one down).
  // A ramp is split up to the step after it, where the braking settles at a limit.
  bool back_ramp = false;
  const auto pushBack = [&](const Node& n, double x, double braking) {
    back.push_back(n);
    back.back().x = x;
    back.back().v = std::sqrt(x);
    const double settled = n.rest ? 0.0 : std::max(0.0, braking);
    back_ramp = shaped;
    back_prev = settled;
  };
  // One part of an interval split up to `target` in piece p: whether one fitted and whether
  // the braking still ramps after it. A trial part that shows no ramp is left out.
  const auto backPart = [&](const Node& target, std::size_t p, bool trial) {
    const double d = splitDistance(back.back().v, back_prev, jerk);
    if (!(d > 1e-9 && d < back.back().sigma - target.sigma - 1e-9)) return Part::None;
    const Node mid = sample(back.back().sigma - d, false, p);
    double x_mid = 0.0;
    const double b = brake(mid, x_mid);
    if (trial && !shaped && !(back_ramp && std::abs(std::max(0.0, b) - back_prev) > kSteady)) return Part::None;
    const bool settling = !shaped && back_ramp;
    pushBack(mid, x_mid, b);
    return shaped || settling ? Part::More : Part::Last;
  };
  for (std::size_t p = pieces_.size(); p-- > 0;) {
    for (int j = intervals[p]; j-- > 0;) {
      const Node target = sample(pieces_[p].sigma0 + pieces_[p].length * j / intervals[p], j == 0, p);
      double x = 0.0;
      // Inside a ramp a long interval is nearly always split, so its first part is tried
      // before the step across it, which is then only needed where the ramp has ended.
      Part part = jerk > 0.0 && back_ramp ? backPart(target, p, true) : Part::None;
      int parts = part == Part::None ? 0 : 1;
      if (part == Part::None) {
        const double braking = brake(target, x);
        const bool ramp = shaped || (back_ramp && std::abs(std::max(0.0, braking) - back_prev) > kSteady);
        const bool split = ramp && stepTime(back.back().v, braking, back.back().sigma - target.sigma) > kJerkStep;
        if (!split) {
          pushBack(target, x, braking);
          continue;
        }
        part = Part::More;
      }
      // A long step while the braking ramps: samples about kJerkStep apart, until the
      // braking settles or the interval is done.
      while (part == Part::More && parts++ < kMaxSplits) part = backPart(target, p, false);
      const double b_last = brake(target, x);
      pushBack(target, x, b_last);
    }
  }
  back.back().rest = true;  // the start

  // Forward pass: accelerate as hard as allowed, never above the backward pass, split where
  // a long step changes the acceleration. Each step's σ̈ is stored as it is taken.
  sigma_.clear();
  speed_.clear();
  accel_.clear();
  sigma_.reserve(back.size() + back.size() / 2);
  speed_.reserve(sigma_.capacity());
  accel_.reserve(sigma_.capacity());
  sigma_.push_back(back.back().sigma);
  speed_.push_back(back.back().v);
  Node cur = back.back();
  double accel_prev = 0.0;
  // The step from cur to `to` under the cap (cap_v its square root): returns x there and
  // the acceleration.
  const auto accelerate = [&](const Node& to, double cap, double cap_v, double cap_slope, double& accel) {
    const double ds = to.sigma - cur.sigma;
    const double inv_2ds = 0.5 / ds;
    const double start_upper = cur.right.upper(cur.x);
    const double predicted = std::max(0.0, cur.x + 2.0 * ds * start_upper);
    const double up = std::min(start_upper, leftOf(to).upper(predicted));
    double next = std::clamp(cur.x + 2.0 * ds * up, 0.0, cap);
    accel = (next - cur.x) * inv_2ds;
    shaped = false;
    if (jerk > 0.0 && accel > 0.0) {
      const double unshaped = accel;
      accel = shapeStep(jerk, cur.v, ds, inv_2ds, accel, accel_prev, cap_v - cur.v, cap_slope);
      next = std::clamp(cur.x + 2.0 * ds * accel, 0.0, next);
      accel = (next - cur.x) * inv_2ds;
      shaped = accel < unshaped - kSteady;
    }
    return next;
  };
  bool accel_ramp = false;
  const auto advance = [&](const Node& to, double x, double accel) {
    cur = to;
    cur.x = x;
    cur.v = std::sqrt(x);
    sigma_.push_back(cur.sigma);
    speed_.push_back(cur.v);
    accel_.push_back(accel);
    const double settled = cur.rest ? 0.0 : accel;
    accel_ramp = shaped;
    accel_prev = settled;
  };
  // One part of the interval (a, b) split from cur, as backPart. The interval lies in a's
  // piece; the backward pass brakes at a constant rate over it: its cap in between.
  const auto forwardPart = [&](const Node& a, const Node& b, double cap_slope, bool trial) {
    const double d = splitDistance(cur.v, accel_prev, jerk);
    if (!(d > 1e-9 && d < b.sigma - cur.sigma - 1e-9)) return Part::None;
    const Node mid = sample(cur.sigma + d, false, a.piece);
    const double cap = std::min(std::max(0.0, a.x + 2.0 * cap_slope * (mid.sigma - a.sigma)), mid.x);
    double a_mid = 0.0;
    const double x_mid = accelerate(mid, cap, std::sqrt(cap), cap_slope, a_mid);
    if (trial && !shaped && !(accel_ramp && std::abs(a_mid - accel_prev) > kSteady)) return Part::None;
    const bool settling = !shaped && accel_ramp;
    advance(mid, x_mid, a_mid);
    return shaped || settling ? Part::More : Part::Last;
  };
  for (std::size_t i = back.size() - 1; i-- > 0;) {
    const Node& a = back[i + 1];
    const Node& b = back[i];
    const double cap_slope = (b.x - a.x) / (2.0 * (b.sigma - a.sigma));  // constant braking in between
    double accel = 0.0;
    Part part = jerk > 0.0 && accel_ramp ? forwardPart(a, b, cap_slope, true) : Part::None;
    int parts = part == Part::None ? 0 : 1;
    if (part == Part::None) {
      const double x_end = accelerate(b, b.x, b.v, cap_slope, accel);
      const bool ramp = shaped || (accel_ramp && std::abs(accel - accel_prev) > kSteady);
      const bool split = ramp && stepTime(cur.v, accel, b.sigma - cur.sigma) > kJerkStep;
      if (!split) {
        advance(b, x_end, accel);
        continue;
      }
      part = Part::More;
    }
    while (part == Part::More && parts++ < kMaxSplits) part = forwardPart(a, b, cap_slope, false);
    const double x_last = accelerate(b, b.x, b.v, cap_slope, accel);
    advance(b, x_last, accel);
  }
  accel_.push_back(0.0);

  // Time at each sample, constant σ̈ in between.
  const std::size_t count = sigma_.size();
  time_.assign(count, 0.0);
  for (std::size_t i = 0; i + 1 < count; ++i)
    time_[i + 1] = time_[i] + 2.0 * (sigma_[i + 1] - sigma_[i]) / std::max(speed_[i] + speed_[i + 1], 1e-12);

  duration_ = time_.back();
  station_times_.resize(station_sigma_.size());
  for (std::size_t k = 0; k < station_sigma_.size(); ++k) {
    const std::size_t i = static_cast<std::size_t>(
        std::lower_bound(sigma_.begin(), sigma_.end(), station_sigma_[k]) - sigma_.begin());
    station_times_[k] = time_[std::min(i, time_.size() - 1)];
  }
}

void PathTrajectory::timed(const std::vector<PathWaypoint>& waypoints, const PathLimits& limits) {
  const std::size_t n = waypoints.size();
  station_times_.assign(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k) station_times_[k + 1] = waypoints[k].time;
  duration_ = station_times_.back();
  // σ(t): monotone cubic Hermite through the stations, at rest at both ends and at rests.
  std::vector<double> secant(n);
  for (std::size_t k = 0; k < n; ++k)
    secant[k] = (station_sigma_[k + 1] - station_sigma_[k]) / (station_times_[k + 1] - station_times_[k]);
  sigma_rate_.assign(n + 1, 0.0);
  for (std::size_t v = 1; v < n; ++v)
    if (!station_stops_[v]) sigma_rate_[v] = monotoneSlope(secant[v - 1], secant[v]);

  // Check the limits densely over each segment; the first one over is named.
  const double tol = 1e-6;
  const AxisLimits* axis[3] = {&limits.axes.linear, &limits.axes.linear, &limits.axes.angular};
  const char* axis_name[3] = {"linear (body x)", "linear (body y)", "angular"};
  const char* unit_v[3] = {"m/s", "m/s", "rad/s"};
  const char* unit_a[3] = {"m/s²", "m/s²", "rad/s²"};
  for (std::size_t k = 0; k < n; ++k) {
    const double t0 = station_times_[k], h = station_times_[k + 1] - t0;
    const int samples = std::max(16, static_cast<int>(std::ceil(h / 0.005)));
    for (int j = 0; j <= samples; ++j) {
      const double tau = h * j / samples;
      const Hermite s = hermite(station_sigma_[k], station_sigma_[k + 1], sigma_rate_[k], sigma_rate_[k + 1], h, tau);
      // Stay inside this segment's pieces at its ends.
      const double sigma = std::clamp(s.value, station_sigma_[k], station_sigma_[k + 1]);
      const Geometry g = geometryAt(sigma, j == samples);
      const AxisRates r = axisRates(g);
      std::string broken;
      for (int a = 0; a < 3 && broken.empty(); ++a) {
        const double v = r.u[a] * s.slope;
        const double acc = r.u[a] * s.curvature + r.c[a] * s.slope * s.slope;
        const bool speeding_up = v == 0.0 || acc * v > 0.0;
        const double acc_limit = speeding_up ? axis[a]->max_acceleration : axis[a]->max_deceleration;
        if (std::abs(v) > axis[a]->max_velocity * (1.0 + tol))
          broken = std::string(axis_name[a]) + " velocity " + formatNumber(std::abs(v)) + " > " +
                   formatNumber(axis[a]->max_velocity) + " " + unit_v[a];
        else if (std::abs(acc) > acc_limit * (1.0 + tol))
          broken = std::string(axis_name[a]) + (speeding_up ? " acceleration " : " deceleration ") +
                   formatNumber(std::abs(acc)) + " > " + formatNumber(acc_limit) + " " + unit_a[a];
      }
      const double lateral = lateralFactor(g) * s.slope * s.slope;
      if (broken.empty() && lateral > limits.max_lateral_acceleration * (1.0 + tol))
        broken = "lateral acceleration " + formatNumber(lateral) + " > " +
                 formatNumber(limits.max_lateral_acceleration) + " m/s²";
      if (!broken.empty())
        throw std::invalid_argument("path: timed segment " + std::to_string(k) + " (to waypoint " +
                                    std::to_string(k) + " at " + formatNumber(station_times_[k + 1]) +
                                    " s) is too fast: " + broken + " at t = " + formatNumber(t0 + tau) + " s");
    }
  }
}

double PathTrajectory::sigmaAt(double t, double& rate, double& accel) const {
  t = std::clamp(t, 0.0, duration_);
  rate = accel = 0.0;
  if (t >= duration_) return total_sigma_;
  if (is_timed_) {
    const auto it = std::upper_bound(station_times_.begin(), station_times_.end(), t);
    const std::size_t k = std::min<std::size_t>(std::max<std::ptrdiff_t>(0, it - station_times_.begin() - 1),
                                                station_times_.size() - 2);
    const double t0 = station_times_[k];
    const Hermite s = hermite(station_sigma_[k], station_sigma_[k + 1], sigma_rate_[k], sigma_rate_[k + 1],
                              station_times_[k + 1] - t0, t - t0);
    rate = std::max(0.0, s.slope);
    accel = s.curvature;
    return std::clamp(s.value, station_sigma_[k], station_sigma_[k + 1]);
  }
  const auto it = std::upper_bound(time_.begin(), time_.end(), t);
  const std::size_t i = std::min<std::size_t>(std::max<std::ptrdiff_t>(0, it - time_.begin() - 1), time_.size() - 2);
  const double tau = t - time_[i];
  accel = accel_[i];
  rate = std::max(0.0, speed_[i] + accel * tau);
  return std::clamp(sigma_[i] + speed_[i] * tau + 0.5 * accel * tau * tau, sigma_[i], sigma_[i + 1]);
}

double PathTrajectory::progress(double t) const {
  double rate = 0.0, accel = 0.0;
  return total_sigma_ > 0.0 ? sigmaAt(t, rate, accel) / total_sigma_ : (t >= duration_ ? 1.0 : 0.0);
}

PathTrajectory::Sample PathTrajectory::at(double t) const {
  double rate = 0.0, accel = 0.0;
  const double sigma = sigmaAt(t, rate, accel);
  const Geometry g = geometryAt(sigma);
  Sample out;
  out.pose.x = g.p.x();
  out.pose.y = g.p.y();
  out.pose.yaw = wrapAngle(g.yaw);
  out.velocity.vx = g.dp.x() * rate;
  out.velocity.vy = g.dp.y() * rate;
  out.velocity.wz = g.dyaw * rate;
  out.acceleration.vx = g.dp.x() * accel + g.ddp.x() * rate * rate;
  out.acceleration.vy = g.dp.y() * accel + g.ddp.y() * rate * rate;
  out.acceleration.wz = g.dyaw * accel + g.ddyaw * rate * rate;
  return out;
}

}  // namespace omni_control
