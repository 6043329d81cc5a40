#include "omni_control/follower_ros.hpp"

#include <chrono>
#include <cmath>
#include <tuple>

#include <geometry_msgs/TransformStamped.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <visualization_msgs/Marker.h>

#include "omni_control/limit_params.hpp"
#include "omni_control/robot_footprint.hpp"
#include "omni_description/urdf_geometry.hpp"
#include "omni_description/msg_conversions.hpp"
#include "omni_description/guarded_thread.hpp"
#include "omni_description/ros_params.hpp"

namespace omni_control {

namespace {
using omni_description::ParameterError;
using omni_description::quaternionOf;
using omni_description::yawOf;
using omni_description::readParam;
using omni_description::readRange;

constexpr double kTimeEps = 1e-6;  // stamps are whole nanoseconds

PidGains readGains(const ros::NodeHandle& pnh, const std::string& ns, const PidGains& d) {
  PidGains g;
  g.kp = readRange(pnh, ns + "/kp", d.kp, 0.0, 50.0, false);
  g.ki = readRange(pnh, ns + "/ki", d.ki, 0.0, 50.0, false);
  g.kd = readRange(pnh, ns + "/kd", d.kd, 0.0, 5.0, false);
  g.integral_limit = readRange(pnh, ns + "/integral_limit", d.integral_limit, 0.0, 2.0, false);
  g.output_limit = readRange(pnh, ns + "/output_limit", d.output_limit, 0.0, 5.0, false);
  g.derivative_filter = readRange(pnh, ns + "/derivative_filter", d.derivative_filter, 0.0, 1.0, false);
  return g;
}

// Teleop outranks the follower; each keeps precedence for its timeout after its last command.
CommandMux readMux(const ros::NodeHandle& pnh) {
  return CommandMux({{"follower", 10, readRange(pnh, "follower_timeout", 0.1, 0.0, 10.0)},
                     {"teleop", 100, readRange(pnh, "teleop_timeout", 0.5, 0.0, 10.0)}});
}

Workspace readWorkspace(const ros::NodeHandle& pnh) {
  const std::vector<double> flat =
      readParam(pnh, "workspace", std::vector<double>{-0.7, 1.0, 0.7, 1.0, 0.7, 3.0, -0.7, 3.0});
  const double margin = readRange(pnh, "workspace_margin", 0.0, 0.0, 10.0, false);
  const std::string what = "parameter '" + pnh.resolveName("workspace") + "'";
  if (flat.size() < 6 || flat.size() % 2 != 0)
    throw ParameterError(what + " has " + std::to_string(flat.size()) +
                         " numbers; allowed: x, y pairs of at least three vertices in world (m)");
  std::vector<Eigen::Vector2d> vertices;
  for (std::size_t i = 0; i < flat.size(); i += 2) vertices.emplace_back(flat[i], flat[i + 1]);
  try {
    return Workspace(vertices, margin);
  } catch (const std::invalid_argument& e) {
    throw ParameterError(what + ": " + e.what());
  }
}

// The live-tunable values (cfg/FollowerParams.cfg) beside the configuration's: one list for
// both directions. `f(value, tunable)` is called for each pair.
template <typename F>
void forEachTunable(FollowerConfig& c, omni_control::FollowerParamsConfig& d, F f) {
  for (auto [gains, kp, ki, kd, integral_limit, output_limit, derivative_filter] :
       {std::tie(c.linear, d.linear_kp, d.linear_ki, d.linear_kd, d.linear_integral_limit, d.linear_output_limit,
                 d.linear_derivative_filter),
        std::tie(c.angular, d.angular_kp, d.angular_ki, d.angular_kd, d.angular_integral_limit,
                 d.angular_output_limit, d.angular_derivative_filter)}) {
    f(gains.kp, kp);
    f(gains.ki, ki);
    f(gains.kd, kd);
    f(gains.integral_limit, integral_limit);
    f(gains.output_limit, output_limit);
    f(gains.derivative_filter, derivative_filter);
  }
  f(c.xy_tolerance, d.xy_tolerance);
  f(c.yaw_tolerance, d.yaw_tolerance);
  f(c.settle_time, d.settle_time);
  f(c.feedforward_lead, d.feedforward_lead);
  f(c.max_lateral_acceleration, d.max_lateral_acceleration);
  f(c.max_jerk, d.max_jerk);
  f(c.corner_angle, d.corner_angle);
  f(c.corner_tolerance, d.corner_tolerance);
}

// Ends an action goal with its outcome: `result` filled for the path action, empty for move_base.
template <typename GoalHandle, typename Result>
void endGoal(GoalHandle gh, const GoalOutcome& o, const Result& result) {
  const auto status = gh.getGoalStatus().status;
  const bool live = status == actionlib_msgs::GoalStatus::ACTIVE || status == actionlib_msgs::GoalStatus::PENDING ||
                    status == actionlib_msgs::GoalStatus::PREEMPTING || status == actionlib_msgs::GoalStatus::RECALLING;
  if (!live) return;
  if (o.status == GoalStatus::Succeeded) gh.setSucceeded(result, o.text);
  else if (o.status == GoalStatus::Preempted) gh.setCanceled(result, o.text);
  else gh.setAborted(result, o.text);
}

geometry_msgs::PoseStamped toPoseStamped(const Pose2D& p, const std::string& frame, const ros::Time& stamp) {
  geometry_msgs::PoseStamped out;
  out.header.frame_id = frame;
  out.header.stamp = stamp;
  out.pose.position.x = p.x;
  out.pose.position.y = p.y;
  out.pose.orientation = quaternionOf(p.yaw);
  return out;
}

visualization_msgs::Marker pathMarker(const std::string& frame, const std::string& ns, int id, int type) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.color.a = 1.0f;
  return m;
}
}  // namespace

