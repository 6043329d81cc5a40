// calibrate_kinematics: the wheels' effective radii and the centre-to-wheel distance l, from
// the encoders against the camera, on the whole system (simulated or real).
//
//   rosrun omni_control calibrate_kinematics [--out FILE] [--rounds N] [--size M] [--speed M_PER_S]
//                                            [--centre X,Y] [--heading DEG] [--json]
//
// Each round drives the calibration pattern (lines both ways along x, y and the diagonals,
// spins both ways) through /omni_control/follow_path, pairs every camera fix
// (/omni_vision/pose) with the joint positions at its stamp (/joint_states, interpolated) and
// fits the geometry (omni_control/kinematic_calibration.hpp). The fit goes into the running
// base controller and odometry (/control_loop/kinematics, then /control_loop/reload_kinematics)
// before the next round: with unequal radii the wheels fight and creep absorbs part of it, so
// a round run on a wrong geometry underestimates the error. Rounds repeat until the fit
// changes the loaded geometry by less than 0.1 %. The result is written as a kinematics YAML
// (robot.launch / sim.launch kinematics:=FILE). Exit 0: converged and written; 1: otherwise.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <deque>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>

#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/Trigger.h>

#include "omni_control/kinematic_calibration.hpp"
#include "omni_description/msg_conversions.hpp"
#include "omni_description/urdf_geometry.hpp"
#include "omni_msgs/FollowPathAction.h"

namespace {

using namespace omni_control;

constexpr double kConverged = 0.001;  // relative change of every value
constexpr const char* kUsage =
    "usage: calibrate_kinematics [--out FILE] [--rounds N] [--size M] [--speed M_PER_S] [--centre X,Y]\n"
    "                            [--heading DEG] [--json]\n"
    "  --out FILE      the kinematics YAML to write (default kinematics.yaml)\n"
    "  --rounds N      at most N rounds of the pattern, 1-10 (default 3)\n"
    "  --size M        length of each line, 0.1-0.6 m (default 0.3)\n"
    "  --speed M_PER_S along the lines, 0.05-0.4 (default 0.25)\n"
    "  --centre X,Y    the pattern's centre in world (default 0,2: the workspace's)\n"
    "  --heading DEG   the heading held on the lines (default 0)\n"
    "  --json          a summary as JSON on the last line\n";

struct Options {
  std::string out = "kinematics.yaml";
  int rounds = 3;
  double size = 0.3, speed = 0.25, heading = 0.0;
  Eigen::Vector2d centre{0.0, 2.0};
  bool json = false;
};

bool parse(const std::vector<std::string>& args, Options& o, std::string& error) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string& v) {
      if (i + 1 >= args.size()) return false;
      v = args[++i];
      return true;
    };
    std::string v;
    try {
      if (a == "--json") {
        o.json = true;
      } else if (a == "--out" && value(v)) {
        o.out = v;
      } else if (a == "--rounds" && value(v)) {
        o.rounds = std::stoi(v);
      } else if (a == "--size" && value(v)) {
        o.size = std::stod(v);
      } else if (a == "--speed" && value(v)) {
        o.speed = std::stod(v);
      } else if (a == "--heading" && value(v)) {
        o.heading = std::stod(v) * M_PI / 180.0;
      } else if (a == "--centre" && value(v)) {
        const auto comma = v.find(',');
        if (comma == std::string::npos) throw std::invalid_argument(v);
        o.centre = {std::stod(v.substr(0, comma)), std::stod(v.substr(comma + 1))};
      } else {
        error = "unknown or incomplete argument '" + a + "'";
        return false;
      }
    } catch (const std::exception&) {
      error = "argument " + a + " wants a number, not '" + v + "'";
      return false;
    }
  }
  if (o.rounds < 1 || o.rounds > 10) error = "--rounds is " + std::to_string(o.rounds) + "; allowed: 1-10";
  else if (!(o.size >= 0.1 && o.size <= 0.6)) error = "--size is " + std::to_string(o.size) + "; allowed: 0.1-0.6 m";
  else if (!(o.speed >= 0.05 && o.speed <= 0.4)) error = "--speed is " + std::to_string(o.speed) + "; allowed: 0.05-0.4 m/s";
  else if (!std::isfinite(o.heading) || !o.centre.allFinite()) error = "--heading and --centre must be finite";
  return error.empty();
}

