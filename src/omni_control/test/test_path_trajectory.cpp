#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "omni_control/path_trajectory.hpp"
#include "omni_control/trajectory.hpp"

using namespace omni_control;

namespace {
constexpr double kDeg = M_PI / 180.0;

std::vector<PathWaypoint> waypoints(std::initializer_list<Pose2D> poses) {
  std::vector<PathWaypoint> out;
  for (const Pose2D& p : poses) out.push_back({p, 0.0});
  return out;
}

// Lower bound on the time of a rest-to-rest run: the length at the top speed plus what the
// ramps from and to rest add at the limits (exact when the run reaches the top speed).
double restToRestBound(double length, double speed, const AxisLimits& l) {
  return length / speed + speed / (2.0 * l.max_acceleration) + speed / (2.0 * l.max_deceleration);
}

// Polyline of a circle of radius r around (cx, cy), starting at its rightmost point,
// counter-clockwise, closed, heading fixed.
std::vector<PathWaypoint> circle(double cx, double cy, double r, int points, double yaw = 0.0) {
  std::vector<PathWaypoint> out;
  for (int i = 1; i <= points; ++i) {
    const double a = 2.0 * M_PI * i / points;
    out.push_back({{cx + r * std::cos(a), cy + r * std::sin(a), yaw}, 0.0});
  }
  return out;
}

// Figure-8 of width w and height h through the origin: x = w/2 sin u, y = h/2 sin 2u.
std::vector<PathWaypoint> figureEight(double w, double h, int points) {
  std::vector<PathWaypoint> out;
  for (int i = 1; i <= points; ++i) {
    const double u = 2.0 * M_PI * i / points;
    out.push_back({{0.5 * w * std::sin(u), 0.5 * h * std::sin(2.0 * u), 0.0}, 0.0});
  }
  return out;
}

struct Peaks {
  double body_velocity = 0.0;   // max over both axes of |v| / limit
  double body_accel = 0.0;      // max over both axes of |a| / its limit (speeding up or slowing down)
  double angular_velocity = 0.0;
  double angular_accel = 0.0;
  double lateral = 0.0;         // of the limit
  double pose_step = 0.0;       // largest position change in one step (m)
  double velocity_step = 0.0;   // largest world velocity change in one step (m/s)
  double yaw_step = 0.0;
};

// Samples densely and measures everything against the limits; the accelerations by finite
// differences of the body-frame velocity, which is what the base controller ramps.
Peaks measure(const PathTrajectory& traj, const PathLimits& limits, double dt = 1e-3) {
  Peaks p;
  const AxisLimits& lin = limits.axes.linear;
  const AxisLimits& ang = limits.axes.angular;
  auto body = [](const PathTrajectory::Sample& s) {
    const double c = std::cos(s.pose.yaw), sn = std::sin(s.pose.yaw);
    return Eigen::Vector2d(c * s.velocity.vx + sn * s.velocity.vy, -sn * s.velocity.vx + c * s.velocity.vy);
  };
  auto accelRatio = [](double v0, double v1, double dt, const AxisLimits& l) {
    const double a = std::abs(v1 - v0) / dt;
    return a / (std::abs(v1) > std::abs(v0) ? l.max_acceleration : l.max_deceleration);
  };
  PathTrajectory::Sample last = traj.at(0.0);
  Eigen::Vector2d last_body = body(last);
  const int steps = static_cast<int>(std::ceil(traj.duration() / dt));
  for (int i = 1; i <= steps; ++i) {
    const auto s = traj.at(std::min(i * dt, traj.duration()));
    const Eigen::Vector2d b = body(s);
    for (int j = 0; j < 2; ++j) {
      p.body_velocity = std::max(p.body_velocity, std::abs(b[j]) / lin.max_velocity);
      p.body_accel = std::max(p.body_accel, accelRatio(last_body[j], b[j], dt, lin));
    }
    p.angular_velocity = std::max(p.angular_velocity, std::abs(s.velocity.wz) / ang.max_velocity);
    p.angular_accel = std::max(p.angular_accel, accelRatio(last.velocity.wz, s.velocity.wz, dt, ang));
    const Eigen::Vector2d v(s.velocity.vx, s.velocity.vy), a(s.acceleration.vx, s.acceleration.vy);
    if (v.norm() > 1e-6)
      p.lateral = std::max(p.lateral, std::abs(v.x() * a.y() - v.y() * a.x()) / v.norm() /
                                          limits.max_lateral_acceleration);
    p.pose_step = std::max(p.pose_step, std::hypot(s.pose.x - last.pose.x, s.pose.y - last.pose.y));
    p.yaw_step = std::max(p.yaw_step, std::abs(wrapAngle(s.pose.yaw - last.pose.yaw)));
    p.velocity_step = std::max(p.velocity_step, std::hypot(s.velocity.vx - last.velocity.vx,
                                                           s.velocity.vy - last.velocity.vy));
    last = s;
    last_body = b;
  }
  return p;
}

// Every limit holds within a small tolerance, and pose and velocity are continuous (a step
// of dt moves no further than the top speeds allow, the velocity no more than the top
// accelerations allow).
void expectWithinLimits(const PathTrajectory& traj, const PathLimits& limits, double dt = 1e-3) {
  const Peaks p = measure(traj, limits, dt);
  const double tol = 0.02;
  EXPECT_LE(p.body_velocity, 1.0 + 1e-3);
  EXPECT_LE(p.body_accel, 1.0 + tol);
  EXPECT_LE(p.angular_velocity, 1.0 + 1e-3);
  EXPECT_LE(p.angular_accel, 1.0 + tol);
  EXPECT_LE(p.lateral, 1.0 + tol);
  const AxisLimits& lin = limits.axes.linear;
  const double top_accel = std::max(lin.max_acceleration, lin.max_deceleration);
  EXPECT_LE(p.pose_step, std::sqrt(2.0) * lin.max_velocity * dt * (1.0 + 1e-3));
  EXPECT_LE(p.yaw_step, limits.axes.angular.max_velocity * dt * (1.0 + 1e-3));
  EXPECT_LE(p.velocity_step, std::sqrt(2.0) * top_accel * dt * (1.0 + tol) + 1e-6);
}

double speedAt(const PathTrajectory& traj, double t) {
  const auto s = traj.at(t);
  return std::hypot(s.velocity.vx, s.velocity.vy);
}

double closestApproach(const PathTrajectory& traj, double x, double y, double dt = 1e-3) {
  double best = 1e9;
  for (double t = 0.0; t <= traj.duration(); t += dt) {
    const auto s = traj.at(t);
    best = std::min(best, std::hypot(s.pose.x - x, s.pose.y - y));
  }
  return best;
}
}  // namespace

