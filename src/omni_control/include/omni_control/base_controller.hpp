// Base controller core (ROS-free): body twist command -> limited twist -> wheel speeds.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "omni_control/kinematics.hpp"

namespace omni_control {

struct AxisLimits {
  double max_velocity;      // m/s or rad/s
  double max_acceleration;  // speeding up, m/s² or rad/s²
  double max_deceleration;  // slowing down to a lower commanded speed, m/s² or rad/s²
};

// Empty when every limit is a finite number > 0; otherwise names `prefix`/field.
std::string validate(const AxisLimits& limits, const std::string& prefix);

// The longest command timeout a safety review accepts (s).
constexpr double kMaxCmdTimeout = 1.0;

struct BaseControllerConfig {
  AxisLimits linear{0.4, 0.8, 1.2};  // INTERFACES defaults, per linear axis
  // INTERFACES gives no angular deceleration; 1.5× the acceleration, as for linear.
  AxisLimits angular{1.5, 3.0, 4.5};
  // A stop (zero on every axis: a deadman release, a lost pose, a finished or cancelled
  // goal, a timed-out command) brakes harder than a slow-down: the time to notice a lost
  // camera already eats most of the stopping distance. At least max_deceleration.
  double linear_stop_deceleration = 2.5;    // m/s² per axis (carpet grips to ~9 m/s²)
  double angular_stop_deceleration = 9.0;   // rad/s²
  double max_wheel_speed = 14.0;  // joint rad/s (0.7 m/s rim at r = 0.05)
  double cmd_timeout = 0.25;      // s without a command before stopping
  double sanity_factor = 10.0;    // beyond factor × limit a command is refused, not clamped
};

// Empty when valid; otherwise a message naming the parameter, its value and what is allowed.
std::string validate(const BaseControllerConfig& config);

enum class CommandResult { Accepted, Clamped, RejectedNonFinite, RejectedOutOfBounds };
const char* toString(CommandResult result);

// Moves `current` toward `target` within the axis limits over `dt`.
double limitAxis(double current, double target, const AxisLimits& limits, double dt);

class BaseController {
 public:
  BaseController(OmniKinematics kinematics, BaseControllerConfig config);

  // A new body-frame command at time `now` (s). Refused commands leave the previous
  // target untouched; over-limit ones are clamped per axis.
  CommandResult setCommand(const Twist2D& command, double now);
  // Advances the limited twist to `now` and returns the joint velocity commands (rad/s).
  // Without a fresh command (cmd_timeout) the target is zero. A zero target is a stop and
  // is braked at the stop decelerations.
  Eigen::VectorXd update(double now, double dt);
  // Drops the target and the current twist to zero at once (hardware fault).
  void halt();

  bool commandFresh(double now) const;
  const Twist2D& target() const { return target_; }
  const Twist2D& limitedTwist() const { return current_; }
  // A stop: the target (after the last update's timeout check) is zero on every axis.
  bool stopping() const { return target_.vx == 0.0 && target_.vy == 0.0 && target_.wz == 0.0; }
  double lastSaturationScale() const { return saturation_scale_; }
  std::uint64_t refusedCount() const { return refused_; }
  std::uint64_t clampedCount() const { return clamped_; }
  const OmniKinematics& kinematics() const { return kinematics_; }
  // A calibrated wheel geometry from now on (the same wheels); the twist and target are kept.
  // Throws std::invalid_argument for another number of wheels.
  void setKinematics(const OmniKinematics& kinematics);
  const BaseControllerConfig& config() const { return config_; }
  void setConfig(const BaseControllerConfig& config);

 private:
  OmniKinematics kinematics_;
  BaseControllerConfig config_;
  Twist2D target_;
  Twist2D current_;
  double last_command_time_ = -1.0;
  bool have_command_ = false;
  double saturation_scale_ = 1.0;
  std::uint64_t refused_ = 0;
  std::uint64_t clamped_ = 0;
};

// Dead-reckoning from wheel encoders through the least-squares forward kinematics.
class WheelOdometry {
 public:
  explicit WheelOdometry(const OmniKinematics& kinematics);
  void reset(double x = 0.0, double y = 0.0, double yaw = 0.0);
  // A calibrated wheel geometry for the motion from now on; the pose is kept. Throws
  // std::invalid_argument for another number of wheels.
  void setKinematics(const OmniKinematics& kinematics);
  // Integrates the motion since the previous joint positions (rad); velocities (rad/s)
  // give the twist and the consistency residual. Non-finite input is skipped.
  bool update(const Eigen::VectorXd& joint_positions, const Eigen::VectorXd& joint_velocities);
  double x() const { return x_; }
  double y() const { return y_; }
  double yaw() const { return yaw_; }
  const Twist2D& twist() const { return twist_; }
  double inconsistency() const { return inconsistency_; }
  const Eigen::VectorXd& residual() const { return residual_; }

 private:
  OmniKinematics kinematics_;  // a copy: small, and no lifetime coupling
  Eigen::VectorXd last_positions_;
  bool initialised_ = false;
  double x_ = 0.0, y_ = 0.0, yaw_ = 0.0;
  Twist2D twist_;
  double inconsistency_ = 0.0;
  Eigen::VectorXd residual_;
};

}  // namespace omni_control
