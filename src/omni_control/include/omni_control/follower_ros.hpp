// The follower's ROS layer: goals from rviz (/move_base_simple/goal) and the /move_base
// action, checked against the workspace cut to the camera's floor footprint
// (/omni_vision/footprint), the pose in, the command mux (teleop over follower) out to
// /cmd_vel, paths, the running goal, the allowed-area marker, the stop service,
// dynamic_reconfigure and diagnostics. The control itself is
// PoseFollower's; this class only converts and schedules.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <actionlib/server/action_server.h>
#include <boost/thread/recursive_mutex.hpp>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "omni_control/FollowerParamsConfig.h"
#include "omni_control/command_mux.hpp"
#include "omni_control/follower.hpp"
#include "omni_control/goal_validation.hpp"
#include "omni_description/inline_callback_queue.hpp"

namespace omni_control {

class FollowerRos {
 public:
  // Reads and validates parameters; throws omni_description::ParameterError naming a bad one. `name`:
  // the node's or nodelet's name, for the diagnostics and the simulator's lockstep.
  FollowerRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  ~FollowerRos();
  void start();
  void stop();

 private:
  using ActionServer = actionlib::ActionServer<move_base_msgs::MoveBaseAction>;
  using GoalHandle = ActionServer::GoalHandle;

  struct Finished {  // a goal outcome, sent to actionlib outside our lock
    std::optional<GoalHandle> handle;
    bool succeeded = false;
    bool preempted = false;
    std::string text;
  };

  void onPose(const nav_msgs::Odometry::ConstPtr& msg);
  void onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void onActionGoal(GoalHandle handle);
  void onActionCancel(GoalHandle handle);
  void onTeleop(const geometry_msgs::Twist::ConstPtr& msg);
  void onFootprint(const geometry_msgs::PolygonStamped::ConstPtr& msg);
  void onClock(const rosgraph_msgs::Clock::ConstPtr& msg);
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg);
  // Ends the running, queued and start goals with the hardware fault (lock held).
  std::vector<Finished> abortForHardware();
  bool onStop(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void onReconfigure(omni_control::FollowerParamsConfig& config, uint32_t level);

  // Checks and transforms a goal into world; empty reason when accepted (lock not held).
  std::optional<Pose2D> checkGoal(const geometry_msgs::PoseStamped& goal, std::string& reason);
  // Queues an accepted goal for the next control step (lock held); returns the goal it replaces.
  Finished queueGoal(const Pose2D& goal, std::optional<GoalHandle> handle, const std::string& source);
  void finish(const Finished& f);

  // One control step at `now`; in lockstep, sync_until (>= 0) is sent right after the command.
  void tick(const ros::Time& now, double sync_until = -1.0);
  // A pose younger than pose_timeout and not beyond max_future at `now` (lock held).
  bool poseFresh(double now) const {
    return classifyPose(follower_.config(), now, pose_.has_value(), pose_stamp_) == PoseAge::Fresh;
  }
  void runLockstep();
  // Sends a zero command and gives it time to leave (the step thread failed).
  void stopRobot();
  void sendSync(double until);
  void publishPlannedPath();
  void publishWorkspace();
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  std::string name_;
  double rate_ = 50.0;
  std::string world_frame_;
  bool lockstep_ = false;

  std::mutex mutex_;  // everything below; never held while calling actionlib
  std::condition_variable pose_cv_;  // a new pose, or the clock reached wake_clock_ (wakes the lockstep thread)
  double wake_clock_ = -1.0;  // the lockstep step's time: a clock at it wakes the thread
  double sim_clock_ = 0.0;    // the newest /clock (lockstep only)
  std::uint64_t wake_seq_ = 0;  // counts the wake-ups, so that none is missed
  PoseFollower follower_;
  HardwareGate hardware_;
  std::string hardware_status_;  // the DiagnosticStatus name watched; "" = none
  GoalArea area_;  // the workspace, cut to the camera's floor footprint once it is known
  std::string footprint_status_ = "none received: the workspace alone applies";
  CommandMux mux_;
  std::size_t follower_input_ = 0, teleop_input_ = 1;
  std::optional<Pose2D> pose_;
  double pose_stamp_ = -1.0;
  double pose_period_ = 0.0;  // measured spacing of pose stamps
  std::optional<GoalHandle> active_handle_;  // the action goal being run, if any
  std::optional<Pose2D> pending_goal_;       // accepted, starts at the next step
  std::optional<GoalHandle> pending_handle_;
  std::optional<Pose2D> start_goal_;  // from parameters: run once the pose is fresh
  std::string goal_source_;
  std::string last_outcome_ = "none yet";
  std::string last_refusal_;
  std::uint64_t goals_accepted_ = 0, goals_refused_ = 0, bad_poses_ = 0, future_poses_ = 0, bad_teleop_ = 0;
  std::uint64_t bad_diagnostics_ = 0, hardware_aborts_ = 0;
  std::uint64_t published_ = 0;
  FollowerOutput last_output_;
  nav_msgs::Path actual_path_;
  unsigned ticks_ = 0;
  bool force_diagnostics_ = false;

  omni_description::InlineCallbackQueue inline_queue_;  // the pose's; outlives the subscribers
  ros::Subscriber pose_sub_, simple_goal_sub_, teleop_sub_, footprint_sub_, clock_sub_, diagnostics_sub_;
  ros::Publisher cmd_pub_, planned_pub_, actual_pub_, workspace_pub_, goal_pub_, sync_pub_;
  ros::ServiceServer stop_srv_;
  ros::Timer timer_;
  std::unique_ptr<ActionServer> action_server_;
  std::unique_ptr<dynamic_reconfigure::Server<omni_control::FollowerParamsConfig>> reconfigure_;
  boost::recursive_mutex reconfigure_mutex_;  // dynamic_reconfigure wants boost's
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::thread lockstep_thread_;
  std::atomic<bool> running_{false};
};

}  // namespace omni_control