TEST(PathTrajectory, StraightTwoPointPathMatchesLineTrajectory) {
  PathLimits limits;
  const Pose2D start{0.0, 1.2, 0.0};
  // Pure translation, 2:1 in y, as LineTrajectory's seed run; then with a turn on the way.
  for (const Pose2D goal : {Pose2D{0.4, 2.0, 0.0}, Pose2D{1.5, 0.2, 0.0}, Pose2D{1.0, 1.2, 0.5}}) {
    const LineTrajectory line(start, goal, limits.axes);
    const PathTrajectory path(start, waypoints({goal}), limits);
    EXPECT_NEAR(path.length(), line.length(), 1e-9);
    // Within 2 % for a pure translation; with a turn the path may be faster, since its
    // speed limit follows the heading of the moment instead of the worst one on the way.
    EXPECT_NEAR(path.duration(), line.duration(), (goal.yaw == 0.0 ? 0.02 : 0.05) * line.duration())
        << "goal " << goal.x << ", " << goal.y << ", " << goal.yaw;
    const auto end = path.at(path.duration());
    EXPECT_NEAR(end.pose.x, goal.x, 1e-9);
    EXPECT_NEAR(end.pose.y, goal.y, 1e-9);
    EXPECT_NEAR(wrapAngle(end.pose.yaw - goal.yaw), 0.0, 1e-9);
    EXPECT_EQ(end.velocity.vx, 0.0);
    EXPECT_EQ(end.velocity.wz, 0.0);
    expectWithinLimits(path, limits);
  }
}

