// Straight-line trajectories for the holonomic base (ROS-free), as in the paper: the
// robot drives the straight segment from its pose to the goal, and turns on the way.
//
// Position follows a trapezoidal speed profile along the line; heading follows its own
// trapezoid the short way round; the faster of the two is stretched in time so that both
// start and end together. The limits are per body axis (the base controller's), so the
// line's own speed limit depends on the line's direction in the body frame over every
// heading passed on the way.
#pragma once

#include <string>

#include <Eigen/Core>

#include "omni_control/base_controller.hpp"
#include "omni_control/kinematics.hpp"

namespace omni_control {

// Rest-to-rest motion over `distance` >= 0 within speed, acceleration and deceleration
// limits: accelerate, cruise, decelerate (a triangle when the distance is short).
class TrapezoidProfile {
 public:
  struct Sample {
    double position = 0.0;
    double velocity = 0.0;
    double acceleration = 0.0;
  };
  TrapezoidProfile() = default;
  // Throws std::invalid_argument for a negative or non-finite distance or non-positive limits.
  TrapezoidProfile(double distance, const AxisLimits& limits);
  double distance() const { return distance_; }
  double duration() const { return duration_; }
  double peakVelocity() const { return v_peak_ * time_scale_; }
  // The same shape run slower, to end at `duration` (>= the current duration): speeds scale
  // by the ratio, accelerations by its square, so the limits still hold.
  void stretchTo(double duration);
  // Clamped to [0, duration]: at rest at either end.
  Sample at(double t) const;

 private:
  double distance_ = 0.0;
  double accel_ = 1.0, decel_ = 1.0;
  double v_peak_ = 0.0;
  double t_accel_ = 0.0, t_cruise_ = 0.0, t_decel_ = 0.0;
  double duration_ = 0.0;    // after stretching
  double time_scale_ = 1.0;  // unstretched duration / stretched duration
};

struct TrajectoryLimits {
  AxisLimits linear{0.36, 0.7, 1.0};  // per body axis
  AxisLimits angular{1.35, 2.7, 4.0};
};
std::string validate(const TrajectoryLimits& limits);

class LineTrajectory {
 public:
  struct Sample {
    Pose2D pose;
    Twist2D velocity;  // world frame: vx, vy (m/s), wz (rad/s)
  };
  LineTrajectory() = default;
  LineTrajectory(const Pose2D& start, const Pose2D& goal, const TrajectoryLimits& limits);

  const Pose2D& start() const { return start_; }
  const Pose2D& goal() const { return goal_; }
  double duration() const { return duration_; }
  double length() const { return line_.distance(); }
  // Along-line speed allowed by the per-axis limits (m/s), before synchronisation.
  double lineSpeedLimit() const { return line_speed_limit_; }
  // t in seconds since the start; clamped to [0, duration].
  Sample at(double t) const;
  // Distance of a point from the segment (m): how far the robot is off the line.
  double distanceFromLine(double x, double y) const;

 private:
  Pose2D start_, goal_;
  Eigen::Vector2d direction_{0.0, 0.0};  // unit, world
  double turn_ = 0.0;                     // signed, the short way
  TrapezoidProfile line_, heading_;
  double line_speed_limit_ = 0.0;
  double duration_ = 0.0;
};

}  // namespace omni_control
