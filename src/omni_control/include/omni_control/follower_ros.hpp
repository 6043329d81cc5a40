// The follower's ROS layer: paths from the /omni_control/follow_path action and the
// /omni_control/path topic, goals from rviz (/move_base_simple/goal, ending the waypoints
// clicked with "Publish Point" on /clicked_point) and the /move_base action, as paths of one
// waypoint; all checked against the workspace cut to the camera's floor footprint
// (/omni_vision/footprint). While the obstacle map (/omni_vision/obstacles) runs they are
// planned round its obstacles (Navigator), published on /omni_control/global_plan, and planned
// again when the map shows the way ahead blocked. The pose in, the command mux (teleop over follower) out to
// /cmd_vel; the planned and driven paths, the running goal, the waypoint, reference and
// allowed-area markers, the stop and clear_waypoints services, dynamic_reconfigure and
// diagnostics. The control itself is PoseFollower's; this class only converts and schedules.
#pragma once

#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include <actionlib/server/action_server.h>
#include <boost/thread/recursive_mutex.hpp>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "omni_control/FollowerParamsConfig.h"
#include "omni_control/command_mux.hpp"
#include "omni_control/goal_lifecycle.hpp"
#include "omni_control/lockstep_scheduler.hpp"
#include "omni_control/navigator.hpp"
#include "omni_control/path_goal.hpp"
#include <omni_msgs/FollowPathAction.h>
#include <omni_msgs/SimSync.h>