FollowerRos::FollowerRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh), pnh_(pnh), name_(name), mux_(readMux(pnh)) {
  rate_ = readRange(pnh_, "rate", 50.0, 0.0, 1000.0);
  world_frame_ = readParam<std::string>(pnh_, "world_frame", "world");
  if (world_frame_.empty()) throw ParameterError("parameter '" + pnh_.resolveName("world_frame") + "' is empty; allowed: a frame name");
  lockstep_ = readParam(pnh_, "lockstep", true) && ros::Time::isSimTime();
  if (lockstep_) {
    // The simulated camera's syncs say when its next frame comes: a step of its own then.
    camera_client_ = readParam<std::string>(pnh_, "camera_sync_client", "/sim_camera");
    if (!camera_client_.empty() && camera_client_[0] != '/') camera_client_ = "/" + camera_client_;
    LockstepConfig lc;
    lc.rate = rate_;
    lc.camera = !camera_client_.empty();
    lockstep_steps_.emplace(lc, [this](double now, const MeasuredPose& p) { return goals_.poseFresh(now, p); });
  }

  FollowerConfig c;
  c.limits.linear = readAxisLimits(pnh_, "trajectory/linear", c.limits.linear);
  c.limits.angular = readAxisLimits(pnh_, "trajectory/angular", c.limits.angular);
  c.linear = readGains(pnh_, "linear", c.linear);
  c.angular = readGains(pnh_, "angular", c.angular);
  c.feedforward_lead = readRange(pnh_, "feedforward_lead", c.feedforward_lead, 0.0, 1.0, false);
  c.xy_tolerance = readRange(pnh_, "xy_tolerance", c.xy_tolerance, 0.0, 0.5);
  c.yaw_tolerance = readRange(pnh_, "yaw_tolerance", c.yaw_tolerance, 0.0, 1.0);
  c.settle_time = readRange(pnh_, "settle_time", c.settle_time, 0.0, 10.0);
  c.pose_timeout = readRange(pnh_, "pose_timeout", c.pose_timeout, 0.0, kMaxPoseTimeout);
  c.max_future = readRange(pnh_, "max_future", c.max_future, 0.0, 1.0, false);
  c.lost_timeout = readRange(pnh_, "lost_timeout", c.lost_timeout, 0.0, 600.0);
  c.max_tracking_error = readRange(pnh_, "max_tracking_error", c.max_tracking_error, 0.0, 10.0);
  c.settle_timeout = readRange(pnh_, "settle_timeout", c.settle_timeout, 0.0, 600.0);
  c.max_lateral_acceleration = readRange(pnh_, "path/max_lateral_acceleration", c.max_lateral_acceleration, 0.0, 10.0);
  c.max_jerk = readRange(pnh_, "path/max_jerk", c.max_jerk, 0.0, 1000.0, false);
  c.corner_angle = readRange(pnh_, "path/corner_angle", c.corner_angle, 0.0, M_PI, false);
  c.corner_tolerance = readRange(pnh_, "path/corner_tolerance", c.corner_tolerance, 0.0, 1.0, false);
  const std::string error = goals_.setConfig(c);
  if (!error.empty()) throw ParameterError("parameter '" + pnh_.resolveName("") + "': " + error);
  goals_.area() = GoalArea(readWorkspace(pnh_));
  actual_path_.header.frame_id = world_frame_;

  // Navigation: the footprint radius from the URDF, the margins and timeouts from the config.
  NavigatorConfig nav;
  nav.inflation.safety_margin = readRange(pnh_, "navigation/safety_margin", nav.inflation.safety_margin, 0.0, 1.0, false);
  nav.inflation.unknown_traversable = readParam(pnh_, "navigation/unknown_traversable", false);
  nav.map_timeout = readRange(pnh_, "navigation/map_timeout", nav.map_timeout, 0.0, 10.0);
  nav.braking.deceleration = readRange(pnh_, "navigation/braking_deceleration", nav.braking.deceleration, 0.0, 20.0);
  nav.braking.margin = readRange(pnh_, "navigation/braking_margin", nav.braking.margin, 0.0, 1.0, false);
  map_wait_ = readRange(pnh_, "navigation/map_wait", map_wait_, 0.0, 60.0, false);
  blocked_timeout_ = readRange(pnh_, "navigation/blocked_timeout", blocked_timeout_, 0.0, 600.0);
  costmap_period_ = 1.0 / readRange(pnh_, "navigation/costmap_rate", 5.0, 0.0, 100.0);
  const std::string map_topic = readParam<std::string>(pnh_, "navigation/map_topic", "/omni_vision/obstacles");
  std::string urdf;
  if (!map_topic.empty() && nh_.getParam("robot_description", urdf) && !urdf.empty()) {
    try {
      nav.inflation.robot_radius =
          footprintRadius(omni_description::simModelFromUrdf(urdf, omni_description::defaultWheelJoints()));
    } catch (const std::exception& e) {
      throw ParameterError("parameter '" + nh_.resolveName("robot_description") + "': " + e.what());
    }
    navigation_ = true;
  } else if (!map_topic.empty()) {
    ROS_WARN("follower: no '%s': goals are not planned round obstacles", nh_.resolveName("robot_description").c_str());
  }
  if (const std::string e = navigator_.setConfig(nav); !e.empty())
    throw ParameterError("parameter '" + pnh_.resolveName("navigation") + "': " + e);
  hardware_status_ = readParam<std::string>(pnh_, "hardware_status", "control_loop: hardware");
  // A goal given at start (sim.launch's goal_x, goal_y, goal_yaw), in world: both coordinates
  // or none. Half a goal is ignored rather than completed with a made-up 0.
  const bool have_x = pnh_.hasParam("goal_x"), have_y = pnh_.hasParam("goal_y");
  if (have_x && have_y) {
    Pose2D goal;
    goal.x = readRange(pnh_, "goal_x", 0.0, -1e3, 1e3, false);
    goal.y = readRange(pnh_, "goal_y", 0.0, -1e3, 1e3, false);
    goal.yaw = readRange(pnh_, "goal_yaw", 0.0, -10.0, 10.0, false);
    const std::string why = goals_.area().check(goal);
    if (!why.empty()) throw ParameterError("parameters '" + pnh_.resolveName("goal_x") + "', 'goal_y': " + why);
    // With navigation it waits for the map, to be planned round the obstacles.
    if (navigation_) start_goal_ = goal;
    else goals_.setStartGoal(goal);
  } else if (have_x || have_y) {
    ROS_ERROR("follower: parameter '%s' is set without '%s': no goal from parameters (allowed: both or neither)",
              pnh_.resolveName(have_x ? "goal_x" : "goal_y").c_str(), pnh_.resolveName(have_x ? "goal_y" : "goal_x").c_str());
  }
  // Read once: a nodelet loaded again into a running manager must not rerun the goal.
  for (const char* name : {"goal_x", "goal_y", "goal_yaw"}) pnh_.deleteParam(name);
}

FollowerRos::~FollowerRos() { stop(); }