TEST(PathTrajectory, StraightLineIsNearTimeOptimal) {
  PathLimits limits;
  const PathTrajectory path({0.0, 0.0, 0.0}, waypoints({{0.8, 0.0, 0.0}, {2.0, 0.0, 0.0}}), limits);
  EXPECT_FALSE(path.stopsAt(0));  // straight through
  EXPECT_TRUE(path.stopsAt(1));
  const double bound = restToRestBound(2.0, limits.axes.linear.max_velocity, limits.axes.linear);
  const double ratio = path.duration() / bound;
  RecordProperty("duration_over_bound", std::to_string(ratio));
  std::printf("line 2 m: %.3f s, bound %.3f s, ratio %.3f\n", path.duration(), bound, ratio);
  EXPECT_LE(path.duration(), 1.15 * bound + 0.05);
  EXPECT_GE(path.duration(), bound - 1e-3);
  expectWithinLimits(path, limits);
}

TEST(PathTrajectory, SquareStopsAtItsCornersNearTimeOptimally) {
  PathLimits limits;
  const auto square = waypoints({{1.0, 0.0, 0.0}, {1.0, 1.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 0.0}});
  const PathTrajectory path({0.0, 0.0, 0.0}, square, limits);
  EXPECT_NEAR(path.length(), 4.0, 1e-9);
  for (std::size_t i = 0; i < square.size(); ++i) {
    EXPECT_TRUE(path.stopsAt(i));
    const auto s = path.at(path.waypointTime(i));
    EXPECT_NEAR(s.pose.x, square[i].pose.x, 1e-9);
    EXPECT_NEAR(s.pose.y, square[i].pose.y, 1e-9);
    EXPECT_LT(std::hypot(s.velocity.vx, s.velocity.vy), 1e-9);
  }
  const double bound = 4.0 * restToRestBound(1.0, limits.axes.linear.max_velocity, limits.axes.linear);
  const double ratio = path.duration() / bound;
  std::printf("square 1 m, corners stopped: %.3f s, bound %.3f s, ratio %.3f\n", path.duration(), bound, ratio);
  EXPECT_LE(path.duration(), 1.15 * bound + 0.05 * 4);
  expectWithinLimits(path, limits);
}

TEST(PathTrajectory, BlendedCornersStayWithinToleranceWithoutStopping) {
  PathLimits limits;
  PathOptions options;
  options.corner_tolerance = 0.05;
  const auto square = waypoints({{1.0, 0.0, 0.0}, {1.0, 1.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 0.0}});
  const PathTrajectory stopped({0.0, 0.0, 0.0}, square, limits);
  const PathTrajectory blended({0.0, 0.0, 0.0}, square, limits, options);
  EXPECT_LT(blended.duration(), stopped.duration());
  EXPECT_LT(blended.length(), 4.0);
  for (std::size_t i = 0; i + 1 < square.size(); ++i) {
    EXPECT_FALSE(blended.stopsAt(i));
    const double gap = closestApproach(blended, square[i].pose.x, square[i].pose.y);
    EXPECT_LE(gap, options.corner_tolerance + 1e-6) << "corner " << i;
    EXPECT_GT(gap, 0.5 * options.corner_tolerance) << "corner " << i;  // the corner is cut
    EXPECT_GT(speedAt(blended, blended.waypointTime(i)), 0.1) << "corner " << i;
    const auto s = blended.at(blended.waypointTime(i));
    EXPECT_NEAR(std::hypot(s.pose.x - square[i].pose.x, s.pose.y - square[i].pose.y), gap, 1e-3);
  }
  expectWithinLimits(blended, limits);
}

