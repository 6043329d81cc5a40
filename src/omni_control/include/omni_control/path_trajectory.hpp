// Trajectories along a path of waypoints for the holonomic base (ROS-free).
//
// The path runs from the robot's pose through every waypoint; each waypoint's yaw is the
// heading wanted there, and the heading between waypoints is interpolated the short way
// round. Sharp turns (corners) either stop at the waypoint or are cut by a circular arc
// within a tolerance; gentle turns (a polyline of a circle or a spline) are rounded by arcs
// through the segments' midpoints and followed without stopping.
//
// Untimed paths are time-parameterised near time-optimally: the path is sampled by its
// arc length s, a speed limit v_max(s) is computed from the per-body-axis limits at the
// heading the robot has there (as LineTrajectory), the lateral acceleration on curves and
// the angular limits; then a backward (deceleration) and a forward (acceleration) pass give
// the speed profile. Timed paths keep the waypoints' times and are refused when they would
// break the limits.
//
// Errors: every refusal (empty path, non-finite values, bad limits or options, negative
// tolerance, times not strictly increasing, a timed path over the limits) throws
// std::invalid_argument from the constructor; its message names the field, waypoint or
// segment at fault. PathTrajectory::check() gives the same message without throwing.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omni_control/kinematics.hpp"
#include "omni_control/trajectory.hpp"

namespace omni_control {

struct PathLimits {
  TrajectoryLimits axes;                  // per body axis, as for LineTrajectory
  double max_lateral_acceleration = 0.5;  // m/s², centripetal, on curves
  // Along-path jerk (m/s³); 0 turns it off. It ramps the along-path acceleration in and
  // out at the ends, at stops and where acceleration meets cruise or braking; where the
  // speed rides a curvature or heading limit the jerk is not bounded. Timed paths keep
  // their own timing and are not checked against it.
  double max_jerk = 0.0;
  // Speed along the path (m/s), on top of the axes' limits; 0 turns it off.
  double max_speed = 0.0;
};
// Empty when valid; otherwise names the field.
std::string validate(const PathLimits& limits);

struct PathOptions {
  double corner_angle = 10.0 * M_PI / 180.0;  // rad: a sharper turn is a corner
  double corner_tolerance = 0.0;  // m: 0 stops at corners; > 0 cuts them within this distance
  // m: how far the rounding of a gentle turn may pass from its waypoint (it also stays
  // within the halves of the segments either side).
  double gentle_tolerance = 0.02;
  // Each waypoint's time is kept (relative to the start, strictly increasing).
  bool timed = false;
  double sample_spacing = 0.005;  // m of path (or of turn in place) between speed samples
  // On long paths the spacing grows so that about this many samples are taken (planning
  // time grows with the samples).
  double max_samples = 2000.0;
};
// Empty when valid; otherwise names the field.
std::string validate(const PathOptions& options);

struct PathWaypoint {
  Pose2D pose;        // x, y (m) and the heading wanted there (rad)
  double time = 0.0;  // s since the start; read only for timed paths
};

class PathTrajectory {
 public:
  struct Sample {
    Pose2D pose;
    Twist2D velocity;      // world frame: vx, vy (m/s), wz (rad/s)
    Twist2D acceleration;  // world frame: ax, ay (m/s²), angular (rad/s²)
  };

  PathTrajectory() = default;
  // Throws std::invalid_argument (see the file comment). Segment k runs from waypoint
  // k − 1 (the start for k = 0) to waypoint k.
  PathTrajectory(const Pose2D& start, const std::vector<PathWaypoint>& waypoints, const PathLimits& limits,
                 const PathOptions& options = {});
  // The constructor's refusal message, or empty when it would succeed.
  static std::string check(const Pose2D& start, const std::vector<PathWaypoint>& waypoints, const PathLimits& limits,
                           const PathOptions& options = {});

  double duration() const { return duration_; }
  // Length of the driven path (m), arcs included, turns in place not.
  double length() const { return length_; }
  // t in seconds since the start; clamped to [0, duration].
  Sample at(double t) const;
  // Share of the path covered at t, 0–1: of its length, turns in place counted as length.
  double progress(double t) const;

  std::size_t waypointCount() const { return station_times_.empty() ? 0 : station_times_.size() - 1; }
  // When the trajectory passes waypoint i (for a cut corner: the arc's point nearest it).
  double waypointTime(std::size_t i) const { return station_times_.at(i + 1); }
  // Whether the trajectory comes to rest at waypoint i (corners without tolerance, turns in
  // place and the last waypoint).
  bool stopsAt(std::size_t i) const { return station_stops_.at(i + 1); }

 private:
  // One piece of the geometric path over the path parameter σ (arc length; for a turn in
  // place, the turn times kSpinScale).
  struct Piece {
    enum class Kind { Line, Arc, Spin } kind = Kind::Line;
    double sigma0 = 0.0, length = 0.0;
    Eigen::Vector2d p0{0.0, 0.0};
    double theta0 = 0.0;     // direction of travel at the start (rad)
    Eigen::Vector2d dir0{1.0, 0.0};  // its unit vector
    double curvature = 0.0;  // signed, arcs
  };
  struct Geometry {
    Eigen::Vector2d p, dp, ddp;  // position and its first two σ-derivatives
    double yaw = 0.0, dyaw = 0.0, ddyaw = 0.0;
  };
  // At a piece or station boundary, from_left takes the piece and heading interval ending
  // there rather than the one starting there.
  Geometry geometryAt(double sigma, bool from_left = false) const;
  // The heading interval geometryAt uses at σ (needs two stations or more).
  std::size_t headingInterval(double sigma, bool from_left) const;
  // geometryAt's σ-derivatives (no position) for σ inside the given piece and heading
  // interval, without its searches.
  Geometry derivativesAt(double sigma, const Piece& piece, std::size_t interval) const;
  static void pieceDerivatives(const Piece& piece, double s, Geometry& g);
  void build(const Pose2D& start, const std::vector<PathWaypoint>& waypoints, const PathOptions& options);
  // The speed profile: a backward and a forward pass over samples of σ, with a jerk limit
  // adding samples inside long steps where the acceleration ramps.
  void timeOptimal(const PathLimits& limits, const PathOptions& options);
  void timed(const std::vector<PathWaypoint>& waypoints, const PathLimits& limits);
  // σ at t (clamped to [0, duration]), with its first two time derivatives.
  double sigmaAt(double t, double& rate, double& accel) const;

  Eigen::Vector2d origin_{0.0, 0.0};
  std::vector<Piece> pieces_;
  // Heading stations (start, then one per waypoint): σ, unwrapped yaw, Hermite slopes on
  // either side, whether the robot rests there.
  std::vector<double> station_sigma_, station_yaw_, slope_in_, slope_out_;
  std::vector<bool> station_stops_;
  std::vector<double> station_times_;
  // Untimed: the speed profile at samples of σ, constant σ̈ in between.
  std::vector<double> sigma_, time_, speed_, accel_;
  // Timed: σ through the stations as a monotone cubic Hermite in time.
  std::vector<double> sigma_rate_;
  bool is_timed_ = false;
  double duration_ = 0.0;
  double length_ = 0.0;
  double total_sigma_ = 0.0;
};

}  // namespace omni_control