void FollowerRos::start() {
  running_ = true;
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_, nh_);
  cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 10);
  planned_pub_ = nh_.advertise<nav_msgs::Path>("omni_control/planned_path", 1, true);
  actual_pub_ = nh_.advertise<nav_msgs::Path>("omni_control/actual_path", 1, true);
  workspace_pub_ = nh_.advertise<visualization_msgs::Marker>("omni_control/workspace_marker", 1, true);
  goal_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("omni_control/goal", 1, true);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("omni_control/path_markers", 1, true);
  global_plan_pub_ = nh_.advertise<nav_msgs::Path>("omni_control/global_plan", 1, true);
  costmap_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("omni_control/costmap", 1, true);
  if (navigation_)
    map_sub_ = nh_.subscribe(readParam<std::string>(pnh_, "navigation/map_topic", "/omni_vision/obstacles"), 2,
                             &FollowerRos::onMap, this);
  if (lockstep_) sync_.advertise(nh_, name_);
  // The pose is handled on roscpp's network thread: it only stores the pose and wakes the
  // step, which in lockstep the simulator waits for.
  pose_sub_ = omni_description::subscribeInline(nh_, readParam<std::string>(pnh_, "pose_topic", "/omni_control/pose"), 20,
                                                &FollowerRos::onPose, this, inline_queue_);
  simple_goal_sub_ = nh_.subscribe("move_base_simple/goal", 5, &FollowerRos::onSimpleGoal, this);
  path_sub_ = nh_.subscribe("omni_control/path", 5, &FollowerRos::onPathTopic, this);
  clicked_sub_ = nh_.subscribe("clicked_point", 20, &FollowerRos::onClickedPoint, this);
  teleop_sub_ = nh_.subscribe(readParam<std::string>(pnh_, "teleop_topic", "/teleop/cmd_vel"), 10,
                              &FollowerRos::onTeleop, this, ros::TransportHints().tcpNoDelay());
  // The tracker's floor footprint (latched); "" runs on the workspace alone.
  const std::string footprint_topic = readParam<std::string>(pnh_, "footprint_topic", "/omni_vision/footprint");
  if (!footprint_topic.empty()) footprint_sub_ = nh_.subscribe(footprint_topic, 1, &FollowerRos::onFootprint, this);
  else footprint_status_ = "not used (footprint_topic is empty): the workspace alone applies";
  stop_srv_ = nh_.advertiseService("omni_control/stop", &FollowerRos::onStop, this);
  clear_srv_ = nh_.advertiseService("omni_control/clear_waypoints", &FollowerRos::onClearWaypoints, this);
  // The control loop's hardware health: a fault ends the goal (our own statuses come too,
  // and are dropped by name).
  if (!hardware_status_.empty())
    diagnostics_sub_ = nh_.subscribe("/diagnostics", 20, &FollowerRos::onDiagnostics, this);

  move_base_server_ = std::make_unique<MoveBaseServer>(nh_, "move_base", false);
  move_base_server_->registerGoalCallback([this](MoveBaseHandle gh) { onMoveBaseGoal(gh); });
  move_base_server_->registerCancelCallback([this](MoveBaseHandle gh) {
    if (cancel(gh)) gh.setCanceled(move_base_msgs::MoveBaseResult(), "canceled by the client");
  });
  move_base_server_->start();
  path_server_ = std::make_unique<PathServer>(nh_, "omni_control/follow_path", false);
  path_server_->registerGoalCallback([this](PathHandle gh) { onPathGoal(gh); });
  path_server_->registerCancelCallback([this](PathHandle gh) {
    if (cancel(gh)) gh.setCanceled(omni_msgs::FollowPathResult(), "canceled by the client");
  });
  path_server_->start();

  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<omni_control::FollowerParamsConfig>>(
      reconfigure_mutex_, pnh_);
  {
    // Start dynamic_reconfigure from the YAML values, not the .cfg defaults.
    FollowerConfig c = goals_.config();
    omni_control::FollowerParamsConfig d;
    forEachTunable(c, d, [](double& value, double& tunable) { tunable = value; });
    reconfigure_->updateConfig(d);
  }
  reconfigure_->setCallback([this](omni_control::FollowerParamsConfig& c, uint32_t l) { onReconfigure(c, l); });

  updater_ = std::make_unique<diagnostic_updater::Updater>(nh_, pnh_, name_);
  updater_->setHardwareID("trajectory_follower");
  updater_->add("follower", this, &FollowerRos::diagnose);
  publishWorkspace();

  if (lockstep_) {
    // The clock wakes the lockstep thread when it alone can make a step ready (a dead pose
    // source). The simulator's own /clock, past any remapping of a nodelet's handles; in a
    // process with use_sim_time roscpp already receives it, so this adds no connection.
    ros::NodeHandle clock_nh;
    clock_sub_ = omni_description::subscribeInline(clock_nh, "/clock", 10, &FollowerRos::onClock, this, inline_queue_);
    if (!camera_client_.empty())
      sim_sync_sub_ = omni_description::subscribeInline(clock_nh, "/sim/sync", 100, &FollowerRos::onSimSync, this, inline_queue_);
    lockstep_thread_ = omni_description::guardedThread("follower_step", [this] { runLockstep(); }, [this] { stopRobot(); });
    ROS_INFO("follower: lockstep with the simulator at %.0f Hz%s%s", rate_,
             camera_client_.empty() ? "" : ", and at each frame of ", camera_client_.c_str());
  } else {
    // A step on each pose as it comes, and one at least every period (a pose source gone
    // silent must still stop the robot): the timer restarts at each pose's step.
    timer_ = nh_.createTimer(ros::Duration(1.0 / rate_), [this](const ros::TimerEvent&) {
      std::lock_guard<std::mutex> step(step_mutex_);
      tick(ros::Time::now());  // read in the lock: steps in time order
    });
    pose_step_thread_ = omni_description::guardedThread("follower_pose_step", [this] {
      std::uint64_t seen = 0;
      while (running_ && ros::ok()) {
        {
          std::unique_lock<std::mutex> lock(mutex_);
          pose_cv_.wait(lock, [&] { return poses_ != seen || !running_; });
          seen = poses_;
        }
        if (!running_) break;
        std::lock_guard<std::mutex> step(step_mutex_);
        tick(ros::Time::now());
        timer_.setPeriod(ros::Duration(1.0 / rate_), true);
      }
    }, [this] { stopRobot(); });
  }
}

void FollowerRos::stop() {
  if (!running_.exchange(false)) return;
  timer_.stop();
  pose_sub_.shutdown();  // the inline callbacks: no more of them past this point
  map_sub_.shutdown();
  clock_sub_.shutdown();
  sim_sync_sub_.shutdown();
  {
    std::lock_guard<std::mutex> lock(mutex_);  // a waiter between its check and its wait still wakes
  }
  pose_cv_.notify_all();
  if (lockstep_thread_.joinable()) lockstep_thread_.join();
  if (pose_step_thread_.joinable()) pose_step_thread_.join();
}

// ---- inputs ----

void FollowerRos::onPose(const nav_msgs::Odometry::ConstPtr& msg) {
  const auto& p = msg->pose.pose;
  const double yaw = yawOf(p.orientation);  // NaN for a quaternion that is no rotation
  const bool finite = std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(yaw);
  if (msg->header.frame_id != world_frame_ || !finite) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++bad_poses_;
    ROS_WARN_THROTTLE(1.0, "follower: pose refused (frame '%s', want '%s'%s)", msg->header.frame_id.c_str(),
                      world_frame_.c_str(), finite ? "" : ", non-finite values or no rotation");
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const double stamp = msg->header.stamp.toSec();
  // In lockstep roscpp's clock may lag the newest /clock this class has seen.
  const double now = lockstep_ ? std::max(ros::Time::now().toSec(), sim_clock_) : ros::Time::now().toSec();
  if (classifyPose(goals_.config(), now, true, stamp) == PoseAge::Future) {
    // Refused, not stored: the last good pose ages out and pose_timeout stops the robot.
    ++bad_poses_;
    ++future_poses_;
    ROS_WARN_THROTTLE(1.0, "follower: pose refused: stamped %.3f s ahead of ROS time (allowed: max_future %.3f s)",
                      stamp - now, goals_.config().max_future);
    return;
  }
  // In lockstep a pose takes effect at a step, in the order they came (LockstepScheduler): an
  // odometry's pose and a fix's of the same instant may come together.
  if (lockstep_) {
    lockstep_steps_->addPose({Pose2D{p.position.x, p.position.y, yaw}, stamp});
  } else {
    pose_.pose = Pose2D{p.position.x, p.position.y, yaw};
    pose_.stamp = stamp;
  }
  ++poses_;
  ++wake_seq_;
  pose_cv_.notify_all();
}

void FollowerRos::onClock(const rosgraph_msgs::Clock::ConstPtr& msg) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Kept here too: roscpp sets ros::Time on another thread, maybe after this runs.
    const double clock = msg->clock.toSec();
    if (clock < sim_clock_ - kTimeEps) clock_step_ = 0.0;  // a new simulation
    else if (sim_clock_ > 0.0 && clock > sim_clock_ + kTimeEps)
      clock_step_ = clock_step_ > 0.0 ? std::min(clock_step_, clock - sim_clock_) : clock - sim_clock_;
    sim_clock_ = clock;
    if (wake_clock_ < 0.0 || sim_clock_ < wake_clock_ - kTimeEps) return;
    ++wake_seq_;
  }
  pose_cv_.notify_all();
}

void FollowerRos::onSimSync(const omni_msgs::SimSync::ConstPtr& msg) {
  const std::string& c = msg->client;
  if (c != camera_client_ && "/" + c != camera_client_) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    lockstep_steps_->addCameraSync(msg->until.toSec());
    ++wake_seq_;
  }
  pose_cv_.notify_all();
}