#include "omni_description/inline_callback_queue.hpp"
#include "omni_description/lockstep_client.hpp"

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
  using MoveBaseServer = actionlib::ActionServer<move_base_msgs::MoveBaseAction>;
  using PathServer = actionlib::ActionServer<omni_msgs::FollowPathAction>;
  using MoveBaseHandle = MoveBaseServer::GoalHandle;
  using PathHandle = PathServer::GoalHandle;
  using Handle = std::variant<MoveBaseHandle, PathHandle>;

  struct Finished {  // a goal outcome with its action handle, sent to actionlib outside our lock
    Handle handle;
    GoalOutcome outcome;
  };

  void onPose(const nav_msgs::Odometry::ConstPtr& msg);
  void onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void onMoveBaseGoal(MoveBaseHandle handle);
  void onPathGoal(PathHandle handle);
  void onPathTopic(const nav_msgs::Path::ConstPtr& msg);
  void onClickedPoint(const geometry_msgs::PointStamped::ConstPtr& msg);
  bool onClearWaypoints(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  // The client canceled `handle`: dropped if pending, stopped if running. True when ours.
  bool cancel(const Handle& handle);
  void onTeleop(const geometry_msgs::Twist::ConstPtr& msg);
  void onFootprint(const geometry_msgs::PolygonStamped::ConstPtr& msg);
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onClock(const rosgraph_msgs::Clock::ConstPtr& msg);
  void onSimSync(const omni_msgs::SimSync::ConstPtr& msg);  // the camera's, in lockstep
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg);
  bool onStop(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void onReconfigure(omni_control::FollowerParamsConfig& config, uint32_t level);

  // A pose into world with the newest transform (a goal is a place, not a moment); nullopt
  // with `reason` for an unknown frame, non-finite values or a tilt (lock not held).
  std::optional<Pose2D> toWorld(const std::string& frame, const geometry_msgs::Pose& pose, std::string& reason);
  // A path message into world, its timing read; false with `reason` when refused.
  bool readPath(const nav_msgs::Path& msg, double max_speed, bool plan, PathGoal& path, std::string& reason);
  // Counts an input refused before it became a path in world: its frame, values or stamps.
  void refuseInput(const std::string& reason);
  // How a goal is planned round the obstacles: when the map runs, always, or never.
  enum class Planning { IfMapRuns, Required, Never };
  // Submits a path in world; `reason` says why it was refused (lock not held).
  bool submitPath(const PathGoal& path, const std::optional<Handle>& handle, const std::string& source,
                  std::string& reason, std::vector<Finished>& replaced, Planning planning = Planning::IfMapRuns);
  // Navigation at a control step (lock held): the hold reason and its timeout for the step, a
  // new plan submitted when the way ahead is blocked.
  std::string navigate(double now, double& hold_timeout, std::vector<GoalNotice>& notices);
  // The new plan (/omni_control/global_plan) and the inflated map (/omni_control/costmap) (lock not held).
  void publishNavigation(const ros::Time& stamp);
  // The action handles of `ended` (lock held): goals nobody waits on have none.
  std::vector<Finished> claim(const std::vector<GoalOutcome>& ended);
  void log(const std::vector<GoalNotice>& notices);
  void finish(const std::vector<Finished>& ended);

  // One control step at `now`; in lockstep, sync_until (>= 0) is sent right after the command.
  void tick(const ros::Time& now, double sync_until = -1.0);
  // A pose younger than pose_timeout and not beyond max_future at `now` (lock held).
  bool poseFresh(double now) const { return goals_.poseFresh(now, pose_); }
  void runLockstep();
  // Sends a zero command and gives it time to leave (the step thread failed).
  void stopRobot();
  void sendSync(double until);  // the lockstep thread only
  void publishPlannedPath();
  void publishWorkspace();
  // The numbered waypoints: those clicked so far, else the running path's.
  void publishWaypoints();
  // The reference point and the path still ahead of it, while a path runs (lock held).
  visualization_msgs::MarkerArray progressMarkers(const ros::Time& stamp) const;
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
  double clock_step_ = 0.0;   // the simulator's cycle, measured from /clock (0: not yet)
  std::uint64_t wake_seq_ = 0;  // counts the wake-ups, so that none is missed
  std::uint64_t poses_ = 0;     // poses taken in, so that a step knows one came
  std::string camera_client_;   // the simulated camera's lockstep client ("" = none)
  std::optional<LockstepScheduler> lockstep_steps_;  // in lockstep only: when steps run
  GoalLifecycle goals_;  // the follower, the hardware gate and the area goals are allowed in
  std::map<GoalId, Handle> handles_;  // the action goals pending or running
  WaypointCollector clicked_;         // rviz waypoints waiting for their 2D Nav Goal
  bool progress_shown_ = false;       // the progress markers are up
  GoalId next_id_ = 1;
  std::string hardware_status_;  // the DiagnosticStatus name watched; "" = none
  std::string footprint_status_ = "none received: the workspace alone applies";
  CommandMux mux_;
  std::size_t follower_input_ = 0, teleop_input_ = 1;
  MeasuredPose pose_;
  std::uint64_t bad_poses_ = 0, future_poses_ = 0, bad_teleop_ = 0, bad_diagnostics_ = 0;
  std::uint64_t published_ = 0;
  FollowerOutput last_output_;
  // Navigation (none without a map topic or a URDF).
  bool navigation_ = false;
  Navigator navigator_;
  double map_wait_ = 2.0, blocked_timeout_ = 10.0, costmap_period_ = 0.2, last_costmap_ = -1.0;
  bool new_map_ = false;         // a map came since the last check
  std::string blocked_;          // no way past the obstacles: why (the goal is held)
  PathGoal blocked_remaining_;   // the goal's waypoints still to go while blocked
  std::optional<Pose2D> start_goal_;  // from parameters, planned once a map runs
  double first_tick_ = -1.0;
  std::optional<NavigationPlan> plan_to_publish_;
  std::optional<nav_msgs::OccupancyGrid> costmap_to_publish_;
  std::uint64_t maps_ = 0, bad_maps_ = 0, replans_ = 0;
  nav_msgs::Path actual_path_;
  unsigned ticks_ = 0;
  bool force_diagnostics_ = false;

  omni_description::InlineCallbackQueue inline_queue_;  // the pose's; outlives the subscribers
  ros::Subscriber pose_sub_, simple_goal_sub_, path_sub_, clicked_sub_, teleop_sub_, footprint_sub_, clock_sub_,
      diagnostics_sub_, sim_sync_sub_, map_sub_;
  ros::Publisher cmd_pub_, planned_pub_, actual_pub_, workspace_pub_, goal_pub_, markers_pub_, global_plan_pub_,
      costmap_pub_;
  omni_description::LockstepClient<omni_msgs::SimSync> sync_;  // its steps are the simulator's cycles
  ros::ServiceServer stop_srv_, clear_srv_;
  ros::Timer timer_;
  std::unique_ptr<MoveBaseServer> move_base_server_;
  std::unique_ptr<PathServer> path_server_;
  // dynamic_reconfigure wants boost's. Declared before its server, so that it outlives it: a
  // parameter update in flight while the server goes locks it.
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<omni_control::FollowerParamsConfig>> reconfigure_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::thread lockstep_thread_;
  std::thread pose_step_thread_;  // without lockstep: a step on each pose
  std::mutex step_mutex_;         // one step at a time (without lockstep: the timer's and the pose's)
  std::atomic<bool> running_{false};
};

}  // namespace omni_control
