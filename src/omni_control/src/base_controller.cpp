#include "omni_control/base_controller.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "omni_description/validation.hpp"

using omni_description::checkAtLeast;
using omni_description::checkPositive;
using omni_description::checkRange;
using omni_description::firstError;

namespace omni_control {
namespace {

// Clamps to ±limit, and tells whether it had to.
double clampTo(double value, double limit, bool& clamped) {
  if (std::abs(value) <= limit) return value;
  clamped = true;
  return std::copysign(limit, value);
}

// A stop may not brake more gently than a slow-down.
std::string checkStop(const std::string& name, double value, double floor, const std::string& floor_name) {
  if (std::isfinite(value) && value >= floor) return "";
  std::ostringstream s;
  s << name << " is " << value << "; allowed: a number >= " << floor_name << " (" << floor << ")";
  return s.str();
}

}  // namespace

std::string validate(const AxisLimits& a, const std::string& prefix) {
  return firstError({checkPositive(prefix + "/max_velocity", a.max_velocity),
                     checkPositive(prefix + "/max_acceleration", a.max_acceleration),
                     checkPositive(prefix + "/max_deceleration", a.max_deceleration)});
}

std::string validate(const BaseControllerConfig& c) {
  return firstError({validate(c.linear, "linear"), validate(c.angular, "angular"),
                     checkStop("linear/stop_deceleration", c.linear_stop_deceleration,
                               c.linear.max_deceleration, "linear/max_deceleration"),
                     checkStop("angular/stop_deceleration", c.angular_stop_deceleration,
                               c.angular.max_deceleration, "angular/max_deceleration"),
                     checkPositive("max_wheel_speed", c.max_wheel_speed),
                     // A robot that keeps its last twist for more than a second is out of anyone's hands.
                     checkRange("cmd_vel_timeout", c.cmd_timeout, 0.0, kMaxCmdTimeout),
                     checkAtLeast("sanity_factor", c.sanity_factor, 1.0)});
}

const char* toString(CommandResult result) {
  switch (result) {
    case CommandResult::Accepted: return "accepted";
    case CommandResult::Clamped: return "clamped to the limits";
    case CommandResult::RejectedNonFinite: return "refused: not a finite number";
    case CommandResult::RejectedOutOfBounds: return "refused: beyond the sanity bound";
  }
  return "unknown";
}

double limitAxis(double current, double target, const AxisLimits& limits, double dt) {
  target = std::clamp(target, -limits.max_velocity, limits.max_velocity);
  if (!(dt > 0.0)) return current;
  // Slowing down (toward zero, or reversing) uses the deceleration limit, until the
  // speed passes through zero; speeding up uses the acceleration limit.
  const bool slowing = current != 0.0 && (target * current < 0.0 || std::abs(target) < std::abs(current));
  const double rate = slowing ? limits.max_deceleration : limits.max_acceleration;
  const double step = std::clamp(target - current, -rate * dt, rate * dt);
  double next = current + step;
  if (slowing && next * current < 0.0) next = 0.0;  // stop at zero before reversing
  return next;
}

BaseController::BaseController(OmniKinematics kinematics, BaseControllerConfig config)
    : kinematics_(std::move(kinematics)) {
  setConfig(config);
}

namespace {
void checkSameWheels(const OmniKinematics& now, const OmniKinematics& next) {
  if (next.size() != now.size())
    throw std::invalid_argument("the new wheel geometry has " + std::to_string(next.size()) + " wheels, not " +
                                std::to_string(now.size()));
}
}  // namespace

void BaseController::setKinematics(const OmniKinematics& kinematics) {
  checkSameWheels(kinematics_, kinematics);
  kinematics_ = kinematics;
}

void BaseController::setConfig(const BaseControllerConfig& config) {
  const std::string error = validate(config);
  if (!error.empty()) throw std::invalid_argument(error);
  config_ = config;
}

CommandResult BaseController::setCommand(const Twist2D& c, double now) {
  if (!std::isfinite(c.vx) || !std::isfinite(c.vy) || !std::isfinite(c.wz)) {
    ++refused_;
    return CommandResult::RejectedNonFinite;
  }
  const double lin_bound = config_.sanity_factor * config_.linear.max_velocity;
  const double ang_bound = config_.sanity_factor * config_.angular.max_velocity;
  if (std::abs(c.vx) > lin_bound || std::abs(c.vy) > lin_bound || std::abs(c.wz) > ang_bound) {
    ++refused_;
    return CommandResult::RejectedOutOfBounds;
  }
  bool clamped = false;
  target_.vx = clampTo(c.vx, config_.linear.max_velocity, clamped);
  target_.vy = clampTo(c.vy, config_.linear.max_velocity, clamped);
  target_.wz = clampTo(c.wz, config_.angular.max_velocity, clamped);
  last_command_time_ = now;
  have_command_ = true;
  if (clamped) ++clamped_;
  return clamped ? CommandResult::Clamped : CommandResult::Accepted;
}

bool BaseController::commandFresh(double now) const {
  if (!have_command_) return false;
  const double age = now - last_command_time_;
  // A clock that jumped backwards (a restarted simulation) makes the command stale too.
  return age >= 0.0 && age <= config_.cmd_timeout;
}

Eigen::VectorXd BaseController::update(double now, double dt) {
  if (!commandFresh(now)) {
    target_ = Twist2D{};
    have_command_ = false;
  }
  AxisLimits linear = config_.linear, angular = config_.angular;
  if (stopping()) {
    linear.max_deceleration = config_.linear_stop_deceleration;
    angular.max_deceleration = config_.angular_stop_deceleration;
  }
  current_.vx = limitAxis(current_.vx, target_.vx, linear, dt);
  current_.vy = limitAxis(current_.vy, target_.vy, linear, dt);
  current_.wz = limitAxis(current_.wz, target_.wz, angular, dt);
  Eigen::VectorXd wheels = kinematics_.jointVelocities(current_);
  saturation_scale_ = OmniKinematics::saturate(wheels, config_.max_wheel_speed);
  return wheels;
}

void BaseController::halt() {
  target_ = Twist2D{};
  current_ = Twist2D{};
  have_command_ = false;
}

WheelOdometry::WheelOdometry(const OmniKinematics& kinematics) : kinematics_(kinematics) {
  residual_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(kinematics.size()));
}