void FollowerRos::onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
  for (const auto& status : msg->status) {
    if (status.name != hardware_status_) continue;
    std::vector<GoalOutcome> outcomes;
    std::vector<GoalNotice> notices;
    std::vector<Finished> ended;
    HardwareGate::Change change;
    std::string reason;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      change = goals_.hardwareStatus(status.level, status.message, outcomes, notices);
      if (change == HardwareGate::Change::Refused) ++bad_diagnostics_;
      else if (goals_.hardware().faulted()) mux_.release(follower_input_);  // one zero goes out at the next step
      ended = claim(outcomes);
      reason = goals_.hardware().reason();
      if (change != HardwareGate::Change::None) force_diagnostics_ = true;
    }
    log(notices);
    if (change == HardwareGate::Change::Refused)
      ROS_WARN_THROTTLE(1.0, "follower: '%s' status refused: level %d is not a diagnostic level (0-3)",
                        hardware_status_.c_str(), static_cast<int>(status.level));
    else if (change == HardwareGate::Change::FaultBegan)
      ROS_ERROR("follower: %s; goals are refused until the hardware is OK", reason.c_str());
    else if (change == HardwareGate::Change::FaultEnded)
      ROS_INFO("follower: the hardware is OK again; goals are accepted (an ended goal has to be sent again)");
    finish(ended);
  }
}

void FollowerRos::onTeleop(const geometry_msgs::Twist::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  const Twist2D twist{msg->linear.x, msg->linear.y, msg->angular.z};
  if (!mux_.command(teleop_input_, twist, ros::Time::now().toSec())) {
    ++bad_teleop_;
    ROS_WARN_THROTTLE(1.0, "follower: teleop command (%g, %g, %g) refused: not finite", twist.vx, twist.vy, twist.wz);
  }
}

void FollowerRos::onFootprint(const geometry_msgs::PolygonStamped::ConstPtr& msg) {
  std::vector<Eigen::Vector2d> vertices;
  for (const auto& p : msg->polygon.points) vertices.emplace_back(p.x, p.y);
  std::string error;
  if (msg->header.frame_id != world_frame_)
    error = "the footprint is refused: its frame is '" + msg->header.frame_id + "', not '" + world_frame_ + "'";
  std::size_t allowed_vertices = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error.empty()) error = goals_.area().setFootprint(vertices);
    allowed_vertices = goals_.area().allowed().size();
    if (error.empty())
      footprint_status_ = "from " + footprint_sub_.getTopic() + ", " + std::to_string(vertices.size()) + " vertices" +
                          (allowed_vertices == 0 ? ": it does not overlap the workspace, no goal is allowed" : "");
    else
      footprint_status_ = error + " (the previous area stays)";
    force_diagnostics_ = true;
  }
  if (!error.empty()) {
    ROS_ERROR("follower: %s", error.c_str());
    return;
  }
  if (allowed_vertices == 0)
    ROS_ERROR("follower: the camera's floor footprint does not overlap the workspace: every goal will be refused");
  else
    ROS_INFO("follower: goals allowed in the workspace cut to the camera's floor footprint (%zu vertices)",
             allowed_vertices);
  publishWorkspace();
}

void FollowerRos::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  const auto& info = msg->info;
  const auto& q = info.origin.orientation;
  std::string why;
  if (msg->header.frame_id != world_frame_) why = "frame '" + msg->header.frame_id + "', not '" + world_frame_ + "'";
  else if (!(std::isfinite(info.resolution) && info.resolution > 0.0)) why = "resolution is not positive";
  else if (msg->data.size() != static_cast<std::size_t>(info.width) * info.height) why = "data size is not width x height";
  else if (std::abs(q.x) + std::abs(q.y) + std::abs(q.z) > 1e-6) why = "a rotated grid";
  else if (!std::isfinite(info.origin.position.x) || !std::isfinite(info.origin.position.y)) why = "origin is not finite";
  else if (msg->header.stamp.toSec() > ros::Time::now().toSec() + goals_.config().max_future)
    why = "stamped in the future";
  if (!why.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++bad_maps_;
    ROS_WARN_THROTTLE(5.0, "follower: obstacle map refused: %s", why.c_str());
    return;
  }
  GridGeometry g;
  g.resolution = info.resolution;
  g.origin = {info.origin.position.x, info.origin.position.y};
  g.width = static_cast<int>(info.width);
  g.height = static_cast<int>(info.height);
  OccupancyGrid grid(g, std::vector<std::int8_t>(msg->data.begin(), msg->data.end()));
  std::lock_guard<std::mutex> lock(mutex_);
  navigator_.setMap(std::move(grid), msg->header.stamp.toSec());
  new_map_ = true;
  ++maps_;
}

std::optional<Pose2D> FollowerRos::toWorld(const std::string& frame, const geometry_msgs::Pose& pose,
                                           std::string& reason) {
  if (frame.empty()) {
    reason = "no frame_id";
    return std::nullopt;
  }
  geometry_msgs::Pose in_world;
  try {
    // A goal is a place, not a moment: the newest transform (world -> map is static).
    tf2::doTransform(pose, in_world, tf_buffer_.lookupTransform(world_frame_, frame, ros::Time(0), ros::Duration(0.2)));
  } catch (const tf2::TransformException& e) {
    reason = "the frame '" + frame + "' is not known in '" + world_frame_ + "': " + e.what();
    return std::nullopt;
  }
  const auto& p = in_world.position;
  const auto& q = in_world.orientation;
  // Non-finite values survive the transform, so this check also catches a NaN goal.
  return poseFromQuaternion(p.x, p.y, p.z, q.x, q.y, q.z, q.w, reason);
}

bool FollowerRos::readPath(const nav_msgs::Path& msg, double max_speed, bool plan, PathGoal& path,
                           std::string& reason) {
  (void)plan;  // planned, or not, by submitPath
  // An empty path and a bad max_speed are the follower's to refuse (GoalLifecycle::submit).
  path = PathGoal();
  path.max_speed = max_speed;
  std::vector<double> stamps;
  for (std::size_t i = 0; i < msg.poses.size(); ++i) {
    const geometry_msgs::PoseStamped& p = msg.poses[i];
    // A pose without a frame is in the path's.
    const std::string& frame = p.header.frame_id.empty() ? msg.header.frame_id : p.header.frame_id;
    std::string why;
    const std::optional<Pose2D> pose = toWorld(frame, p.pose, why);
    if (!pose) {
      reason = "waypoint " + std::to_string(i) + ": " + why;
      return false;
    }
    path.waypoints.push_back({*pose, 0.0});
    stamps.push_back(p.header.stamp.toSec());
  }
  reason = readTiming(msg.header.stamp.toSec(), stamps, path);
  return reason.empty();
}

void FollowerRos::refuseInput(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  goals_.refuse(reason);
  force_diagnostics_ = true;
}

bool FollowerRos::submitPath(const PathGoal& given, const std::optional<Handle>& handle, const std::string& source,
                             std::string& reason, std::vector<Finished>& replaced, Planning planning) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = ros::Time::now().toSec();
  // Planned round the obstacles while the map runs (required: even without it).
  std::optional<NavigationPlan> plan;
  const bool map_runs = navigation_ && navigator_.hasMap();
  if (planning == Planning::Required || (planning == Planning::IfMapRuns && map_runs)) {
    std::string why;
    if (!navigation_) why = "no navigation: no obstacle map topic or no robot_description";
    else if (!navigator_.hasMap()) why = "no obstacle map yet";
    else if (!navigator_.mapFresh(now)) why = "the obstacle map is stale (" + std::to_string(now - navigator_.mapStamp()) + " s old)";
    else if (!goals_.poseFresh(now, pose_)) why = "no fresh pose of the robot (camera lost or not seeing it)";
    if (why.empty()) {
      plan = navigator_.plan(given, *pose_.pose, goals_.area());
      if (!plan->ok) why = plan->reason;
    }
    if (!why.empty()) {
      goals_.refuse(why);
      force_diagnostics_ = true;
      reason = why;
      return false;
    }
  }
  const PathGoal& path = plan ? plan->path : given;
  const GoalId id = handle ? next_id_++ : kNoClient;
  const GoalLifecycle::Submission s = goals_.submit(id, path, source, now, pose_);
  force_diagnostics_ = true;
  if (!s.accepted) {
    reason = s.reason;
    return false;
  }
  blocked_.clear();
  if (plan) {
    navigator_.follow(given, *plan);
    plan_to_publish_ = *plan;
  } else {
    navigator_.forget();
  }
  if (handle) handles_.emplace(id, *handle);
  if (s.replaced) replaced = claim({*s.replaced});
  const Pose2D& goal = given.last();
  ROS_INFO("follower: %s (%.3f, %.3f, %.1f deg)%s from %s%s",
           given.waypoints.size() == 1 ? "goal" : (std::to_string(given.waypoints.size()) + " waypoints to").c_str(),
           goal.x, goal.y, goal.yaw * 180.0 / M_PI, given.timed ? ", timed," : "", source.c_str(),
           plan ? (", planned round the obstacles: " + std::to_string(plan->path.waypoints.size()) + " waypoints, " +
                   std::to_string(plan->length) + " m").c_str()
                : "");
  return true;
}