TEST(PathTrajectory, GentlePolylineCircleIsFollowedWithoutStopping) {
  PathLimits limits;
  // The robot starts on the circle; 72 points, 5° apart: gentle turns, not corners.
  const auto points = circle(0.0, 0.0, 0.4, 72);
  const PathTrajectory path({0.4, 0.0, 0.0}, points, limits);
  for (std::size_t i = 0; i + 1 < points.size(); ++i) EXPECT_FALSE(path.stopsAt(i));
  EXPECT_NEAR(path.length(), 2.0 * M_PI * 0.4, 0.01);
  double min_speed = 1e9, max_radius_error = 0.0;
  for (double t = 1.5; t < path.duration() - 1.5; t += 1e-3) {
    const auto s = path.at(t);
    min_speed = std::min(min_speed, speedAt(path, t));
    max_radius_error = std::max(max_radius_error, std::abs(std::hypot(s.pose.x, s.pose.y) - 0.4));
  }
  EXPECT_GT(min_speed, 0.3);
  EXPECT_LT(max_radius_error, 1e-3);
  // The lateral bound sets the speed: √(0.5 · 0.4) = 0.447 m/s, below what the axes allow
  // along the diagonals (0.509 m/s), above it along the axes (0.36 m/s).
  const Peaks p = measure(path, limits);
  EXPECT_GT(p.lateral, 0.95);
  const double bound = restToRestBound(path.length(), limits.axes.linear.max_velocity, limits.axes.linear);
  std::printf("circle r=0.4 (72 points): %.3f s, bound %.3f s, ratio %.3f\n", path.duration(), bound,
              path.duration() / bound);
  expectWithinLimits(path, limits);
}

TEST(PathTrajectory, FigureEightWithinLimits) {
  PathLimits limits;
  // 200 points: the tightest turns (r = 0.1 m at the lobes' tops) stay below 10° a point.
  const auto points = figureEight(1.0, 0.6, 200);
  const PathTrajectory path({0.0, 0.0, 0.0}, points, limits);
  for (std::size_t i = 0; i + 1 < points.size(); ++i) EXPECT_FALSE(path.stopsAt(i));
  const double bound = restToRestBound(path.length(), limits.axes.linear.max_velocity, limits.axes.linear);
  std::printf("figure-8 1.0 x 0.6 m (200 points): %.3f s, length %.3f m, bound %.3f s, ratio %.3f\n",
              path.duration(), path.length(), bound, path.duration() / bound);
  expectWithinLimits(path, limits);
}

TEST(PathTrajectory, TurningWhileCirclingKeepsEveryBodyAxisInsideItsLimits) {
  PathLimits limits;
  // The heading follows the tangent: the body frame turns with the path.
  std::vector<PathWaypoint> points = circle(0.0, 0.0, 0.4, 72);
  for (std::size_t i = 0; i < points.size(); ++i) points[i].pose.yaw = 2.0 * M_PI * (i + 1) / 72.0 + M_PI / 2;
  const PathTrajectory path({0.4, 0.0, M_PI / 2}, points, limits);
  const Peaks p = measure(path, limits);
  EXPECT_GT(p.angular_velocity, 0.0);
  expectWithinLimits(path, limits);
  // Ends where it started, having turned once.
  const auto end = path.at(path.duration());
  EXPECT_NEAR(wrapAngle(end.pose.yaw - M_PI / 2), 0.0, 1e-9);
}