void WheelOdometry::reset(double x, double y, double yaw) {
  x_ = x;
  y_ = y;
  yaw_ = wrapAngle(yaw);
  initialised_ = false;
  twist_ = Twist2D{};
}

void WheelOdometry::setKinematics(const OmniKinematics& kinematics) {
  checkSameWheels(kinematics_, kinematics);
  kinematics_ = kinematics;
}

bool WheelOdometry::update(const Eigen::VectorXd& positions, const Eigen::VectorXd& velocities) {
  if (!positions.allFinite() || !velocities.allFinite()) return false;
  if (!initialised_) {
    last_positions_ = positions;
    initialised_ = true;
  }
  // Displacement over the step as a constant body twist, integrated at the mid heading.
  const OmniKinematics::Forward step = kinematics_.forwardFromJointVelocities(positions - last_positions_);
  last_positions_ = positions;
  const double mid = yaw_ + 0.5 * step.twist.wz;
  x_ += std::cos(mid) * step.twist.vx - std::sin(mid) * step.twist.vy;
  y_ += std::sin(mid) * step.twist.vx + std::cos(mid) * step.twist.vy;
  yaw_ = wrapAngle(yaw_ + step.twist.wz);

  const OmniKinematics::Forward rate = kinematics_.forwardFromJointVelocities(velocities);
  twist_ = rate.twist;
  residual_ = rate.residual;
  inconsistency_ = rate.inconsistency;
  return true;
}

}  // namespace omni_control