void FollowerRos::onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  std::string reason;
  std::vector<Finished> replaced;
  const std::optional<Pose2D> goal = toWorld(msg->header.frame_id, msg->pose, reason);
  bool accepted = false;
  std::size_t clicked = 0;
  if (goal) {
    PathGoal path;
    {
      // The clicked waypoints end here; their headings turn from the robot's to the goal's.
      std::lock_guard<std::mutex> lock(mutex_);
      clicked = clicked_.points().size();
      path = clicked_.finish(pose_.pose ? *pose_.pose : *goal, *goal);
    }
    accepted = submitPath(path, std::nullopt, clicked ? "rviz waypoints" : "move_base_simple/goal", reason, replaced);
  } else {
    refuseInput(reason);
  }
  if (!accepted)
    ROS_WARN("follower: goal from %s refused%s: %s", simple_goal_sub_.getTopic().c_str(),
             clicked ? (" with its " + std::to_string(clicked) + " waypoints").c_str() : "", reason.c_str());
  publishWaypoints();
  finish(replaced);
}

void FollowerRos::onMoveBaseGoal(MoveBaseHandle handle) {
  std::string reason;
  std::vector<Finished> replaced;
  const geometry_msgs::PoseStamped& target = handle.getGoal()->target_pose;
  const std::optional<Pose2D> goal = toWorld(target.header.frame_id, target.pose, reason);
  if (!goal) refuseInput(reason);
  if (!goal || !submitPath(singleGoal(*goal), Handle(handle), "the move_base action", reason, replaced)) {
    ROS_WARN("follower: move_base goal refused: %s", reason.c_str());
    handle.setRejected(move_base_msgs::MoveBaseResult(), reason);
    return;
  }
  handle.setAccepted("goal accepted");
  finish(replaced);
}

void FollowerRos::onPathGoal(PathHandle handle) {
  std::string reason;
  std::vector<Finished> replaced;
  const auto goal = handle.getGoal();
  PathGoal path;
  bool accepted = readPath(goal->path, goal->max_speed, goal->plan, path, reason);
  if (!accepted) {
    refuseInput(reason);
  } else {
    accepted = submitPath(path, Handle(handle), "the follow_path action", reason, replaced,
                          goal->plan ? Planning::Required : Planning::Never);
  }
  if (!accepted) {
    ROS_WARN("follower: follow_path goal refused: %s", reason.c_str());
    omni_msgs::FollowPathResult result;
    result.message = reason;
    handle.setRejected(result, reason);
    return;
  }
  handle.setAccepted("path accepted");
  publishWaypoints();
  finish(replaced);
}

void FollowerRos::onPathTopic(const nav_msgs::Path::ConstPtr& msg) {
  std::string reason;
  std::vector<Finished> replaced;
  PathGoal path;
  bool accepted = readPath(*msg, 0.0, false, path, reason);
  if (!accepted) {
    refuseInput(reason);
  } else {
    accepted = submitPath(path, std::nullopt, path_sub_.getTopic(), reason, replaced);
  }
  if (!accepted) ROS_WARN("follower: path from %s refused: %s", path_sub_.getTopic().c_str(), reason.c_str());
  publishWaypoints();
  finish(replaced);
}

void FollowerRos::onClickedPoint(const geometry_msgs::PointStamped::ConstPtr& msg) {
  geometry_msgs::Pose p;
  p.position = msg->point;
  p.orientation.w = 1.0;
  std::string reason;
  std::optional<Pose2D> point = toWorld(msg->header.frame_id, p, reason);
  std::size_t count = 0;
  if (point) {
    std::lock_guard<std::mutex> lock(mutex_);
    reason = goals_.area().check(*point);
    if (reason.empty() && !clicked_.add({point->x, point->y}))
      reason = "at most " + std::to_string(WaypointCollector::kMaxPoints) + " waypoints";
    count = clicked_.points().size();
  }
  if (!reason.empty()) {
    ROS_WARN("follower: clicked waypoint refused: %s", reason.c_str());
    return;
  }
  ROS_INFO("follower: waypoint %zu at (%.3f, %.3f); a 2D Nav Goal ends the path", count, point->x, point->y);
  publishWaypoints();
}

bool FollowerRos::onClearWaypoints(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::size_t count = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    count = clicked_.points().size();
    clicked_.clear();
  }
  publishWaypoints();
  res.success = true;
  res.message = "cleared " + std::to_string(count) + " waypoints";
  return true;
}

bool FollowerRos::cancel(const Handle& handle) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = handles_.begin(); it != handles_.end(); ++it) {
    if (it->second != handle) continue;
    const GoalLifecycle::Cancel result = goals_.cancel(it->first);
    if (result == GoalLifecycle::Cancel::NotOurs) return false;
    handles_.erase(it);
    if (result == GoalLifecycle::Cancel::Active) mux_.release(follower_input_);
    return true;
  }
  return false;
}

bool FollowerRos::onStop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::vector<Finished> ended;
  bool was_busy = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ended = claim(goals_.stop("stopped by the omni_control/stop service", was_busy));
    mux_.release(follower_input_);
    force_diagnostics_ = true;
  }
  finish(ended);
  res.success = true;
  res.message = was_busy ? "goal stopped" : "no goal was running";
  ROS_INFO("follower: %s (stop service)", res.message.c_str());
  return true;
}

void FollowerRos::onReconfigure(omni_control::FollowerParamsConfig& d, uint32_t) {
  std::lock_guard<std::mutex> lock(mutex_);
  FollowerConfig c = goals_.config();
  forEachTunable(c, d, [](double& value, double& tunable) { value = tunable; });
  const std::string error = goals_.setConfig(c);
  if (!error.empty()) ROS_WARN("follower: reconfigure refused: %s", error.c_str());
}

std::vector<FollowerRos::Finished> FollowerRos::claim(const std::vector<GoalOutcome>& ended) {
  std::vector<Finished> out;
  for (const GoalOutcome& o : ended) {
    const auto it = handles_.find(o.id);
    if (it == handles_.end()) continue;  // nobody waits on it
    out.push_back({it->second, o});
    handles_.erase(it);
  }
  return out;
}

void FollowerRos::log(const std::vector<GoalNotice>& notices) {
  for (const GoalNotice& n : notices) {
    if (n.level == GoalNotice::Level::Error) ROS_ERROR("follower: %s", n.text.c_str());
    else if (n.level == GoalNotice::Level::Warn) ROS_WARN("follower: %s", n.text.c_str());
    else ROS_INFO("follower: %s", n.text.c_str());
  }
}

