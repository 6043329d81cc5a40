#include "omni_vision/extrinsic_verify_ros.hpp"

#include <cmath>
#include <cstdio>
#include <deque>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <omni_msgs/FollowPathAction.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <tf2_ros/transform_listener.h>

#include "omni_description/urdf_geometry.hpp"
#include "omni_vision/camera_info_ros.hpp"
#include "omni_vision/extrinsic_check.hpp"

namespace omni_vision {

namespace {

const char* kUsage =
    "usage: calibrate_extrinsics --verify [--side M] [--speed M_PER_S] [--centre X,Y] [--tolerance-deg DEG]\n"
    "\n"
    "On the running system (robot.launch or sim.launch), drives a square of side M (0.8) about\n"
    "X,Y (0,2.0) in world at M_PER_S (0.2) through /omni_control/follow_path, and compares the\n"
    "camera's view of it (/omni_vision/pose) with the wheel odometry (/odom) in tilt and shape.\n"
    "Exit 0: the tilt within DEG (0.3) of what the odometry sees; 1: off, the fix printed;\n"
    "2: the check could not run. The scale is reported, not judged: a camera-height error and a\n"
    "mean wheel-radius error both scale the square uniformly.\n";

struct Options {
  double side = 0.8, speed = 0.2, cx = 0.0, cy = 2.0, tolerance_deg = 0.3;
};

bool parse(int argc, char** argv, Options& o, std::string& error) {
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) {
      error = arg + " needs a value";
      return false;
    }
    const std::string value = argv[++i];
    try {
      if (arg == "--side") o.side = std::stod(value);
      else if (arg == "--speed") o.speed = std::stod(value);
      else if (arg == "--tolerance-deg") o.tolerance_deg = std::stod(value);
      else if (arg == "--centre") {
        const auto comma = value.find(',');
        if (comma == std::string::npos) throw std::invalid_argument("X,Y");
        o.cx = std::stod(value.substr(0, comma));
        o.cy = std::stod(value.substr(comma + 1));
      } else {
        error = "unknown argument '" + arg + "'";
        return false;
      }
    } catch (const std::exception&) {
      error = arg + " '" + value + "' is not a number";
      return false;
    }
  }
  if (!(o.side >= 0.2 && o.side <= 2.0)) error = "--side " + std::to_string(o.side) + "; allowed: [0.2, 2] m";
  else if (!(o.speed > 0.0 && o.speed <= 0.4)) error = "--speed " + std::to_string(o.speed) + "; allowed: (0, 0.4] m/s";
  else if (!(o.tolerance_deg > 0.0 && o.tolerance_deg <= 5.0))
    error = "--tolerance-deg " + std::to_string(o.tolerance_deg) + "; allowed: (0, 5]";
  else if (!std::isfinite(o.cx) || !std::isfinite(o.cy)) error = "--centre must be finite";
  return error.empty();
}

struct Stamped {
  double t;
  Eigen::Vector2d p;
};

geometry_msgs::PoseStamped waypoint(double x, double y) {
  geometry_msgs::PoseStamped p;
  p.header.frame_id = "world";
  p.pose.position.x = x;
  p.pose.position.y = y;
  p.pose.orientation.w = 1.0;  // heading 0 throughout: the body's axes stay on the square's
  return p;
}

// Drives `points` (world) through the path action; false with `why` unless it succeeded.
bool drive(actionlib::SimpleActionClient<omni_msgs::FollowPathAction>& client,
           const std::vector<Eigen::Vector2d>& points, double speed, std::string& why) {
  omni_msgs::FollowPathGoal goal;
  goal.path.header.frame_id = "world";
  for (const Eigen::Vector2d& p : points) goal.path.poses.push_back(waypoint(p.x(), p.y()));
  goal.max_speed = speed;
  goal.plan = false;
  client.sendGoal(goal);
  if (!client.waitForResult(ros::Duration(120.0))) {
    client.cancelGoal();
    why = "the path did not end within 120 s";
    return false;
  }
  if (client.getState() != actionlib::SimpleClientGoalState::SUCCEEDED) {
    why = "the path ended " + client.getState().toString() + ": " + client.getState().getText();
    return false;
  }
  return true;
}

}  // namespace

