#include "omni_control/control_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include <nav_msgs/Odometry.h>
#include <sensor_msgs/JointState.h>

#include "omni_control/limit_params.hpp"
#include "omni_control/wheel_calibration.hpp"
#include "omni_description/guarded_thread.hpp"
#include "omni_description/msg_conversions.hpp"
#include "omni_description/ros_params.hpp"
#include "omni_description/urdf_geometry.hpp"

namespace omni_control {

using omni_description::defaultWheelJoints;
using omni_description::ParameterError;
using omni_description::readParam;
using omni_description::readRange;
using omni_description::simModelFromUrdf;
using omni_description::wheelGeometryFromUrdf;

namespace {

std::vector<double> readCovariance(const ros::NodeHandle& pnh, const std::string& name,
                                   const std::vector<double>& fallback) {
  std::vector<double> diag = readParam(pnh, name, fallback);
  if (diag.size() != 6)
    throw ParameterError("parameter '" + pnh.resolveName(name) + "' has " +
                         std::to_string(diag.size()) + " values; allowed: 6 (x y z roll pitch yaw)");
  for (double v : diag)
    if (!(std::isfinite(v) && v >= 0.0))
      throw ParameterError("parameter '" + pnh.resolveName(name) + "' holds " + std::to_string(v) +
                           "; allowed: finite values >= 0");
  return diag;
}

void fillCovariance(boost::array<double, 36>& cov, const std::vector<double>& diag) {
  cov.fill(0.0);
  for (std::size_t i = 0; i < 6; ++i) cov[i * 7] = diag[i];
}

BaseControllerConfig readControllerConfig(const ros::NodeHandle& pnh) {
  const BaseControllerConfig d;
  BaseControllerConfig c;
  c.linear = readAxisLimits(pnh, "linear", d.linear);
  c.angular = readAxisLimits(pnh, "angular", d.angular);
  c.linear_stop_deceleration = readRange(pnh, "linear/stop_deceleration", d.linear_stop_deceleration, 0.0, 1000.0);
  c.angular_stop_deceleration = readRange(pnh, "angular/stop_deceleration", d.angular_stop_deceleration, 0.0, 1000.0);
  c.max_wheel_speed = readRange(pnh, "max_wheel_speed", d.max_wheel_speed, 0.0, 1000.0);
  c.cmd_timeout = readRange(pnh, "cmd_vel_timeout", d.cmd_timeout, 0.0, kMaxCmdTimeout);
  c.sanity_factor = readRange(pnh, "sanity_factor", d.sanity_factor, 1.0, 1000.0, false);
  return c;
}

RunawayParams readRunawayParams(const ros::NodeHandle& pnh) {
  const RunawayParams d;
  RunawayParams p;
  p.min_command = readRange(pnh, "runaway/min_command", d.min_command, 0.0, 10.0, false);
  p.against_speed = readRange(pnh, "runaway/against_speed", d.against_speed, 0.0, 10.0);
  p.over_speed = readRange(pnh, "runaway/over_speed", d.over_speed, 0.0, 100.0);
  p.cycles = readParam(pnh, "runaway/cycles", d.cycles);
  if (const std::string e = validate(p); !e.empty()) throw ParameterError(e);
  return p;
}

WheelTestLimits readWheelTestLimits(const ros::NodeHandle& pnh) {
  const WheelTestLimits d;
  WheelTestLimits l;
  l.max_speed = readRange(pnh, "wheel_test/max_speed", d.max_speed, 0.0, 1.0);
  l.max_angle = readRange(pnh, "wheel_test/max_angle", d.max_angle, 0.0, M_PI);
  l.max_timeout = readRange(pnh, "wheel_test/max_timeout", d.max_timeout, 0.0, 10.0);
  l.settle = readRange(pnh, "wheel_test/settle", d.settle, 0.0, 5.0, false);
  l.release = readRange(pnh, "wheel_test/release", d.release, 0.0, 1.0);
  l.moving_fraction = readRange(pnh, "wheel_test/moving_fraction", d.moving_fraction, 0.0, 1.0);
  return l;
}

// A wheel standing still enough to re-arm the drives after a runaway stop (rad/s).
constexpr double kStillSpeed = 0.1;

const char* levelName(omni_hw::HardwareHealth::Level level) {
  switch (level) {
    case omni_hw::HardwareHealth::Level::Ok: return "ok";
    case omni_hw::HardwareHealth::Level::Warn: return "warn";
    case omni_hw::HardwareHealth::Level::Error: return "error";
  }
  return "?";
}

}  // namespace

ControlLoop::ControlLoop(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), hardware_loader_("omni_hw", "omni_hw::HardwarePlugin"), diagnostics_(nh, pnh),
      timing_(1.0) {
  loop_rate_ = readRange(pnh_, "loop_rate", 500.0, 0.0, 5000.0);
  joint_states_period_ = 1.0 / readRange(pnh_, "joint_states_rate", 50.0, 0.0, loop_rate_);
  odom_period_ = 1.0 / readRange(pnh_, "odom_rate", 50.0, 0.0, loop_rate_);
  timing_ = omni_hw::LoopTimingStats(1.0 / loop_rate_, static_cast<std::size_t>(loop_rate_ * 10));
  odom_frame_ = readParam<std::string>(pnh_, "odom_frame", "odom");
  base_frame_ = readParam<std::string>(pnh_, "base_frame", "base_link");
  publish_tf_ = readParam(pnh_, "publish_tf", true);
  inconsistency_warn_ = readRange(pnh_, "inconsistency_warn", 0.05, 0.0, 10.0);
  pose_covariance_ = readCovariance(pnh_, "pose_covariance_diagonal", {1e-4, 1e-4, 1e6, 1e6, 1e6, 1e-3});
  twist_covariance_ = readCovariance(pnh_, "twist_covariance_diagonal", {1e-4, 1e-4, 1e6, 1e6, 1e6, 1e-3});

  // Geometry lives once, in the URDF.
  std::string urdf;
  if (!nh_.getParam("robot_description", urdf))
    throw ParameterError("parameter '" + nh_.resolveName("robot_description") +
                         "' is not set; load the URDF (omni_description/urdf/omni.urdf)");
  const auto joint_names = readParam(pnh_, "joints", defaultWheelJoints());
  nominal_wheels_ = wheelGeometryFromUrdf(urdf, joint_names, base_frame_);
  const OmniKinematics kinematics = readKinematics();
  const omni_description::SimRobotModel sim_model = simModelFromUrdf(urdf, joint_names, base_frame_);
  controller_ = std::make_unique<BaseController>(kinematics, readControllerConfig(pnh_));
  odometry_ = std::make_unique<WheelOdometry>(kinematics);

  // The hardware, loaded by name as ros_control loads a RobotHW.
  const std::string hardware = readParam<std::string>(pnh_, "hardware", "loopback");
  if (!hardware_loader_.isClassAvailable(hardware)) {
    std::string allowed;
    for (const auto& t : hardware_loader_.getDeclaredClasses()) allowed += (allowed.empty() ? "" : ", ") + t;
    throw ParameterError("parameter '" + pnh_.resolveName("hardware") + "' is '" + hardware +
                         "'; allowed: " + allowed + " (the classes of every hardware_plugins.xml)");
  }
  hardware_plugin_ = hardware_loader_.createUniqueInstance(hardware);
  omni_hw::Hardware built = hardware_plugin_->create({joint_names, sim_model, nh_, pnh_, loop_rate_});
  hw_ = std::move(built.robot);
  sim_clock_ = std::move(built.clock);
  const bool simulated = sim_clock_ != nullptr;
  bool use_sim_time = false;
  ros::param::get("/use_sim_time", use_sim_time);
  if (const std::string e = checkClockSetting(hardware, simulated, use_sim_time, "/use_sim_time"); !e.empty())
    throw ParameterError(e);
  safety_ = std::make_unique<SafetyClock>(simulated, &omni_hw::monotonicNow);
  for (const auto& name : joint_names) joints_.push_back(hw_->velocityHandle(name));
  runaway_ = std::make_unique<RunawayDetector>(joint_names.size(), readRunawayParams(pnh_));
  wheel_test_ = std::make_unique<WheelTest>(joint_names.size(), readWheelTestLimits(pnh_));
  last_positions_.assign(joint_names.size(), 0.0);
  last_speeds_.assign(joint_names.size(), 0.0);

  diagnostics_.setHardwareID("omni_base/" + hardware);
  diagnostics_.add("control_loop", this, &ControlLoop::diagnoseLoop);
  diagnostics_.add("base_controller", this, &ControlLoop::diagnoseController);
  diagnostics_.add("hardware", this, &ControlLoop::diagnoseHardware);

  joint_state_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
  cmd_sub_ = omni_description::subscribeInline(nh_, "cmd_vel", 10, &ControlLoop::onCommand, this, inline_queue_);
  test_srv_ = nh_.advertiseService("omni_control/test_wheel", &ControlLoop::onTestWheel, this);
  for (const auto& action : readParam<std::vector<std::string>>(pnh_, "goal_actions", {"omni_control/follow_path", "move_base"}))
    goal_status_subs_.push_back(nh_.subscribe(action + "/status", 5, &ControlLoop::onGoalStatus, this));
  reload_kinematics_srv_ = pnh_.advertiseService("reload_kinematics", &ControlLoop::onReloadKinematics, this);
  ROS_INFO("control loop: %zu wheels on '%s' hardware at %.0f Hz", joint_names.size(),
           hardware.c_str(), loop_rate_);
}

ControlLoop::~ControlLoop() { stop(); }

void ControlLoop::start() {
  if (running_.exchange(true)) return;
  // A loop that dies must not leave the wheels on their last command.
  thread_ = omni_description::guardedThread(
      "control_loop",
      [this] {
        if (sim_clock_)
          sim_clock_->run([this](const ros::Time& stamp, double t, double period) { cycle(stamp, t, period); },
                          running_, timing_);
        else
          run();
      },
      [this] {
        running_ = false;
        commandZero();
      });
}

void ControlLoop::stop() {
  const bool was_running = running_.exchange(false);
  if (thread_.joinable()) thread_.join();
  if (was_running) commandZero();
}

void ControlLoop::commandZero() {
  // Runs once the loop thread has ended (stop()) or on it (its failure handler): never beside
  // a cycle, so the hardware needs no lock of its own.
  if (sim_clock_) return;  // the simulation stops with its clock
  {
    std::lock_guard<std::mutex> controller_lock(controller_mutex_);
    controller_->halt();
  }
  for (auto& joint : joints_) joint.setCommand(0.0);
  // Several cycles, so that a frame lost on the bus does not leave a driver on its last
  // command until its watchdog: each driver's last accepted command is zero.
  const double period = 1.0 / loop_rate_;
  for (int i = 0; i < 10; ++i) {
    const double t = omni_hw::monotonicNow();
    hw_->read(t, period);
    hw_->write(t, period);
    std::this_thread::sleep_for(std::chrono::duration<double>(period));
  }
  ROS_INFO("control loop: stopped, every wheel commanded to zero");
}

void ControlLoop::run() {
  // Real hardware: the pacer, the command timeout, dt and the bus heartbeats all run on the
  // monotonic clock; ROS time only stamps what is published.
  omni_hw::MonotonicRate rate(loop_rate_);
  while (running_ && ros::ok()) {
    const double wall_period = rate.sleep();
    const double busy_start = omni_hw::monotonicNow();
    // A stall (a suspended process) is capped so that nothing integrates a huge step.
    const double period = std::clamp(wall_period, 0.0, 10.0 / loop_rate_);
    cycle(ros::Time::now(), busy_start, period);
    timing_.addCycle(wall_period, omni_hw::monotonicNow() - busy_start);
  }
}

OmniKinematics ControlLoop::readKinematics() const {
  if (!pnh_.hasParam("kinematics")) return OmniKinematics(nominal_wheels_);
  const std::string ns = pnh_.resolveName("kinematics");
  for (const char* key : {"wheel_radius", "wheel_distance"})
    if (!pnh_.hasParam(std::string("kinematics/") + key))
      throw ParameterError("parameter '" + ns + "/" + key + "' is not set; a kinematics YAML holds wheel_radius (" +
                           std::to_string(nominal_wheels_.size()) + " values, m) and wheel_distance (m)");
  WheelCalibration c;
  c.wheel_radius = readParam(pnh_, "kinematics/wheel_radius", c.wheel_radius);
  c.wheel_distance = readParam(pnh_, "kinematics/wheel_distance", c.wheel_distance);
  if (const std::string e = validate(c, nominal_wheels_, "parameter " + ns + "/"); !e.empty()) throw ParameterError(e);
  return OmniKinematics(calibrated(nominal_wheels_, c));
}

bool ControlLoop::onReloadKinematics(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
  std::unique_ptr<OmniKinematics> next;
  try {
    next = std::make_unique<OmniKinematics>(readKinematics());
  } catch (const std::exception& e) {
    response.success = false;
    response.message = e.what();
    return true;
  }
  std::ostringstream text;
  text << "wheel radii";
  for (const WheelGeometry& w : next->wheels()) text << " " << w.radius;
  text << " m, wheel distance " << wheelDistance(next->wheels()) << " m"
       << (pnh_.hasParam("kinematics") ? " (" + pnh_.resolveName("kinematics") + ")" : " (the URDF's)");
  std::lock_guard<std::mutex> lock(controller_mutex_);
  const Twist2D& moving = controller_->limitedTwist();
  if (controller_->commandFresh(safety_->now()) || moving.vx != 0.0 || moving.vy != 0.0 || moving.wz != 0.0) {
    response.success = false;
    response.message = "refused while the base is driving; stop it (no cmd_vel for " +
                       std::to_string(controller_->config().cmd_timeout) + " s) and call again";
    return true;
  }
  pending_kinematics_ = std::move(next);
  kinematics_pending_ = true;
  response.success = true;
  response.message = text.str();
  ROS_INFO("control loop: %s", text.str().c_str());
  return true;
}

void ControlLoop::onCommand(const ros::MessageEvent<geometry_msgs::Twist const>& event) {
  const geometry_msgs::Twist& msg = *event.getConstMessage();
  CommandResult result;
  {
    std::lock_guard<std::mutex> lock(controller_mutex_);
    // Aged on the safety clock (the monotonic clock on real hardware, the simulator's in
    // simulation), stamped with the cycle in progress.
    result = controller_->setCommand({msg.linear.x, msg.linear.y, msg.angular.z}, safety_->cycleTime());
  }
  if (sim_clock_) sim_clock_->commandFrom(event.getPublisherName());
  if (result == CommandResult::RejectedNonFinite || result == CommandResult::RejectedOutOfBounds) {
    ROS_WARN_THROTTLE(1.0, "cmd_vel (%g, %g, %g) %s", msg.linear.x, msg.linear.y, msg.angular.z,
                      toString(result));
    last_refusal_ = result;
    force_diagnostics_ = true;
  } else if (result == CommandResult::Clamped) {
    ROS_DEBUG_THROTTLE(1.0, "cmd_vel clamped to the limits");
  }
}

void ControlLoop::cycle(const ros::Time& now, double safety_time, double period) {
  const double t = safety_time;
  safety_->step(t);
  hw_->read(t, period);
  if (kinematics_pending_.exchange(false)) {
    std::lock_guard<std::mutex> lock(controller_mutex_);
    if (pending_kinematics_) {  // a second reload may have been taken with the first's flag
      controller_->setKinematics(*pending_kinematics_);
      odometry_->setKinematics(*pending_kinematics_);
      pending_kinematics_.reset();
    }
  }

  const std::size_t n = joints_.size();
  Eigen::VectorXd positions(n), velocities(n);
  for (std::size_t i = 0; i < n; ++i) {
    positions(i) = joints_[i].position();
    velocities(i) = joints_[i].velocity();
  }
  odometry_->update(positions, velocities);

  const omni_hw::HardwareHealth health = hw_->health();
  Eigen::VectorXd commands;
  bool fresh = false;
  {
    std::lock_guard<std::mutex> lock(controller_mutex_);
    if (health.level == omni_hw::HardwareHealth::Level::Error || runaway_->tripped()) controller_->halt();
    commands = controller_->update(t, period);
    fresh = controller_->commandFresh(t);
  }
  {
    std::vector<double> pos(n), vel(n), sent(n);
    for (std::size_t i = 0; i < n; ++i) {
      pos[i] = positions(i);
      vel[i] = velocities(i);
      sent[i] = joints_[i].command();
    }
    if (fresh) {
      std::lock_guard<std::mutex> lock(wheels_mutex_);
      if (wheel_test_->running()) {
        wheel_test_->abort(t, "aborted: a cmd_vel arrived");
        test_done_.notify_all();
      }
    }
    watchWheels(t, health, pos, vel, sent, commands);
  }
  if (health.level != last_health_) {
    if (health.level == omni_hw::HardwareHealth::Level::Error)
      ROS_ERROR("hardware fault, wheels stopped: %s", health.message.c_str());
    last_health_ = health.level;
    force_diagnostics_ = true;
  }
  for (std::size_t i = 0; i < n; ++i) joints_[i].setCommand(commands(i));
  hw_->write(t, period);

  // Scheduled on the safety clock, which never steps; stamped with ROS time.
  if (t - last_joint_states_ >= joint_states_period_ - 1e-9 || t < last_joint_states_) {
    publishJointStates(now);
    last_joint_states_ = t;
  }
  if (t - last_odom_ >= odom_period_ - 1e-9 || t < last_odom_) {
    publishOdometry(now);
    last_odom_ = t;
  }
  if (force_diagnostics_.exchange(false))
    diagnostics_.force_update();
  else
    diagnostics_.update();
}

void ControlLoop::watchWheels(double t, const omni_hw::HardwareHealth& health, const std::vector<double>& positions,
                              const std::vector<double>& speeds, const std::vector<double>& sent,
                              Eigen::VectorXd& commands) {
  std::lock_guard<std::mutex> lock(wheels_mutex_);
  last_positions_ = positions;
  last_speeds_ = speeds;
  hardware_error_ = health.level == omni_hw::HardwareHealth::Level::Error ? health.message : "";
  // Against the commands the wheels were last sent: a loop turned positive runs away even at
  // zero, so the drives are cut, not commanded to zero.
  if (runaway_->update(sent, speeds)) {
    const std::string& joint = joints_[runaway_->wheel()].name();
    runaway_message_ = joint + " ran away: " + std::to_string(runaway_->speed()) + " rad/s against a command of " +
                       std::to_string(runaway_->command()) +
                       " rad/s (a motor or an encoder reversed on its own); every drive cut";
    ROS_ERROR("control loop: %s", runaway_message_.c_str());
    force_diagnostics_ = true;
  }
  if (wheel_test_->running()) {
    const unsigned before = wheel_test_->finished();
    const std::vector<double> test = wheel_test_->update(t, positions, speeds, runaway_->tripped());
    for (std::size_t i = 0; i < test.size(); ++i) commands(static_cast<Eigen::Index>(i)) = test[i];
    if (wheel_test_->finished() != before) test_done_.notify_all();
  }
  hw_->setBenchCurrent(wheel_test_->running());
  for (std::size_t i = 0; i < joints_.size(); ++i)
    hw_->setDriveEnabled(i, !runaway_->tripped() && wheel_test_->driveEnabled(i));
  if (runaway_->tripped()) commands.setZero();
}

void ControlLoop::onGoalStatus(const actionlib_msgs::GoalStatusArray::ConstPtr& msg) {
  for (const auto& s : msg->status_list)
    if (s.status == actionlib_msgs::GoalStatus::ACTIVE || s.status == actionlib_msgs::GoalStatus::PREEMPTING ||
        s.status == actionlib_msgs::GoalStatus::PENDING)
      goal_active_until_ = ros::Time::now().toSec() + 1.0;  // the status comes at 5 Hz or faster
}

bool ControlLoop::onTestWheel(omni_msgs::TestWheel::Request& req, omni_msgs::TestWheel::Response& res) {
  res.success = false;
  res.outcome = "refused";
  const auto it = std::find_if(joints_.begin(), joints_.end(), [&](const auto& j) { return j.name() == req.joint; });
  if (it == joints_.end()) {
    res.message = "no joint '" + req.joint + "'";
    return true;
  }
  WheelTestRequest r;
  r.wheel = static_cast<std::size_t>(it - joints_.begin());
  r.speed = req.speed;
  r.angle = req.angle;
  r.timeout = req.timeout;
  bool fresh;
  {
    std::lock_guard<std::mutex> lock(controller_mutex_);
    fresh = controller_->commandFresh(safety_->now());
  }
  const bool goal = ros::Time::now().toSec() < goal_active_until_.load();
  std::unique_lock<std::mutex> lock(wheels_mutex_);
  if (runaway_->tripped()) {
    // Re-armed only with every wheel standing still: the stop has done its work.
    for (double v : last_speeds_)
      if (!(std::fabs(v) < kStillSpeed)) {
        res.message = "a runaway stop is on and a wheel still turns (" + std::to_string(v) + " rad/s)";
        return true;
      }
    runaway_->rearm();  // the drives come back on at the next cycle
    runaway_message_.clear();
    force_diagnostics_ = true;
  }
  res.message = wheel_test_->start(r, safety_->now(), fresh, goal, last_positions_);
  if (!res.message.empty()) return true;
  const unsigned before = wheel_test_->finished();
  ROS_INFO("control loop: testing %s at %.2f rad/s over %.2f rad", req.joint.c_str(), r.speed, r.angle);
  // The loop ends every test within its timeout and settle time (on its own clock); the wall
  // limit only guards against a loop that stopped cycling, and a shutdown ends the wait at once.
  const auto wall_limit = std::chrono::steady_clock::now() + std::chrono::duration<double>(10.0 * (r.timeout + 10.0));
  while (wheel_test_->finished() == before) {
    test_done_.wait_for(lock, std::chrono::milliseconds(100));
    if (wheel_test_->finished() != before) break;
    if (!ros::ok() || !running_ || std::chrono::steady_clock::now() > wall_limit) {
      wheel_test_->abort(safety_->now(), "aborted: the control loop stopped cycling");
      break;
    }
  }
  const WheelTestResult& result = wheel_test_->result();
  res.outcome = toString(result.outcome);
  res.success = result.outcome != WheelTestResult::Outcome::Aborted;
  res.turned = result.turned;
  res.peak_speed = result.peak_speed;
  res.duration = result.duration;
  res.message = result.outcome == WheelTestResult::Outcome::Runaway ? runaway_message_ : result.message;
  // A hardware fault holds the wheels at zero (a stalled motor, a lost driver): say which.
  if (!hardware_error_.empty()) res.message += "; hardware: " + hardware_error_;
  ROS_INFO("control loop: %s test: %s (%s)", req.joint.c_str(), res.outcome.c_str(), res.message.c_str());
  return true;
}

void ControlLoop::publishJointStates(const ros::Time& now) {
  sensor_msgs::JointState msg;
  msg.header.stamp = now;
  for (const auto& j : joints_) {
    msg.name.push_back(j.name());
    msg.position.push_back(j.position());
    msg.velocity.push_back(j.velocity());
    msg.effort.push_back(j.effort());
  }
  joint_state_pub_.publish(msg);
}

void ControlLoop::publishOdometry(const ros::Time& now) {
  nav_msgs::Odometry odom;
  odom.header.stamp = now;
  odom.header.frame_id = odom_frame_;
  odom.child_frame_id = base_frame_;
  odom.pose.pose.position.x = odometry_->x();
  odom.pose.pose.position.y = odometry_->y();
  odom.pose.pose.orientation = omni_description::quaternionOf(odometry_->yaw());
  odom.twist.twist.linear.x = odometry_->twist().vx;
  odom.twist.twist.linear.y = odometry_->twist().vy;
  odom.twist.twist.angular.z = odometry_->twist().wz;
  fillCovariance(odom.pose.covariance, pose_covariance_);
  fillCovariance(odom.twist.covariance, twist_covariance_);
  odom_pub_.publish(odom);

  if (publish_tf_) {
    geometry_msgs::TransformStamped tf;
    tf.header = odom.header;
    tf.child_frame_id = base_frame_;
    tf.transform.translation.x = odometry_->x();
    tf.transform.translation.y = odometry_->y();
    tf.transform.rotation = odom.pose.pose.orientation;
    tf_broadcaster_.sendTransform(tf);
  }
}

void ControlLoop::diagnoseLoop(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const double p99 = timing_.jitterQuantile(0.99);
  if (sim_clock_)
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "stepped on simulated time");
  else if (timing_.samples() == 0)
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "loop not started by the monotonic pacer");
  else if (p99 > 0.5 * timing_.nominalPeriod())
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "loop period jitter above half a period");
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "on time");
  stat.add("rate (Hz)", loop_rate_);
  stat.add("period p50 (ms)", timing_.periodQuantile(0.5) * 1e3);
  stat.add("jitter p50 (ms)", timing_.jitterQuantile(0.5) * 1e3);
  stat.add("jitter p99 (ms)", p99 * 1e3);
  stat.add("busy p99 (ms)", timing_.busyQuantile(0.99) * 1e3);
  stat.add("overruns", timing_.overruns());
  stat.add("cycles", timing_.cycles());
  if (sim_clock_)
    for (const auto& [key, value] : sim_clock_->diagnosticValues()) stat.add(key, value);
}