// Ends action goals outside our lock (actionlib takes its own).
void FollowerRos::finish(const std::vector<Finished>& ended) {
  for (const Finished& f : ended) {
    if (const auto* gh = std::get_if<MoveBaseHandle>(&f.handle)) {
      endGoal(*gh, f.outcome, move_base_msgs::MoveBaseResult());
      continue;
    }
    const PathResult& r = f.outcome.result;
    omni_msgs::FollowPathResult result;
    result.rms_error = r.rms_error;
    result.max_error = r.max_error;
    result.final_position_error = r.final_position_error;
    result.final_yaw_error = r.final_yaw_error;
    result.duration = r.duration;
    if (r.final_pose) result.final_pose = toPoseStamped(*r.final_pose, world_frame_, ros::Time::now());
    result.message = f.outcome.text;
    endGoal(std::get<PathHandle>(f.handle), f.outcome, result);
  }
}

// ---- the control step ----

void FollowerRos::tick(const ros::Time& stamp, double sync_until) {
  const double now = stamp.toSec();
  std::vector<Finished> ended;
  std::vector<GoalNotice> notices;
  std::optional<Twist2D> command;
  std::optional<Handle> feedback_handle;
  move_base_msgs::MoveBaseFeedback move_base_feedback;
  omni_msgs::FollowPathFeedback path_feedback;
  std::optional<visualization_msgs::MarkerArray> markers;
  bool new_plan = false, publish_actual = false, waypoints_changed = false;
  std::optional<geometry_msgs::PoseStamped> goal_msg;  // a goal that started now
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++ticks_;
    const std::optional<std::size_t> in_control = mux_.active(now);
    double hold_timeout = -1.0;
    const std::string hold = navigate(now, hold_timeout, notices);
    GoalLifecycle::Step step = goals_.step(now, pose_, in_control && *in_control == teleop_input_, hold, hold_timeout);
    last_output_ = step.output;
    new_plan = step.new_plan;
    notices.insert(notices.end(), step.notices.begin(), step.notices.end());
    ended = claim(step.ended);
    if (step.notable) force_diagnostics_ = true;
    waypoints_changed = step.started.has_value() || !step.ended.empty();  // the waypoints shown change
    if (step.started) {
      goal_msg = toPoseStamped(*step.started, world_frame_, stamp);
      actual_path_.poses.clear();
    }

    if (last_output_.active) mux_.command(follower_input_, last_output_.body, now);
    else mux_.release(follower_input_);
    command = mux_.update(now);

    const bool busy = goals_.follower().busy();
    if (busy && pose_.pose) {
      if (ticks_ % 5 == 0) {
        actual_path_.header.stamp = stamp;
        actual_path_.poses.push_back(toPoseStamped(*pose_.pose, world_frame_, ros::Time(pose_.stamp)));
        publish_actual = true;
      }
      const auto active = handles_.find(goals_.activeId());
      if (active != handles_.end() && ticks_ % 5 == 0) {
        const geometry_msgs::PoseStamped pose = toPoseStamped(*pose_.pose, world_frame_, ros::Time(pose_.stamp));
        move_base_feedback.base_position = pose;
        path_feedback.current_pose = pose;
        path_feedback.progress = last_output_.progress;
        path_feedback.tracking_error = last_output_.position_error;
        path_feedback.reference = toPoseStamped(last_output_.reference, world_frame_, ros::Time(pose_.stamp));
        path_feedback.dist_to_goal = last_output_.goal_distance;
        path_feedback.angle_to_goal = wrapAngle(goals_.follower().goal().yaw - pose_.pose->yaw);
        feedback_handle = active->second;
      }
    } else if (step.state_changed && pose_.pose) {
      actual_path_.poses.push_back(toPoseStamped(*pose_.pose, world_frame_, ros::Time(pose_.stamp)));
      publish_actual = true;
    }
    // The reference and the path ahead at 10 Hz while a path runs; cleared once when it ends.
    if ((busy && ticks_ % 5 == 0) || (!busy && progress_shown_)) {
      markers = progressMarkers(stamp);
      progress_shown_ = busy;
    }
    if (command) ++published_;
    if (navigation_ && navigator_.hasMap() && now - last_costmap_ >= costmap_period_ &&
        navigator_.inflated().geometry().cellCount() > 0) {
      last_costmap_ = now;
      const InflatedGrid& inflated = navigator_.inflated();
      const GridGeometry& g = inflated.geometry();
      nav_msgs::OccupancyGrid m;
      m.header.frame_id = world_frame_;
      m.header.stamp = ros::Time(navigator_.mapStamp());
      m.info.resolution = static_cast<float>(g.resolution);
      m.info.width = static_cast<std::uint32_t>(g.width);
      m.info.height = static_cast<std::uint32_t>(g.height);
      m.info.origin.position.x = g.origin.x();
      m.info.origin.position.y = g.origin.y();
      m.info.origin.orientation.w = 1.0;
      const std::vector<std::int8_t> cost = inflated.costmap();
      m.data.assign(cost.begin(), cost.end());
      costmap_to_publish_ = std::move(m);
    }
  }
  log(notices);
  if (command) {
    geometry_msgs::Twist msg;
    msg.linear.x = command->vx;
    msg.linear.y = command->vy;
    msg.angular.z = command->wz;
    cmd_pub_.publish(msg);
  }
  // In lockstep the simulator waits for this step's command and sync: both go before the
  // paths, feedback and diagnostics.
  if (sync_until >= 0.0) sendSync(sync_until);
  if (goal_msg) goal_pub_.publish(*goal_msg);
  publishNavigation(stamp);
  if (new_plan) publishPlannedPath();
  if (publish_actual) {
    // Copied out, published unlocked: a publish takes roscpp's topic lock, and the fusion's
    // publish holds that lock while it runs onPose inline, which takes mutex_.
    nav_msgs::Path actual;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      actual = actual_path_;
    }
    actual_pub_.publish(actual);
  }
  finish(ended);
  if (waypoints_changed) publishWaypoints();
  if (markers) markers_pub_.publish(*markers);
  if (feedback_handle) {
    if (auto* gh = std::get_if<MoveBaseHandle>(&*feedback_handle)) gh->publishFeedback(move_base_feedback);
    else std::get<PathHandle>(*feedback_handle).publishFeedback(path_feedback);
  }
  bool force = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::swap(force, force_diagnostics_);
  }
  if (force) updater_->force_update();
  else updater_->update();
}

