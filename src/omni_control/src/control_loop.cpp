#include "omni_control/control_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>

#include "omni_description/guarded_thread.hpp"
#include "omni_description/ros_params.hpp"
#include "omni_description/urdf_geometry.hpp"
#include "omni_hw/hardware_factory.hpp"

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
  auto axis = [&](const std::string& ns, const AxisLimits& def) {
    return AxisLimits{readRange(pnh, ns + "/max_velocity", def.max_velocity, 0.0, 100.0),
                      readRange(pnh, ns + "/max_acceleration", def.max_acceleration, 0.0, 1000.0),
                      readRange(pnh, ns + "/max_deceleration", def.max_deceleration, 0.0, 1000.0)};
  };
  c.linear = axis("linear", d.linear);
  c.angular = axis("angular", d.angular);
  c.linear_stop_deceleration = readRange(pnh, "linear/stop_deceleration", d.linear_stop_deceleration, 0.0, 1000.0);
  c.angular_stop_deceleration = readRange(pnh, "angular/stop_deceleration", d.angular_stop_deceleration, 0.0, 1000.0);
  c.max_wheel_speed = readRange(pnh, "max_wheel_speed", d.max_wheel_speed, 0.0, 1000.0);
  c.cmd_timeout = readRange(pnh, "cmd_vel_timeout", d.cmd_timeout, 0.0, kMaxCmdTimeout);
  c.sanity_factor = readRange(pnh, "sanity_factor", d.sanity_factor, 1.0, 1000.0, false);
  return c;
}

// Node names as the master gives them (caller ids), whether or not a client wrote the slash.
std::string globalName(const std::string& name) {
  return !name.empty() && name[0] == '/' ? name : "/" + name;
}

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
    : nh_(nh), pnh_(pnh), diagnostics_(nh, pnh), timing_(1.0) {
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
  OmniKinematics kinematics(wheelGeometryFromUrdf(urdf, joint_names, base_frame_));
  const omni_description::SimRobotModel sim_model = simModelFromUrdf(urdf, joint_names, base_frame_);
  controller_ = std::make_unique<BaseController>(kinematics, readControllerConfig(pnh_));
  odometry_ = std::make_unique<WheelOdometry>(kinematics);

  const std::string hardware = readParam<std::string>(pnh_, "hardware", "loopback");
  hw_ = omni_hw::createRobotHW(hardware, joint_names, sim_model, nh_, pnh_);
  bool use_sim_time = false;
  ros::param::get("/use_sim_time", use_sim_time);
  if (const std::string e = checkClockSetting(hardware, hw_->simulated(), use_sim_time, "/use_sim_time"); !e.empty())
    throw ParameterError(e);
  safety_ = std::make_unique<SafetyClock>(hw_->simulated(), &omni_hw::monotonicNow);
  if (hw_->simulated()) {
    // The simulator owns time: everything else runs with use_sim_time on its /clock.
    sim_speed_ = readRange(pnh_, "sim_speed", 1.0, 0.0, 1000.0, false);
    sync_timeout_ = readRange(pnh_, "sync_timeout", 2.0, 0.0, 600.0);
    expected_clients_ = readParam(pnh_, "sync_clients", std::vector<std::string>{});
    for (auto& name : expected_clients_) name = globalName(name);
    // Every lockstep client listens to /clock: when its process goes, so does its link, and
    // the loop stops waiting for it at once rather than after sync_timeout.
    ros::AdvertiseOptions clock_ops = ros::AdvertiseOptions::create<rosgraph_msgs::Clock>(
        "/clock", 10, ros::SubscriberStatusCallback(),
        [this](const ros::SingleSubscriberPublisher& link) { onClockUnsubscribed(link.getSubscriberName()); },
        ros::VoidConstPtr(), nullptr);
    clock_pub_ = nh_.advertise(clock_ops);
    // /clock goes to every node with use_sim_time: at every 2 ms cycle it was most of the
    // simulation's cost. Lockstep clients get it at the times they wait for; the others see
    // now() up to a clock period late.
    const double clock_rate = readRange(pnh_, "clock_rate", 100.0, 0.0, loop_rate_);
    clock_divider_ = std::max<std::int64_t>(1, std::llround(loop_rate_ / clock_rate));
    sync_sub_ = omni_description::subscribeInline(nh_, "/sim/sync", 100, &ControlLoop::onSync, this, inline_queue_);
  }
  for (const auto& name : joint_names) joints_.push_back(hw_->velocityHandle(name));

  diagnostics_.setHardwareID("omni_base/" + hardware);
  diagnostics_.add("control_loop", this, &ControlLoop::diagnoseLoop);
  diagnostics_.add("base_controller", this, &ControlLoop::diagnoseController);
  diagnostics_.add("hardware", this, &ControlLoop::diagnoseHardware);

  joint_state_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
  cmd_sub_ = omni_description::subscribeInline(nh_, "cmd_vel", 10, &ControlLoop::onCommand, this, inline_queue_);
  ROS_INFO("control loop: %zu wheels on '%s' hardware at %.0f Hz", joint_names.size(),
           hardware.c_str(), loop_rate_);
}