int runExtrinsicsVerify(int argc, char** argv) {
  int ros_argc = 1;
  char name[] = "calibrate_extrinsics";
  char* ros_argv[] = {name};
  ros::init(ros_argc, ros_argv, "extrinsics_check", ros::init_options::AnonymousName);
  Options o;
  std::string error;
  if (!parse(argc, argv, o, error)) {
    std::fprintf(stderr, "calibrate_extrinsics --verify: %s\n\n%s", error.c_str(), kUsage);
    return 2;
  }
  ros::NodeHandle nh;
  const auto fail = [](const std::string& why) {
    std::fprintf(stderr, "calibrate_extrinsics --verify: %s\n", why.c_str());
    return 2;
  };
  std::string urdf;
  if (!nh.getParam("robot_description", urdf)) return fail("parameter 'robot_description' is not set");
  double marker_height = 0.0;
  try {
    marker_height = omni_description::markersFromUrdf(urdf).front().position.z();
  } catch (const std::exception& e) {
    return fail(std::string("robot_description: ") + e.what());
  }

  std::mutex mutex;
  std::vector<Stamped> fixes;
  std::deque<Stamped> odom;
  bool recording = false;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const ros::Subscriber pose_sub = nh.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
      "/omni_vision/pose", 100, [&](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        if (recording) fixes.push_back({m->header.stamp.toSec(), {m->pose.pose.position.x, m->pose.pose.position.y}});
      });
  const ros::Subscriber odom_sub =
      nh.subscribe<nav_msgs::Odometry>("/odom", 200, [&](const nav_msgs::Odometry::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        odom.push_back({m->header.stamp.toSec(), {m->pose.pose.position.x, m->pose.pose.position.y}});
        while (odom.size() > 20000) odom.pop_front();
      });

  const sensor_msgs::CameraInfo::ConstPtr info =
      ros::topic::waitForMessage<sensor_msgs::CameraInfo>("/camera/camera_info", nh, ros::Duration(20.0));
  if (!info) return fail("no /camera/camera_info within 20 s");
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf);
  std::optional<CameraModel> camera;
  std::string why;
  for (int i = 0; i < 100 && !camera && ros::ok(); ++i) {
    camera = cameraModelOf(*info, tf, "world", why);
    if (!camera) ros::Duration(0.1).sleep();
  }
  if (!camera) return fail(why);
  const Eigen::Vector3d axis = camera->worldFromOptical().linear().col(2);
  const double believed_tilt_deg = std::atan2(axis.y(), -axis.z()) * 180.0 / M_PI;

  actionlib::SimpleActionClient<omni_msgs::FollowPathAction> client("/omni_control/follow_path", false);
  if (!client.waitForServer(ros::Duration(20.0))) return fail("no /omni_control/follow_path within 20 s");
  const double h = 0.5 * o.side;
  const std::vector<Eigen::Vector2d> corners = {
      {o.cx - h, o.cy - h}, {o.cx + h, o.cy - h}, {o.cx + h, o.cy + h}, {o.cx - h, o.cy + h}, {o.cx - h, o.cy - h}};
  std::printf("driving to (%.2f, %.2f), then the %.2f m square about (%.2f, %.2f) at %.2f m/s\n", corners[0].x(),
              corners[0].y(), o.side, o.cx, o.cy, o.speed);
  if (!drive(client, {corners[0]}, o.speed, why)) return fail(why);
  {
    std::lock_guard<std::mutex> lock(mutex);
    recording = true;
  }
  if (!drive(client, {corners.begin() + 1, corners.end()}, o.speed, why)) return fail(why);
  ros::Duration(0.2).sleep();  // the last odometry after the last fix
  std::vector<Eigen::Vector2d> seen, wheels;
  {
    std::lock_guard<std::mutex> lock(mutex);
    recording = false;
    // The odometry at each fix's stamp, linearly between its two neighbours.
    for (const Stamped& f : fixes) {
      for (std::size_t i = 1; i < odom.size(); ++i) {
        const Stamped &a = odom[i - 1], &b = odom[i];
        if (a.t <= f.t && f.t <= b.t && b.t - a.t < 0.1) {
          const double s = b.t > a.t ? (f.t - a.t) / (b.t - a.t) : 0.0;
          seen.push_back(f.p);
          wheels.push_back(a.p + s * (b.p - a.p));
          break;
        }
      }
    }
  }
  TiltCheck r;
  try {
    r = checkTiltAgainstOdometry(*camera, marker_height, seen, wheels);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  std::printf("camera tilt %.3f deg as believed; against the odometry over %zu fixes:\n", believed_tilt_deg, r.samples);
  std::printf("  tilt error %+.2f deg (the true tilt minus the believed)\n", r.tilt_error_deg);
  std::printf("  shape: %.1f mm RMS from the odometry's after a similarity fit; %.1f mm with the tilt corrected\n",
              1e3 * r.shape_rms, 1e3 * r.corrected_rms);
  std::printf("  scale: the odometry's square %.4f x the camera's (not judged: camera height and mean wheel radius)\n",
              r.scale);
  if (std::abs(r.tilt_error_deg) <= o.tolerance_deg) {
    std::printf("OK: the tilt is within %.2f deg\n", o.tolerance_deg);
    return 0;
  }
  std::printf(
      "FIX: the camera's tilt looks %.2f deg %s than believed. Repeat the extrinsics from floor marks\n"
      "     (calibrate_extrinsics --camera-info ... --points ...), or set camera_tilt_deg:=%.2f, and verify again.\n",
      std::abs(r.tilt_error_deg), r.tilt_error_deg > 0 ? "larger" : "smaller", believed_tilt_deg + r.tilt_error_deg);
  return 1;
}

}  // namespace omni_vision