TEST(PathTrajectory, MixedPathWithHeadingChangesWithinLimits) {
  PathLimits limits;
  const auto path_points = waypoints({{0.5, 0.1, 0.3},
                                      {0.9, 0.5, 1.2},
                                      {1.0, 0.52, -2.5},  // a short move with a long turn
                                      {1.0, 0.52, 2.0},   // a turn in place
                                      {0.3, 1.0, 2.2},
                                      {0.32, 1.2, 0.0},
                                      {-0.2, 1.1, -0.4}});
  for (double tolerance : {0.0, 0.03}) {
    PathOptions options;
    options.corner_tolerance = tolerance;
    const PathTrajectory path({0.0, 0.0, 0.0}, path_points, limits, options);
    EXPECT_TRUE(path.stopsAt(2));
    EXPECT_TRUE(path.stopsAt(3));
    for (std::size_t i = 0; i < path_points.size(); ++i) {
      const auto s = path.at(path.waypointTime(i));
      const double off = std::hypot(s.pose.x - path_points[i].pose.x, s.pose.y - path_points[i].pose.y);
      EXPECT_LE(off, tolerance + 1e-9) << "waypoint " << i;
      if (path.stopsAt(i)) {
        EXPECT_NEAR(wrapAngle(s.pose.yaw - path_points[i].pose.yaw), 0.0, 1e-9);
      }
    }
    expectWithinLimits(path, limits);
  }
}

TEST(PathTrajectory, HeadingTurnsTheShortWayRound) {
  PathLimits limits;
  const PathTrajectory path({0.0, 0.0, 170.0 * kDeg}, waypoints({{1.0, 0.0, -170.0 * kDeg}}), limits);
  double max_dev = 0.0, yaw_prev = 170.0 * kDeg;
  for (double t = 0.0; t <= path.duration(); t += 1e-3) {
    const double yaw = path.at(t).pose.yaw;
    EXPECT_GE(wrapAngle(yaw - yaw_prev), -1e-12);  // monotone, increasing through π
    yaw_prev = yaw;
    max_dev = std::max(max_dev, std::abs(wrapAngle(yaw - 170.0 * kDeg)));
  }
  EXPECT_NEAR(max_dev, 20.0 * kDeg, 1e-6);
  EXPECT_NEAR(wrapAngle(path.at(path.duration()).pose.yaw + 170.0 * kDeg), 0.0, 1e-12);
}

TEST(PathTrajectory, TurnInPlace) {
  PathLimits limits;
  const PathTrajectory path({0.1, 2.0, 0.0}, waypoints({{0.1, 2.0, M_PI / 2}}), limits);
  EXPECT_EQ(path.length(), 0.0);
  EXPECT_GT(path.duration(), 0.0);
  // As fast as the angular trapezoid.
  const TrapezoidProfile turn(M_PI / 2, limits.axes.angular);
  EXPECT_NEAR(path.duration(), turn.duration(), 0.02 * turn.duration());
  for (double t = 0.0; t <= path.duration(); t += 0.01) {
    EXPECT_EQ(path.at(t).pose.x, 0.1);
    EXPECT_EQ(path.at(t).velocity.vx, 0.0);
  }
  EXPECT_NEAR(path.at(path.duration()).pose.yaw, M_PI / 2, 1e-12);
  expectWithinLimits(path, limits);
}

TEST(PathTrajectory, ClampsTimeAndEndsAtRest) {
  PathLimits limits;
  const PathTrajectory path({0.0, 0.0, 0.0}, waypoints({{0.5, 0.5, 1.0}, {1.0, 0.0, 0.0}}), limits);
  const auto before = path.at(-1.0), after = path.at(path.duration() + 5.0);
  EXPECT_EQ(before.pose.x, 0.0);
  EXPECT_EQ(before.velocity.vx, 0.0);
  EXPECT_NEAR(after.pose.x, 1.0, 1e-9);
  EXPECT_NEAR(after.pose.y, 0.0, 1e-9);
  EXPECT_EQ(after.velocity.vx, 0.0);
  EXPECT_EQ(after.velocity.vy, 0.0);
  EXPECT_EQ(after.velocity.wz, 0.0);
  EXPECT_EQ(after.acceleration.vx, 0.0);
}

