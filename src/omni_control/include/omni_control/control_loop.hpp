// ROS layer of the control loop: hardware read -> base controller -> hardware write at a
// fixed rate, /joint_states, /odom, tf odom -> base_link and /diagnostics. It watches every
// wheel for a runaway (cutting the drives at once), and turns single lifted wheels for the
// wiring check (~test_wheel).
#pragma once

#include <actionlib_msgs/GoalStatusArray.h>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/Twist.h>
#include <omni_msgs/TestWheel.h>
#include <pluginlib/class_loader.hpp>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>

#include "omni_control/base_controller.hpp"
#include "omni_control/runaway_detector.hpp"
#include "omni_control/wheel_test.hpp"
#include "omni_control/safety_clock.hpp"
#include "omni_description/inline_callback_queue.hpp"
#include "omni_hw/hardware_plugin.hpp"
#include "omni_hw/loop_timing.hpp"
#include "omni_hw/robot_hw.hpp"

namespace omni_control {

class ControlLoop {
 public:
  // Reads and validates every parameter; throws ParameterError (or std::exception) on a bad one.
  ControlLoop(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~ControlLoop();

  // Starts the loop thread, paced on the monotonic clock.
  void start();
  // Stops the loop thread; on real hardware then commands every wheel to zero, so that the
  // drivers are stopped by command rather than by their watchdog.
  void stop();
  // One cycle stamped `stamp` (ROS time), at `safety_time` on the safety clock (the monotonic
  // clock on real hardware, simulated time in simulation), `period` seconds after the last.
  void cycle(const ros::Time& stamp, double safety_time, double period);

 private:
  void run();  // real hardware: paced on the monotonic clock, stamped with ROS time
  // Real hardware: zero to every wheel for a few cycles (shutdown, a failed loop thread).
  void commandZero();
  void onCommand(const ros::MessageEvent<geometry_msgs::Twist const>& event);
  // The wheel geometry: ~kinematics (wheel_radius, wheel_distance) over the URDF's, or the
  // URDF's alone when ~kinematics is not set. Throws ParameterError naming a bad value.
  OmniKinematics readKinematics() const;
  // ~reload_kinematics: reads ~kinematics again and takes it at the next cycle; refused while
  // the base is driving, so the geometry never changes under a moving wheel.
  bool onReloadKinematics(std_srvs::Trigger::Request& request, std_srvs::Trigger::Response& response);
  void publishJointStates(const ros::Time& now);
  void publishOdometry(const ros::Time& now);
  void diagnoseLoop(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnoseController(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnoseHardware(diagnostic_updater::DiagnosticStatusWrapper& stat);
  // The runaway check and the wheel test, in the cycle: may replace the wheel commands.
  void watchWheels(double t, const omni_hw::HardwareHealth& health, const std::vector<double>& positions,
                   const std::vector<double>& speeds, const std::vector<double>& sent, Eigen::VectorXd& commands);
  bool onTestWheel(omni_msgs::TestWheel::Request& req, omni_msgs::TestWheel::Response& res);
  void onGoalStatus(const actionlib_msgs::GoalStatusArray::ConstPtr& msg);

  ros::NodeHandle nh_, pnh_;
  // The loader and the plugin outlive the hardware they built: its code is in their library.
  pluginlib::ClassLoader<omni_hw::HardwarePlugin> hardware_loader_;
  pluginlib::UniquePtr<omni_hw::HardwarePlugin> hardware_plugin_;
  std::unique_ptr<omni_hw::RobotHW> hw_;
  std::unique_ptr<omni_hw::SimulationClock> sim_clock_;  // null on real time
  std::unique_ptr<SafetyClock> safety_;
  std::vector<omni_hw::VelocityJointHandle> joints_;
  std::unique_ptr<BaseController> controller_;
  std::unique_ptr<WheelOdometry> odometry_;
  std::vector<WheelGeometry> nominal_wheels_;  // the URDF's
  std::unique_ptr<OmniKinematics> pending_kinematics_;  // reloaded, for the next cycle (controller_mutex_)
  std::atomic<bool> kinematics_pending_{false};
  std::mutex controller_mutex_;  // cmd_vel callbacks against the loop thread

  double loop_rate_;
  double joint_states_period_;
  double odom_period_;
  std::string odom_frame_, base_frame_;
  bool publish_tf_;
  double inconsistency_warn_;
  std::vector<double> pose_covariance_, twist_covariance_;

  // cmd_vel is handled on roscpp's network thread (declared before the subscriber, which it
  // outlives).
  omni_description::InlineCallbackQueue inline_queue_;
  ros::Subscriber cmd_sub_;
  ros::Publisher joint_state_pub_, odom_pub_;
  ros::ServiceServer reload_kinematics_srv_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  diagnostic_updater::Updater diagnostics_;

  omni_hw::LoopTimingStats timing_;
  double last_joint_states_ = 0.0, last_odom_ = 0.0;  // on the safety clock
  std::atomic<bool> force_diagnostics_{false};
  omni_hw::HardwareHealth::Level last_health_ = omni_hw::HardwareHealth::Level::Ok;
  CommandResult last_refusal_ = CommandResult::Accepted;
  // Runaway detection and the wheel test: the loop thread against the service's.
  std::mutex wheels_mutex_;
  std::condition_variable test_done_;
  std::unique_ptr<RunawayDetector> runaway_;
  std::unique_ptr<WheelTest> wheel_test_;
  std::string runaway_message_;
  std::string hardware_error_;  // the hardware's error message at the last cycle ("" when none)
  std::vector<double> last_positions_, last_speeds_;
  ros::ServiceServer test_srv_;
  std::vector<ros::Subscriber> goal_status_subs_;
  std::atomic<double> goal_active_until_{-1.0};  // ROS time (s) a goal was last seen active, plus 1 s
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace omni_control