// Camera fixes paired with the joint positions at their stamps, collected into stretches.
class Recorder {
 public:
  Recorder(ros::NodeHandle& nh, std::vector<std::string> joints) : joints_(std::move(joints)) {
    joint_sub_ = nh.subscribe("/joint_states", 50, &Recorder::onJoints, this);
    pose_sub_ = nh.subscribe("/omni_vision/pose", 50, &Recorder::onPose, this);
  }
  // Starts a stretch with the fixes of the last `rest` seconds: the robot stood still then,
  // and the fit averages them.
  void begin(double rest) {
    std::lock_guard<std::mutex> lock(mutex_);
    stretch_.clear();
    for (const auto& [stamp, sample] : recent_)
      if (stamp >= recent_.back().first - rest) stretch_.push_back(sample);
    recording_ = true;
  }
  std::vector<CalibrationSample> end() {
    std::lock_guard<std::mutex> lock(mutex_);
    recording_ = false;
    return std::move(stretch_);
  }
  bool ready() {
    std::lock_guard<std::mutex> lock(mutex_);
    return !recent_.empty();
  }

 private:
  struct Joints {
    double stamp;
    Eigen::VectorXd positions;
  };
  void onJoints(const sensor_msgs::JointState& msg) {
    Eigen::VectorXd q(static_cast<Eigen::Index>(joints_.size()));
    for (std::size_t i = 0; i < joints_.size(); ++i) {
      std::size_t k = 0;
      while (k < msg.name.size() && msg.name[k] != joints_[i]) ++k;
      if (k >= msg.name.size() || k >= msg.position.size() || !std::isfinite(msg.position[k])) return;
      q(static_cast<Eigen::Index>(i)) = msg.position[k];
    }
    std::lock_guard<std::mutex> lock(mutex_);
    history_.push_back({msg.header.stamp.toSec(), q});
    while (history_.size() > 500) history_.pop_front();
    pair();
  }
  void onPose(const geometry_msgs::PoseWithCovarianceStamped& msg) {
    const auto& p = msg.pose.pose;
    std::lock_guard<std::mutex> lock(mutex_);
    fixes_.push_back({msg.header.stamp.toSec(), {p.position.x, p.position.y, omni_description::yawOf(p.orientation)}});
    while (fixes_.size() > 100) fixes_.pop_front();
    pair();
  }
  // Each fix once the joint states on both sides of its stamp are in.
  void pair() {
    while (!fixes_.empty() && !history_.empty() && history_.back().stamp >= fixes_.front().first) {
      const double t = fixes_.front().first;
      const Pose2D camera = fixes_.front().second;
      fixes_.pop_front();
      std::size_t k = history_.size() - 1;
      while (k > 0 && history_[k - 1].stamp >= t) --k;
      if (k == 0) continue;  // older than the joint states kept
      const Joints& a = history_[k - 1];
      const Joints& b = history_[k];
      const double w = b.stamp > a.stamp ? (t - a.stamp) / (b.stamp - a.stamp) : 1.0;
      const CalibrationSample sample{camera, a.positions + w * (b.positions - a.positions)};
      recent_.emplace_back(t, sample);
      while (recent_.size() > 60) recent_.pop_front();
      if (recording_) stretch_.push_back(sample);
    }
  }

  std::vector<std::string> joints_;
  std::mutex mutex_;
  std::deque<Joints> history_;
  std::deque<std::pair<double, Pose2D>> fixes_;
  std::deque<std::pair<double, CalibrationSample>> recent_;  // stamp, sample
  std::vector<CalibrationSample> stretch_;
  bool recording_ = false;
  ros::Subscriber joint_sub_, pose_sub_;
};

using Client = actionlib::SimpleActionClient<omni_msgs::FollowPathAction>;

bool follow(Client& client, const std::vector<Pose2D>& waypoints, double speed, std::string& error) {
  omni_msgs::FollowPathGoal goal;
  goal.path.header.frame_id = "world";
  for (const Pose2D& w : waypoints) {
    geometry_msgs::PoseStamped pose;
    pose.header.frame_id = "world";
    pose.pose.position.x = w.x;
    pose.pose.position.y = w.y;
    pose.pose.orientation = omni_description::quaternionOf(w.yaw);
    goal.path.poses.push_back(pose);
  }
  goal.max_speed = speed;
  client.sendGoal(goal);
  if (!client.waitForResult(ros::Duration(60.0))) {
    client.cancelGoal();
    error = "no result within 60 s";
    return false;
  }
  if (client.getState() != actionlib::SimpleClientGoalState::SUCCEEDED) {
    error = client.getState().toString() + ": " + client.getState().getText();
    return false;
  }
  return true;
}

std::string geometryText(const WheelCalibration& c) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << "r [";
  for (std::size_t i = 0; i < c.wheel_radius.size(); ++i) s << (i ? ", " : "") << c.wheel_radius[i] * 1e3;
  s << "] mm, l " << c.wheel_distance * 1e3 << " mm";
  return s.str();
}