void ControlLoop::diagnoseController(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(controller_mutex_);
  const bool fresh = controller_->commandFresh(safety_->now());
  const double inconsistency = odometry_->inconsistency();
  if (last_refusal_ != CommandResult::Accepted) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                 std::string("last bad cmd_vel ") + toString(last_refusal_));
    last_refusal_ = CommandResult::Accepted;
  } else if (inconsistency > inconsistency_warn_) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "wheels disagree (slip or a stuck wheel)");
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, fresh ? "driving" : "idle (no fresh cmd_vel)");
  }
  const Twist2D& t = controller_->limitedTwist();
  stat.add("command fresh", fresh);
  stat.add("limited vx", t.vx);
  stat.add("limited vy", t.vy);
  stat.add("limited wz", t.wz);
  stat.add("wheel saturation scale", controller_->lastSaturationScale());
  stat.add("wheel inconsistency (m/s)", inconsistency);
  std::ostringstream radii;
  for (const WheelGeometry& w : controller_->kinematics().wheels()) radii << (radii.tellp() > 0 ? " " : "") << w.radius;
  stat.add("wheel radii (m)", radii.str());
  stat.add("wheel distance (m)", wheelDistance(controller_->kinematics().wheels()));
  stat.add("refused commands", controller_->refusedCount());
  stat.add("clamped commands", controller_->clampedCount());
}

void ControlLoop::diagnoseHardware(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const omni_hw::HardwareHealth health = hw_->health();
  const auto level = health.level == omni_hw::HardwareHealth::Level::Ok     ? diagnostic_msgs::DiagnosticStatus::OK
                     : health.level == omni_hw::HardwareHealth::Level::Warn ? diagnostic_msgs::DiagnosticStatus::WARN
                                                                            : diagnostic_msgs::DiagnosticStatus::ERROR;
  std::string runaway;
  bool testing;
  {
    std::lock_guard<std::mutex> lock(wheels_mutex_);
    runaway = runaway_message_;
    testing = wheel_test_->running();
  }
  if (!runaway.empty())
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "runaway stop: " + runaway);
  else
    stat.summary(level, health.message);
  stat.add("level", levelName(runaway.empty() ? health.level : omni_hw::HardwareHealth::Level::Error));
  stat.add("drives enabled", runaway.empty());
  stat.add("wheel test running", testing);
  for (const auto& [key, value] : hw_->diagnosticValues()) stat.add(key, value);
}

}  // namespace omni_control
