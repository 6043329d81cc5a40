#include "omni_control/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "omni_description/validation.hpp"

namespace omni_control {

TrapezoidProfile::TrapezoidProfile(double distance, const AxisLimits& limits)
    : distance_(distance), accel_(limits.max_acceleration), decel_(limits.max_deceleration) {
  if (!std::isfinite(distance) || distance < 0.0)
    throw std::invalid_argument("trapezoid: distance must be finite and >= 0");
  if (!(limits.max_velocity > 0.0) || !(accel_ > 0.0) || !(decel_ > 0.0) || !std::isfinite(limits.max_velocity) ||
      !std::isfinite(accel_) || !std::isfinite(decel_))
    throw std::invalid_argument("trapezoid: limits must be finite and > 0");
  // Peak speed of the triangle that covers the distance: v²/2a + v²/2d = distance.
  const double v_triangle = std::sqrt(2.0 * distance * accel_ * decel_ / (accel_ + decel_));
  v_peak_ = std::min(limits.max_velocity, v_triangle);
  t_accel_ = v_peak_ / accel_;
  t_decel_ = v_peak_ / decel_;
  const double ramps = 0.5 * v_peak_ * (t_accel_ + t_decel_);
  t_cruise_ = v_peak_ > 0.0 ? std::max(0.0, (distance - ramps) / v_peak_) : 0.0;
  duration_ = t_accel_ + t_cruise_ + t_decel_;
}

void TrapezoidProfile::stretchTo(double duration) {
  const double own = t_accel_ + t_cruise_ + t_decel_;
  if (!(duration >= own) || own <= 0.0) return;  // never faster; nothing to stretch at rest
  time_scale_ = own / duration;
  duration_ = duration;
}

TrapezoidProfile::Sample TrapezoidProfile::at(double t) const {
  Sample s;
  // Evaluate the unstretched profile at the scaled time, then scale back.
  const double k = time_scale_;
  const double u = std::clamp(t, 0.0, duration_) * k;
  if (u < t_accel_) {
    s.acceleration = accel_;
    s.velocity = accel_ * u;
    s.position = 0.5 * accel_ * u * u;
  } else if (u < t_accel_ + t_cruise_) {
    s.velocity = v_peak_;
    s.position = 0.5 * v_peak_ * t_accel_ + v_peak_ * (u - t_accel_);
  } else {
    const double left = std::max(0.0, t_accel_ + t_cruise_ + t_decel_ - u);
    s.acceleration = left > 0.0 ? -decel_ : 0.0;
    s.velocity = decel_ * left;
    s.position = distance_ - 0.5 * decel_ * left * left;
  }
  s.velocity *= k;
  s.acceleration *= k * k;
  return s;
}

std::string validate(const TrajectoryLimits& limits) {
  return omni_description::firstError({validate(limits.linear, "trajectory/linear"), validate(limits.angular, "trajectory/angular")});
}

namespace {
// The largest body-axis share max(|cos φ|, |sin φ|) of a unit motion at body angle φ, over
// φ in [a, b]. It peaks (at 1) on multiples of π/2 and is monotone in between.
double worstAxisShare(double a, double b) {
  if (a > b) std::swap(a, b);
  const double quarter = M_PI / 2.0;
  if (std::floor(b / quarter) > std::floor(a / quarter) || std::fmod(a, quarter) == 0.0) return 1.0;
  const auto share = [](double phi) { return std::max(std::abs(std::cos(phi)), std::abs(std::sin(phi))); };
  return std::max(share(a), share(b));
}
}  // namespace

LineTrajectory::LineTrajectory(const Pose2D& start, const Pose2D& goal, const TrajectoryLimits& limits)
    : start_(start), goal_(goal) {
  const std::string error = validate(limits);
  if (!error.empty()) throw std::invalid_argument(error);
  const Eigen::Vector2d delta(goal.x - start.x, goal.y - start.y);
  const double length = delta.norm();
  if (!std::isfinite(length) || !std::isfinite(start.yaw) || !std::isfinite(goal.yaw))
    throw std::invalid_argument("trajectory: start and goal must be finite");
  turn_ = wrapAngle(goal.yaw - start.yaw);
  goal_.yaw = start.yaw + turn_;  // unwrapped, so that interpolation goes the short way
  AxisLimits line_limits = limits.linear;
  if (length > 0.0) {
    direction_ = delta / length;
    // The body frame turns with the robot: the line's direction in it sweeps an interval.
    const double world_angle = std::atan2(direction_.y(), direction_.x());
    const double share = worstAxisShare(world_angle - start.yaw, world_angle - goal_.yaw);
    line_limits.max_velocity /= share;
    line_limits.max_acceleration /= share;
    line_limits.max_deceleration /= share;
  }
  line_speed_limit_ = line_limits.max_velocity;
  line_ = TrapezoidProfile(length, line_limits);
  heading_ = TrapezoidProfile(std::abs(turn_), limits.angular);
  duration_ = std::max(line_.duration(), heading_.duration());
  line_.stretchTo(duration_);
  heading_.stretchTo(duration_);
}

LineTrajectory::Sample LineTrajectory::at(double t) const {
  const TrapezoidProfile::Sample s = line_.at(t);
  const TrapezoidProfile::Sample h = heading_.at(t);
  const double sign = turn_ < 0.0 ? -1.0 : 1.0;
  Sample out;
  out.pose.x = start_.x + direction_.x() * s.position;
  out.pose.y = start_.y + direction_.y() * s.position;
  out.pose.yaw = wrapAngle(start_.yaw + sign * h.position);
  out.velocity.vx = direction_.x() * s.velocity;
  out.velocity.vy = direction_.y() * s.velocity;
  out.velocity.wz = sign * h.velocity;
  return out;
}

double LineTrajectory::distanceFromLine(double x, double y) const {
  const Eigen::Vector2d p(x - start_.x, y - start_.y);
  if (line_.distance() <= 0.0) return p.norm();
  const double along = std::clamp(p.dot(direction_), 0.0, line_.distance());
  return (p - along * direction_).norm();
}

}  // namespace omni_control