TEST(PathTrajectory, LateralLimitSlowsCurves) {
  PathLimits limits;
  const auto points = circle(0.0, 0.0, 0.4, 72);
  const PathTrajectory normal({0.4, 0.0, 0.0}, points, limits);
  limits.max_lateral_acceleration = 0.1;
  const PathTrajectory gentle({0.4, 0.0, 0.0}, points, limits);
  EXPECT_GT(gentle.duration(), 1.5 * normal.duration());
  const double mid = 0.5 * gentle.duration();
  EXPECT_NEAR(speedAt(gentle, mid), std::sqrt(0.1 * 0.4), 0.01);
  expectWithinLimits(gentle, limits);
}

TEST(PathTrajectory, JerkLimitSmoothsTheSpeedProfile) {
  PathLimits limits;
  const auto square = waypoints({{1.0, 0.0, 0.0}, {1.0, 1.0, 0.0}, {0.0, 1.0, 0.0}});
  const PathTrajectory sharp({0.0, 0.0, 0.0}, square, limits);
  limits.max_jerk = 3.0;
  const PathTrajectory smooth({0.0, 0.0, 0.0}, square, limits);
  EXPECT_GT(smooth.duration(), sharp.duration());
  EXPECT_LT(smooth.duration(), 1.3 * sharp.duration());
  // Jerk of the along-path acceleration, over a 50 ms window.
  auto peakJerk = [](const PathTrajectory& p) {
    const double h = 0.05;
    double peak = 0.0;
    auto along = [&](double t) {
      const auto s = p.at(t);
      return std::abs(s.acceleration.vx) + std::abs(s.acceleration.vy);  // the path runs along x or y
    };
    for (double t = 0.0; t + h <= p.duration(); t += 1e-3) peak = std::max(peak, std::abs(along(t + h) - along(t)) / h);
    return peak;
  };
  EXPECT_GT(peakJerk(sharp), 5.0 * limits.max_jerk);  // a step of the full acceleration
  EXPECT_LE(peakJerk(smooth), 1.25 * limits.max_jerk);
  expectWithinLimits(smooth, limits);
}

TEST(PathTrajectory, TimedPathIsFollowedAtItsTimes) {
  PathLimits limits;
  std::vector<PathWaypoint> points = {{{0.5, 0.0, 0.0}, 3.0}, {{1.0, 0.0, 0.0}, 5.0}, {{1.0, 0.5, 0.5}, 8.0},
                                      {{1.0, 0.5, 0.5}, 9.0}};  // a dwell
  PathOptions options;
  options.timed = true;
  const PathTrajectory path({0.0, 0.0, 0.0}, points, limits, options);
  EXPECT_DOUBLE_EQ(path.duration(), 9.0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_DOUBLE_EQ(path.waypointTime(i), points[i].time);
    const auto s = path.at(points[i].time);
    EXPECT_NEAR(s.pose.x, points[i].pose.x, 1e-9) << "waypoint " << i;
    EXPECT_NEAR(s.pose.y, points[i].pose.y, 1e-9) << "waypoint " << i;
    EXPECT_NEAR(wrapAngle(s.pose.yaw - points[i].pose.yaw), 0.0, 1e-9) << "waypoint " << i;
  }
  EXPECT_FALSE(path.stopsAt(0));
  EXPECT_GT(speedAt(path, 3.0), 0.1);                    // through the first waypoint
  EXPECT_LT(speedAt(path, 5.0), 1e-12);                  // the corner is a rest
  EXPECT_LT(speedAt(path, 8.5), 1e-12);                  // dwelling
  expectWithinLimits(path, limits);
}