std::string FollowerRos::navigate(double now, double& hold_timeout, std::vector<GoalNotice>& notices) {
  hold_timeout = -1.0;
  if (!navigation_) return "";
  if (first_tick_ < 0.0) first_tick_ = now;
  // The goal from parameters: planned once a map runs; with no map within map_wait, as it is.
  if (start_goal_ && goals_.poseFresh(now, pose_) && !goals_.busy()) {
    const bool fresh_map = navigator_.mapFresh(now);
    if (fresh_map || (!navigator_.hasMap() && now - first_tick_ > map_wait_)) {
      const PathGoal goal = singleGoal(*start_goal_);
      start_goal_.reset();
      std::optional<NavigationPlan> plan;
      std::string why = goals_.area().check(goal.last());
      if (why.empty() && fresh_map) {
        plan = navigator_.plan(goal, *pose_.pose, goals_.area());
        if (!plan->ok) why = plan->reason;
      }
      GoalLifecycle::Submission s;
      if (why.empty()) {
        s = goals_.submit(kNoClient, plan ? plan->path : goal, "parameters", now, pose_);
        why = s.reason;
      } else {
        goals_.refuse(why);
      }
      if (!s.accepted) {
        notices.push_back({GoalNotice::Level::Error, "goal from parameters refused: " + why});
      } else if (plan) {
        navigator_.follow(goal, *plan);
        plan_to_publish_ = *plan;
        notices.push_back({GoalNotice::Level::Info, "goal from parameters, planned round the obstacles"});
      } else {
        notices.push_back({GoalNotice::Level::Warn, "no obstacle map after " + std::to_string(map_wait_) +
                                                        " s: the goal from parameters runs as it is"});
      }
      force_diagnostics_ = true;
    }
  }
  if (!navigator_.following()) return "";
  if (!goals_.busy()) {
    navigator_.forget();
    blocked_.clear();
    return "";
  }
  if (goals_.pending() || !pose_.pose) return "";  // braking to start a new plan, or no pose yet
  if (!navigator_.mapFresh(now)) {
    // One wording for the whole hold (its timeout runs while the reason stays the same).
    char text[96];
    std::snprintf(text, sizeof text, "obstacle map stale (older than map_timeout %.2f s)", navigator_.config().map_timeout);
    return text;
  }
  if (!new_map_) {
    if (!blocked_.empty()) hold_timeout = blocked_timeout_;
    return blocked_;
  }
  new_map_ = false;
  PathGoal remaining;
  Navigator::Check c;
  if (blocked_.empty()) {
    const Twist2D& v = last_output_.reference_velocity;
    c = navigator_.check(*pose_.pose, Eigen::Vector2d(v.vx, v.vy), last_output_.progress, goals_.area());
    if (c.action == Navigator::Action::Continue) return "";
    remaining = c.remaining;
  } else {
    remaining = blocked_remaining_;
  }
  // The way ahead is blocked (or no way was found yet): plan the goal's remaining waypoints from here.
  NavigationPlan plan = navigator_.plan(remaining, *pose_.pose, goals_.area());
  if (plan.ok) {
    const GoalLifecycle::Submission s = goals_.replan(plan.path, now, pose_);
    if (s.accepted) {
      navigator_.follow(remaining, plan);
      plan_to_publish_ = plan;
      ++replans_;
      char text[200];
      if (blocked_.empty())
        std::snprintf(text, sizeof text, "an obstacle on the way %.2f m ahead (%s): planned again, %.2f m", c.blockage.distance,
                      toString(c.action), plan.length);
      else
        std::snprintf(text, sizeof text, "a way past the obstacles: planned again, %.2f m", plan.length);
      notices.push_back({GoalNotice::Level::Info, text});
      blocked_.clear();
      force_diagnostics_ = true;
      return "";
    }
    plan.reason = s.reason;
  }
  if (blocked_.empty()) {
    notices.push_back({GoalNotice::Level::Warn, "no way past the obstacles (" + plan.reason + "); holding"});
    force_diagnostics_ = true;
  }
  blocked_ = "no way past the obstacles (" + plan.reason + ")";
  blocked_remaining_ = remaining;
  hold_timeout = blocked_timeout_;
  return blocked_;
}

void FollowerRos::publishNavigation(const ros::Time& stamp) {
  std::optional<NavigationPlan> plan;
  std::optional<nav_msgs::OccupancyGrid> costmap;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::swap(plan, plan_to_publish_);
    std::swap(costmap, costmap_to_publish_);
  }
  if (costmap) costmap_pub_.publish(*costmap);
  if (!plan) return;
  nav_msgs::Path msg;
  msg.header.frame_id = world_frame_;
  msg.header.stamp = stamp;
  for (const Pose2D& p : plan->poses) msg.poses.push_back(toPoseStamped(p, world_frame_, stamp));
  global_plan_pub_.publish(msg);
}

void FollowerRos::sendSync(double until) {
  std::uint64_t published = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    published = published_;
  }
  sync_.send(until, published);
}

// In simulation: the steps as LockstepScheduler decides them, each at its simulated time,
// and the simulator let on after each step's command.
void FollowerRos::runLockstep() {
  using Action = LockstepDecision::Action;
  using Note = LockstepDecision::Note;
  auto wall = [] { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); };
  while (running_ && ros::ok() && ros::Time::now().isZero())
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  double target = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    target = lockstep_steps_->start(std::max(ros::Time::now().toSec(), sim_clock_), wall());
  }
  sendSync(target);
  while (running_ && ros::ok()) {
    LockstepInput in;
    LockstepDecision d;
    std::uint64_t seen = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // From here on a clock at or past the step's time wakes this thread (onClock).
      wake_clock_ = lockstep_steps_->wakeTime();
      seen = wake_seq_;
      in.clock = std::max(ros::Time::now().toSec(), sim_clock_);
      in.wall = wall();
      in.clock_step = clock_step_;
      in.since_sync = sync_.sinceSent();
      d = lockstep_steps_->decide(in);
      if (d.pose) pose_ = *d.pose;
      target = lockstep_steps_->target();
    }
    switch (d.note) {
      case Note::None: break;
      case Note::ClockWentBack:
        ROS_WARN("follower: simulated time went back from %.3f to %.3f s; joining again", d.clock_was, in.clock);
        break;
      case Note::CameraStuck:
        ROS_WARN("follower: the camera (%s) did not move on from its frame at %.3f s; stepping without it",
                 camera_client_.c_str(), d.time);
        break;
      case Note::CameraSilentSince:
      case Note::CameraSilentYet:
        ROS_WARN("follower: no sync of the camera (%s) %s; stepping without it until it syncs", camera_client_.c_str(),
                 d.note == Note::CameraSilentSince ? "since its last frame" : "yet");
        break;
    }
    if (d.action == Action::Step) {
      tick(ros::Time(d.time), d.until);
      continue;
    }
    if (d.action == Action::Sync) {
      sendSync(d.until);
      continue;
    }
    if (in.since_sync > 1.0) {
      std::lock_guard<std::mutex> lock(mutex_);
      ROS_WARN_THROTTLE(5.0, "follower: step at %.3f s waits for the simulator (clock %.3f s, pose of %.3f s)", target,
                        in.clock, pose_.stamp);
    }
    if (d.resend) sendSync(target);  // a sync lost while connections were being made
    // Until a pose, the camera's sync, or the clock at the step's time (a dead pose source),
    // came since the decision. The timeout is for the scheduler's wall-time rules: a late
    // pose, a lost sync, a silent camera.
    std::unique_lock<std::mutex> lock(mutex_);
    pose_cv_.wait_for(lock, std::chrono::milliseconds(20), [&] { return wake_seq_ != seen || !running_; });
  }
}

void FollowerRos::stopRobot() {
  if (cmd_pub_) cmd_pub_.publish(geometry_msgs::Twist());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // roscpp sends it on its own threads
}

// ---- outputs ----

void FollowerRos::publishPlannedPath() {
  nav_msgs::Path path;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const PathTrajectory& traj = goals_.follower().trajectory();
    const double t0 = goals_.follower().trajectoryStart();
    path.header.frame_id = world_frame_;
    path.header.stamp = ros::Time(t0);
    // Every 20 ms of the trajectory: at 0.4 m/s, 8 mm apart (for rviz, and the tests' distance from the path).
    const int n = std::max(2, static_cast<int>(std::ceil(traj.duration() / 0.02)) + 1);
    for (int i = 0; i < n; ++i) {
      const double t = traj.duration() * i / (n - 1);
      path.poses.push_back(toPoseStamped(traj.at(t).pose, world_frame_, ros::Time(t0 + t)));
    }
  }
  planned_pub_.publish(path);
}