ControlLoop::~ControlLoop() { stop(); }

void ControlLoop::start() {
  if (running_.exchange(true)) return;
  // A loop that dies must not leave the wheels on their last command.
  thread_ = omni_description::guardedThread(
      "control_loop", [this] { hw_->simulated() ? runSimulated() : run(); },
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
  if (hw_->simulated()) return;  // the simulation stops with its clock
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

void ControlLoop::runSimulated() {
  // Simulated time starts at one period: ros::Time(0) means "no time yet" to ROS.
  const double period = 1.0 / loop_rate_;
  std::int64_t cycle_index = 0;
  double wall_start = omni_hw::monotonicNow();
  double wall_last = wall_start;
  double rtf_wall = wall_start, rtf_sim = 0.0;
  // Clients named in sync_clients are waited for before simulated time starts, so that
  // their runs start at the same simulated time at any speed.
  if (!expected_clients_.empty()) {
    rosgraph_msgs::Clock clock;
    clock.clock = ros::Time(period);
    std::unique_lock<std::mutex> lock(sync_mutex_);
    const double give_up = omni_hw::monotonicNow() + std::max(sync_timeout_, 10.0);
    for (const std::string& name : expected_clients_) {
      while (running_ && ros::ok() && !barrier_.has(name) && omni_hw::monotonicNow() < give_up) {
        lock.unlock();
        clock_pub_.publish(clock);  // lets clients with use_sim_time start their clocks
        lock.lock();
        sync_cv_.wait_for(lock, std::chrono::milliseconds(50));
      }
      if (!barrier_.has(name))
        ROS_WARN("sim: lockstep client '%s' never appeared; starting without it", name.c_str());
    }
    // sim_speed paces from here: the wait for the clients must not be made up at full speed.
    wall_start = wall_last = rtf_wall = omni_hw::monotonicNow();
  }
  while (running_ && ros::ok()) {
    ++cycle_index;
    const double t = static_cast<double>(cycle_index) * period;  // no accumulated rounding
    waitForSyncClients(t);
    const double busy_start = omni_hw::monotonicNow();
    const ros::Time now(t);
    cycle(now, t, period);
    // /clock goes out at clock_rate, and always just before a lockstep client would hold the
    // loop, with the simulation's state, so that every client sees the time it asked for.
    const bool hold_next = clientWouldHold(t + period);
    if (hold_next) hw_->publishSimState(t);
    if (cycle_index % clock_divider_ == 0 || hold_next) {
      rosgraph_msgs::Clock clock;
      clock.clock = now;
      clock_pub_.publish(clock);
    }
    const double busy_end = omni_hw::monotonicNow();
    timing_.addCycle(busy_start - wall_last, busy_end - busy_start);
    wall_last = busy_start;
    if (busy_end - rtf_wall >= 1.0) {
      real_time_factor_ = (t - rtf_sim) / (busy_end - rtf_wall);
      lockstep_wait_share_ = lockstep_wait_ / (busy_end - rtf_wall);
      lockstep_wait_ = 0.0;
      rtf_wall = busy_end;
      rtf_sim = t;
    }
    if (sim_speed_ > 0.0) {
      // Keep simulated time at sim_speed × wall time since the start.
      const double due = wall_start + t / sim_speed_;
      const double wait = due - omni_hw::monotonicNow();
      if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    }
  }
}

void ControlLoop::onSync(const omni_msgs::SimSync& msg) {
  {
    std::lock_guard<std::mutex> lock(sync_mutex_);
    barrier_.sync(globalName(msg.client), msg.until.toSec(), msg.published,
                  msg.publisher.empty() ? "" : globalName(msg.publisher), omni_hw::monotonicNow());
  }
  sync_cv_.notify_all();
}

void ControlLoop::onClockUnsubscribed(const std::string& caller_id) {
  std::vector<std::string> dropped;
  {
    std::lock_guard<std::mutex> lock(sync_mutex_);
    dropped = barrier_.dropPublisher(globalName(caller_id));
  }
  for (const std::string& name : dropped)
    ROS_WARN("sim: lockstep client '%s' dropped: its process %s left /clock", name.c_str(), caller_id.c_str());
  if (!dropped.empty()) sync_cv_.notify_all();
}

bool ControlLoop::clientWouldHold(double t) {
  std::lock_guard<std::mutex> lock(sync_mutex_);
  return barrier_.wouldHold(t);
}

void ControlLoop::waitForSyncClients(double t) {
  std::unique_lock<std::mutex> lock(sync_mutex_);
  const double wait_start = omni_hw::monotonicNow();
  while (running_ && ros::ok()) {
    const std::optional<std::string> blocking = barrier_.blocking(t);
    if (!blocking) {
      lockstep_wait_ += omni_hw::monotonicNow() - wait_start;
      return;
    }
    const LockstepBarrier::Client& client = *barrier_.find(*blocking);
    const auto received = static_cast<unsigned long>(barrier_.receivedFrom(client.publisher));
    if (omni_hw::monotonicNow() - client.heard > sync_timeout_) {
      ROS_WARN("sim: lockstep client '%s' silent for %.1f s of wall time at %.3f s (it allowed "
               "%.3f s; %lu of its %lu inputs arrived); dropped",
               blocking->c_str(), sync_timeout_, t, client.until, received,
               static_cast<unsigned long>(client.published));
      barrier_.drop(*blocking);
      continue;
    }
    if (omni_hw::monotonicNow() - wait_start > 1.0)
      ROS_WARN_THROTTLE(1.0, "sim: waiting at %.3f s for lockstep client '%s' (it allowed %.3f s; %lu of its %lu inputs arrived)",
                      t, blocking->c_str(), client.until, received, static_cast<unsigned long>(client.published));
    const double before = omni_hw::monotonicNow();
    sync_cv_.wait_for(lock, std::chrono::milliseconds(20));
    barrier_.addWait(*blocking, omni_hw::monotonicNow() - before);  // by name: it may have been dropped meanwhile
  }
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
  if (hw_->simulated()) {
    {
      std::lock_guard<std::mutex> lock(sync_mutex_);
      barrier_.input(event.getPublisherName());
    }
    sync_cv_.notify_all();
  }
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

  const std::size_t n = joints_.size();
  Eigen::VectorXd positions(n), velocities(n);
  for (std::size_t i = 0; i < n; ++i) {
    positions(i) = joints_[i].position();
    velocities(i) = joints_[i].velocity();
  }
  odometry_->update(positions, velocities);

  const omni_hw::HardwareHealth health = hw_->health();
  Eigen::VectorXd commands;
  {
    std::lock_guard<std::mutex> lock(controller_mutex_);
    if (health.level == omni_hw::HardwareHealth::Level::Error) controller_->halt();
    commands = controller_->update(t, period);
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
  odom.pose.pose.orientation.z = std::sin(0.5 * odometry_->yaw());
  odom.pose.pose.orientation.w = std::cos(0.5 * odometry_->yaw());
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
  if (hw_->simulated())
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
  if (hw_->simulated()) {
    stat.add("sim_speed (0 = as fast as possible)", sim_speed_);
    stat.add("real-time factor", real_time_factor_);
    stat.add("share of wall time waiting for lockstep clients", lockstep_wait_share_);
    std::lock_guard<std::mutex> lock(sync_mutex_);
    for (const auto& [name, client] : barrier_.clients()) stat.add("wall time waited for " + name + " (s)", client.waited);
  }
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
  stat.add("refused commands", controller_->refusedCount());
  stat.add("clamped commands", controller_->clampedCount());
}

void ControlLoop::diagnoseHardware(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const omni_hw::HardwareHealth health = hw_->health();
  const auto level = health.level == omni_hw::HardwareHealth::Level::Ok     ? diagnostic_msgs::DiagnosticStatus::OK
                     : health.level == omni_hw::HardwareHealth::Level::Warn ? diagnostic_msgs::DiagnosticStatus::WARN
                                                                            : diagnostic_msgs::DiagnosticStatus::ERROR;
  stat.summary(level, health.message);
  stat.add("level", levelName(health.level));
  for (const auto& [key, value] : hw_->diagnosticValues()) stat.add(key, value);
}

}  // namespace omni_control