TEST(PathTrajectory, TimedPathOverTheLimitsIsRefusedNamingTheSegment) {
  PathLimits limits;
  PathOptions options;
  options.timed = true;
  // Segment 2 asks for 1 m in 1 s between two stopped corners, far above 0.36 m/s.
  const std::vector<PathWaypoint> points = {
      {{0.5, 0.0, 0.0}, 3.0}, {{1.0, 0.0, 0.0}, 5.0}, {{1.0, 1.0, 0.0}, 6.0}, {{1.5, 1.0, 0.0}, 9.0}};
  const std::string error = PathTrajectory::check({0.0, 0.0, 0.0}, points, limits, options);
  EXPECT_NE(error.find("timed segment 2 "), std::string::npos) << error;
  EXPECT_NE(error.find("too fast"), std::string::npos) << error;
  EXPECT_THROW(PathTrajectory({0.0, 0.0, 0.0}, points, limits, options), std::invalid_argument);
  // A quick turn in place: the angular limit.
  const std::vector<PathWaypoint> turn = {{{0.0, 0.0, 3.0}, 0.5}};
  const std::string turn_error = PathTrajectory::check({0.0, 0.0, 0.0}, turn, limits, options);
  EXPECT_NE(turn_error.find("timed segment 0 "), std::string::npos) << turn_error;
  EXPECT_NE(turn_error.find("angular"), std::string::npos) << turn_error;
  // Untimed, the same waypoints are fine: the times are not read.
  options.timed = false;
  EXPECT_EQ(PathTrajectory::check({0.0, 0.0, 0.0}, points, limits, options), "");
}

TEST(PathTrajectory, RefusesBadInput) {
  PathLimits limits;
  const Pose2D start{0.0, 0.0, 0.0};
  auto refused = [&](const std::vector<PathWaypoint>& w, const PathLimits& l, const PathOptions& o,
                     const std::string& expected, const Pose2D& from = Pose2D{}) {
    const std::string error = PathTrajectory::check(from, w, l, o);
    EXPECT_NE(error.find(expected), std::string::npos) << "got: " << error;
    EXPECT_THROW(PathTrajectory(from, w, l, o), std::invalid_argument);
  };
  const auto one = waypoints({{1.0, 0.0, 0.0}});
  refused({}, limits, {}, "no waypoints");
  refused(waypoints({{1.0, 0.0, 0.0}, {NAN, 0.0, 0.0}}), limits, {}, "waypoint 1 is not finite");
  refused(waypoints({{1.0, 0.0, INFINITY}}), limits, {}, "waypoint 0 is not finite");
  refused(one, limits, {}, "start pose is not finite", Pose2D{0.0, NAN, 0.0});
  PathOptions negative;
  negative.corner_tolerance = -0.01;
  refused(one, limits, negative, "path/corner_tolerance");
  PathOptions nan_angle;
  nan_angle.corner_angle = NAN;
  refused(one, limits, nan_angle, "path/corner_angle");
  PathLimits bad = limits;
  bad.max_lateral_acceleration = 0.0;
  refused(one, bad, {}, "path/max_lateral_acceleration");
  bad = limits;
  bad.max_jerk = -1.0;
  refused(one, bad, {}, "path/max_jerk");
  bad = limits;
  bad.axes.linear.max_velocity = NAN;
  refused(one, bad, {}, "trajectory/linear/max_velocity");
  PathOptions timed;
  timed.timed = true;
  refused({{{1.0, 0.0, 0.0}, 2.0}, {{2.0, 0.0, 0.0}, 2.0}}, limits, timed, "waypoint 1 time");
  refused({{{1.0, 0.0, 0.0}, 0.0}}, limits, timed, "waypoint 0 time");
  refused({{{1.0, 0.0, 0.0}, NAN}}, limits, timed, "waypoint 0 time");
  refused({{{1.0, 0.0, 0.0}, 5.0}, {{2.0, 0.0, 0.0}, 4.0}}, limits, timed, "strictly increase");
  EXPECT_EQ(PathTrajectory::check(start, one, limits), "");
}