// Where goals are allowed: the workspace cut to the camera's floor footprint (the workspace
// alone without one); no points when nothing is allowed.
void FollowerRos::publishWorkspace() {
  std::vector<Eigen::Vector2d> allowed;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    allowed = goals_.area().allowed();
  }
  visualization_msgs::Marker m;
  m.header.frame_id = world_frame_;
  m.ns = "workspace";
  m.type = visualization_msgs::Marker::LINE_STRIP;
  m.action = allowed.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.color.r = 1.0f;
  m.color.g = 0.6f;
  m.color.a = 1.0f;
  m.scale.x = 0.015;
  for (std::size_t i = 0; !allowed.empty() && i <= allowed.size(); ++i) {
    const Eigen::Vector2d& v = allowed[i % allowed.size()];
    geometry_msgs::Point p;
    p.x = v.x();
    p.y = v.y();
    m.points.push_back(p);
  }
  workspace_pub_.publish(m);
  publishWaypoints();
}

void FollowerRos::publishWaypoints() {
  std::vector<Eigen::Vector2d> points, allowed;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    allowed = goals_.area().allowed();
    points = clicked_.points();
    if (points.empty() && goals_.follower().busy())
      for (const PathWaypoint& w : goals_.follower().path().waypoints) points.emplace_back(w.pose.x, w.pose.y);
  }
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;
  clear.ns = "waypoints";
  array.markers.push_back(clear);
  visualization_msgs::Marker dots = pathMarker(world_frame_, "waypoints", 0, visualization_msgs::Marker::SPHERE_LIST);
  dots.scale.x = dots.scale.y = dots.scale.z = 0.03;
  dots.color.r = 0.2f, dots.color.g = 0.6f, dots.color.b = 1.0f;
  for (std::size_t i = 0; i < points.size(); ++i) {
    geometry_msgs::Point p;
    p.x = points[i].x();
    p.y = points[i].y();
    dots.points.push_back(p);
    visualization_msgs::Marker label =
        pathMarker(world_frame_, "waypoints", static_cast<int>(i) + 1, visualization_msgs::Marker::TEXT_VIEW_FACING);
    label.pose.position = p;
    label.pose.position.z = 0.06;
    label.scale.z = 0.06;
    label.color.r = label.color.g = label.color.b = 1.0f;
    label.text = std::to_string(i + 1);
    array.markers.push_back(label);
  }
  if (!points.empty()) array.markers.push_back(dots);
  // The allowed area filled, faintly: rviz's "Publish Point" only takes a point on something
  // drawn, and this is where waypoints are allowed. A fan: exact for a convex area (the default).
  if (allowed.size() >= 3) {
    visualization_msgs::Marker fill =
        pathMarker(world_frame_, "waypoints", -1, visualization_msgs::Marker::TRIANGLE_LIST);
    fill.scale.x = fill.scale.y = fill.scale.z = 1.0;
    fill.color.r = 1.0f, fill.color.g = 0.6f, fill.color.a = 0.12f;
    for (std::size_t i = 1; i + 1 < allowed.size(); ++i)
      for (const Eigen::Vector2d* v : {&allowed[0], &allowed[i], &allowed[i + 1]}) {
        geometry_msgs::Point q;
        q.x = v->x();
        q.y = v->y();
        fill.points.push_back(q);
      }
    array.markers.push_back(fill);
  }
  markers_pub_.publish(array);
}

visualization_msgs::MarkerArray FollowerRos::progressMarkers(const ros::Time& stamp) const {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker reference = pathMarker(world_frame_, "reference", 0, visualization_msgs::Marker::SPHERE);
  visualization_msgs::Marker ahead = pathMarker(world_frame_, "remaining path", 0, visualization_msgs::Marker::LINE_STRIP);
  const PoseFollower& follower = goals_.follower();
  if (!follower.busy()) {
    reference.action = ahead.action = visualization_msgs::Marker::DELETE;
  } else {
    reference.pose.position.x = last_output_.reference.x;
    reference.pose.position.y = last_output_.reference.y;
    reference.scale.x = reference.scale.y = reference.scale.z = 0.04;
    reference.color.r = 1.0f, reference.color.g = 0.2f, reference.color.b = 0.2f;
    ahead.scale.x = 0.01;
    ahead.color.g = 1.0f, ahead.color.b = 0.4f;
    const PathTrajectory& traj = follower.trajectory();
    const double from = std::clamp(stamp.toSec() - follower.trajectoryStart(), 0.0, traj.duration());
    const int n = std::max(2, static_cast<int>(std::ceil((traj.duration() - from) / 0.05)) + 1);
    for (int i = 0; i < n; ++i) {
      const Pose2D p = traj.at(from + (traj.duration() - from) * i / (n - 1)).pose;
      geometry_msgs::Point q;
      q.x = p.x;
      q.y = p.y;
      ahead.points.push_back(q);
    }
  }
  array.markers.push_back(reference);
  array.markers.push_back(ahead);
  return array;
}

void FollowerRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = ros::Time::now().toSec();
  const PoseFollower& follower = goals_.follower();
  const FollowerState state = follower.state();
  using diagnostic_msgs::DiagnosticStatus;
  if (state == FollowerState::Holding)
    stat.summary(DiagnosticStatus::WARN, follower.holdReason() + ": stopped, holding the goal");
  else if (goals_.hardware().faulted())
    stat.summary(DiagnosticStatus::WARN, goals_.hardware().reason() + ": goals refused");
  else if (state == FollowerState::Aborted)
    stat.summary(DiagnosticStatus::WARN, "goal aborted: " + follower.abortReason());
  else
    stat.summary(DiagnosticStatus::OK, toString(state));
  stat.add("state", toString(state));
  stat.add("last outcome", goals_.lastOutcome());
  stat.add("pose age (s)", pose_.pose ? now - pose_.stamp : -1.0);
  stat.add("goals accepted", goals_.counters().accepted);
  stat.add("goals refused", goals_.counters().refused);
  stat.add("last refusal", goals_.lastRefusal());
  stat.add("camera footprint", footprint_status_);
  stat.add("poses refused", bad_poses_);
  stat.add("poses refused: from the future", future_poses_);
  stat.add("hardware", hardware_status_.empty() ? std::string("not watched") : goals_.hardware().status());
  stat.add("goals aborted by hardware faults", goals_.counters().hardware_aborts);
  stat.add("hardware statuses refused", bad_diagnostics_);
  stat.add("teleop commands refused", bad_teleop_);
  const auto in_control = mux_.active(now);
  stat.add("in control", in_control ? mux_.inputs()[*in_control].name : std::string("none"));
  if (follower.busy()) {
    stat.add("goal", std::to_string(follower.goal().x) + ", " + std::to_string(follower.goal().y));
    stat.add("waypoints", follower.path().waypoints.size());
    stat.add("progress", last_output_.progress);
    stat.add("tracking error (m)", last_output_.position_error);
    stat.add("distance to goal (m)", last_output_.goal_distance);
  }
  stat.add("tracking error RMS / max (m)", std::to_string(follower.stats().rms) + " / " + std::to_string(follower.stats().max));
  stat.add("clicked waypoints", clicked_.points().size());
  stat.add("lockstep", lockstep_);
  if (!navigation_) {
    stat.add("navigation", "off (no map topic or no robot_description)");
  } else {
    stat.add("navigation", navigator_.following() ? (blocked_.empty() ? "following a plan" : blocked_)
                                                  : std::string("no planned goal"));
    stat.add("obstacle map age (s)", navigator_.hasMap() ? now - navigator_.mapStamp() : -1.0);
    stat.add("obstacle maps received / refused", std::to_string(maps_) + " / " + std::to_string(bad_maps_));
    stat.add("plans made again on the way", replans_);
    stat.add("footprint radius + margin (m)",
             navigator_.config().inflation.robot_radius + navigator_.config().inflation.safety_margin);
  }
}

}  // namespace omni_control