std::string listText(const std::vector<double>& values, double scale, int precision) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << "[";
  for (std::size_t i = 0; i < values.size(); ++i) s << (i ? ", " : "") << values[i] * scale;
  s << "]";
  return s.str();
}

void writeYaml(const std::string& path, const KinematicFit& fit, int rounds, double change, bool converged) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  out << "# Wheel geometry from rosrun omni_control calibrate_kinematics, " << date << ":\n"
      << "# " << rounds << " round(s), " << (converged ? "converged" : "NOT converged") << " (last change "
      << std::setprecision(3) << change * 100.0 << " %), " << fit.stretches << " stretches.\n"
      << "# 95 % confidence: wheel_radius +- " << listText(fit.radius_ci, 1.0, 7) << " m, wheel_distance +- "
      << std::setprecision(7) << std::fixed << fit.wheel_distance_ci << " m.\n"
      << "# Load it with robot.launch (or sim.launch) kinematics:=" << path << "\n"
      << "wheel_radius: " << listText(fit.geometry.wheel_radius, 1.0, 7) << "\n"
      << "wheel_distance: " << std::setprecision(7) << fit.geometry.wheel_distance << "\n";
}

int run(const Options& o) {
  ros::NodeHandle nh;
  auto say = [](const std::string& text) { std::cout << text << std::endl; };
  std::string urdf;
  if (!nh.getParam("/robot_description", urdf)) {
    say("calibrate_kinematics: no /robot_description: is the robot (or the simulation) running?");
    return 1;
  }
  std::vector<std::string> joints = omni_description::defaultWheelJoints();
  nh.getParam("/control_loop/joints", joints);
  const std::vector<WheelGeometry> nominal = omni_description::wheelGeometryFromUrdf(urdf, joints);
  WheelCalibration loaded = nominalCalibration(nominal);
  if (nh.hasParam("/control_loop/kinematics")) {
    nh.getParam("/control_loop/kinematics/wheel_radius", loaded.wheel_radius);
    nh.getParam("/control_loop/kinematics/wheel_distance", loaded.wheel_distance);
    if (const std::string e = validate(loaded, nominal, "/control_loop/kinematics/"); !e.empty()) {
      say("calibrate_kinematics: the loaded calibration is bad: " + e);
      return 1;
    }
  }
  const WheelCalibration urdf_geometry = nominalCalibration(nominal);
  say("URDF:   " + geometryText(urdf_geometry));
  say("loaded: " + geometryText(loaded));

  Recorder recorder(nh, joints);
  Client client("/omni_control/follow_path", true);
  ros::ServiceClient reload = nh.serviceClient<std_srvs::Trigger>("/control_loop/reload_kinematics");
  if (!client.waitForServer(ros::Duration(30.0)) || !reload.waitForExistence(ros::Duration(30.0))) {
    say("calibrate_kinematics: no /omni_control/follow_path action or /control_loop/reload_kinematics service");
    return 1;
  }
  for (int i = 0; i < 300 && ros::ok() && !recorder.ready(); ++i) ros::WallDuration(0.1).sleep();
  if (!recorder.ready()) {
    say("calibrate_kinematics: no camera fix (/omni_vision/pose) paired with /joint_states within 30 s");
    return 1;
  }

  const auto legs = calibrationLegs(o.centre, o.heading, o.size);
  std::string error;
  if (!follow(client, {{o.centre.x(), o.centre.y(), o.heading}}, 0.0, error)) {
    say("calibrate_kinematics: the pattern's centre was not reached: " + error);
    return 1;
  }
  const ros::Duration settle(0.6);  // past the command timeout: at rest, and the mux silent
  KinematicFit fit;
  double change = 1.0, first_drift = NAN, last_drift = NAN, nominal_drift = NAN, fitted_drift = NAN;
  int round = 0;
  std::vector<std::pair<double, double>> round_times;  // ROS time of each round's pattern
  const ros::WallTime started = ros::WallTime::now();
  while (round < o.rounds && change >= kConverged && ros::ok()) {
    ++round;
    settle.sleep();
    KinematicCalibration calibration(nominal);
    std::vector<CalibrationSample> track;
    round_times.emplace_back(ros::Time::now().toSec(), 0.0);
    for (const auto& leg : legs) {
      recorder.begin(0.5 * settle.toSec());
      if (!follow(client, leg, o.speed, error)) {
        recorder.end();
        say("calibrate_kinematics: a leg of the pattern failed: " + error);
        return 1;
      }
      settle.sleep();
      const std::vector<CalibrationSample> stretch = recorder.end();
      if (stretch.size() < 2) {
        say("calibrate_kinematics: no camera fixes during a leg: is the robot in view?");
        return 1;
      }
      calibration.addStretch(stretch);
      track.insert(track.end(), stretch.begin(), stretch.end());
    }
    round_times.back().second = ros::Time::now().toSec();
    try {
      fit = calibration.fit();
    } catch (const std::exception& e) {
      say(std::string("calibrate_kinematics: the fit was refused: ") + e.what());
      return 1;
    }
    change = relativeChange(fit.geometry, loaded);
    const OdometryDrift drift = odometryDrift(track, OmniKinematics(calibrated(nominal, loaded)));
    if (round == 1) first_drift = drift.max_position_error;
    last_drift = drift.max_position_error;
    nominal_drift = odometryDrift(track, OmniKinematics(nominal)).max_position_error;
    if (const std::string e = validate(fit.geometry, nominal); !e.empty()) {
      say("calibrate_kinematics: the fit is implausible, nothing written: " + e +
          " (check the camera's extrinsics and the wheel wiring first)");
      return 1;
    }
    fitted_drift = odometryDrift(track, OmniKinematics(calibrated(nominal, fit.geometry))).max_position_error;
    std::ostringstream line;
    line << std::fixed << std::setprecision(2) << "round " << round << ": " << geometryText(fit.geometry)
         << ", 95 % +- " << listText(fit.radius_ci, 1e3, 3) << " / " << std::setprecision(3)
         << fit.wheel_distance_ci * 1e3 << " mm; residual " << fit.residual_rms * 1e3 << " mm; change "
         << change * 100.0 << " %; odometry over the pattern " << drift.max_position_error * 1e3
         << " mm as loaded, " << fitted_drift * 1e3 << " mm with this fit";
    say(line.str());
    nh.setParam("/control_loop/kinematics/wheel_radius", fit.geometry.wheel_radius);
    nh.setParam("/control_loop/kinematics/wheel_distance", fit.geometry.wheel_distance);
    std_srvs::Trigger call;
    if (!reload.call(call) || !call.response.success) {
      say("calibrate_kinematics: the base controller did not take the fit: " + call.response.message);
      return 1;
    }
    loaded = fit.geometry;
  }
  const bool converged = change < kConverged;
  writeYaml(o.out, fit, round, change, converged);
  const double wall = (ros::WallTime::now() - started).toSec();
  std::ostringstream summary;
  summary << std::fixed << std::setprecision(1) << (converged ? "converged" : "NOT converged") << " after " << round
          << " round(s) (" << wall << " s): " << geometryText(fit.geometry) << " written to " << o.out
          << "; odometry over the pattern " << first_drift * 1e3 << " mm before, " << last_drift * 1e3
          << " mm in the last round (" << std::setprecision(1) << first_drift / last_drift << "x better)";
  say(summary.str());
  if (o.json) {
    std::ostringstream j;
    j << std::setprecision(9) << "{\"converged\": " << (converged ? "true" : "false") << ", \"rounds\": " << round
      << ", \"wheel_radius\": " << listText(fit.geometry.wheel_radius, 1.0, 9)
      << ", \"wheel_radius_ci\": " << listText(fit.radius_ci, 1.0, 9)
      << ", \"wheel_distance\": " << fit.geometry.wheel_distance << ", \"wheel_distance_ci\": " << fit.wheel_distance_ci
      << ", \"urdf_wheel_radius\": " << listText(urdf_geometry.wheel_radius, 1.0, 9)
      << ", \"urdf_wheel_distance\": " << urdf_geometry.wheel_distance << ", \"last_change\": " << change << ", \"drift_first_round\": " << first_drift
      << ", \"drift_last_round\": " << last_drift << ", \"drift_last_round_urdf\": " << nominal_drift
      << ", \"drift_last_round_fit\": " << fitted_drift << ", \"wall_time\": " << wall << ", \"round_times\": [";
    for (std::size_t i = 0; i < round_times.size(); ++i)
      j << (i ? ", " : "") << std::fixed << std::setprecision(3) << "[" << round_times[i].first << ", "
        << round_times[i].second << "]";
    j << "]}";
    say(j.str());
  }
  return converged ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "calibrate_kinematics", ros::init_options::AnonymousName);
  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);
  args.erase(args.begin());
  Options options;
  std::string error;
  if (std::find(args.begin(), args.end(), "--help") != args.end() ||
      std::find(args.begin(), args.end(), "-h") != args.end()) {
    std::cout << kUsage;
    return 0;
  }
  if (!parse(args, options, error)) {
    std::cerr << "calibrate_kinematics: " << error << "\n\n" << kUsage;
    return 2;
  }
  ros::AsyncSpinner spinner(2);
  spinner.start();
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::cerr << "calibrate_kinematics: " << e.what() << "\n";
    return 1;
  }
}