TEST(PathTrajectory, WindingPathOfFiftyWaypointsWithinLimits) {
  // The benchmark's path: sharp and gentle turns and a heading that keeps changing.
  std::vector<PathWaypoint> points;
  for (int i = 1; i <= 50; ++i) {
    const double u = 0.2 * i;
    points.push_back({{u, 0.6 * std::sin(1.3 * u) + ((i % 7) == 0 ? 0.15 : 0.0), 0.4 * std::sin(0.5 * u)}, 0.0});
  }
  PathLimits limits;
  PathOptions cut;
  cut.corner_tolerance = 0.05;
  const PathTrajectory stopped({0.0, 0.0, 0.0}, points, limits);
  const PathTrajectory blended({0.0, 0.0, 0.0}, points, limits, cut);
  EXPECT_LT(blended.duration(), stopped.duration());
  expectWithinLimits(stopped, limits);
  expectWithinLimits(blended, limits);
  limits.max_jerk = 3.0;
  const PathTrajectory smooth({0.0, 0.0, 0.0}, points, limits, cut);
  EXPECT_GT(smooth.duration(), blended.duration());
  expectWithinLimits(smooth, limits);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto s = smooth.at(smooth.waypointTime(i));
    EXPECT_LE(std::hypot(s.pose.x - points[i].pose.x, s.pose.y - points[i].pose.y), cut.corner_tolerance + 1e-9);
  }
}

TEST(PathTrajectory, JerkLimitedWindingPathStaysNearItsUnlimitedDuration) {
  // The benchmark's path again: the jerk limit costs a few per cent of time, never a stall
  // (a sample at rest inside a blend once made the duration astronomically long).
  std::vector<PathWaypoint> points;
  for (int i = 1; i <= 50; ++i) {
    const double u = 0.2 * i;
    points.push_back({{u, 0.6 * std::sin(1.3 * u) + ((i % 7) == 0 ? 0.15 : 0.0), 0.4 * std::sin(0.5 * u)}, 0.0});
  }
  PathLimits limits;
  PathOptions cut;
  cut.corner_tolerance = 0.05;
  const PathTrajectory stopped({0.0, 0.0, 0.0}, points, limits);
  const PathTrajectory blended({0.0, 0.0, 0.0}, points, limits, cut);
  limits.max_jerk = 3.0;
  const PathTrajectory smooth_stopped({0.0, 0.0, 0.0}, points, limits);
  const PathTrajectory smooth_blended({0.0, 0.0, 0.0}, points, limits, cut);
  std::printf("winding 50, jerk 3: stopped %.3f s (without jerk %.3f s), blended %.3f s (without jerk %.3f s)\n",
              smooth_stopped.duration(), stopped.duration(), smooth_blended.duration(), blended.duration());
  EXPECT_GT(smooth_stopped.duration(), stopped.duration());
  EXPECT_LT(smooth_stopped.duration(), 1.25 * stopped.duration());
  EXPECT_GT(smooth_blended.duration(), blended.duration());
  EXPECT_LT(smooth_blended.duration(), 1.25 * blended.duration());
  // Within 2 % of the duration the jerk-limited stopped path had before planning was sped up.
  EXPECT_NEAR(smooth_stopped.duration(), 49.654, 0.02 * 49.654);
  expectWithinLimits(smooth_stopped, limits);
  expectWithinLimits(smooth_blended, limits);
}

TEST(PathTrajectory, JerkLimitHoldsOnAStraightRunWithStops) {
  // Along x only, so the along-path acceleration is the world x acceleration.
  PathLimits limits;
  limits.max_jerk = 3.0;
  const auto run = waypoints({{0.6, 0.0, 0.0}, {0.0, 0.0, 0.0}, {1.5, 0.0, 0.0}});
  const PathTrajectory path({0.0, 0.0, 0.0}, run, limits);
  const double h = 0.05;
  double peak = 0.0;
  for (double t = 0.0; t + h <= path.duration(); t += 1e-3)
    peak = std::max(peak, std::abs(path.at(t + h).acceleration.vx - path.at(t).acceleration.vx) / h);
  EXPECT_LE(peak, 1.25 * limits.max_jerk);
  expectWithinLimits(path, limits);
}
