#include "omni_sim/ground_truth_robot_hw.hpp"

#include <nav_msgs/Odometry.h>

namespace omni_sim {

GroundTruthRobotHW::GroundTruthRobotHW(std::vector<std::string> joints, std::unique_ptr<OmniPhysics> physics,
                                       ros::NodeHandle& nh, double rate)
    : SimRobotHW(std::move(joints), std::move(physics)), period_(1.0 / rate) {
  pub_ = nh.advertise<nav_msgs::Odometry>("sim/ground_truth", 50);
  fault_srv_ = nh.advertiseService("sim/set_wheel_fault", &GroundTruthRobotHW::onFault, this);
}

void GroundTruthRobotHW::read(double time, double period) {
  applyFaults();
  SimRobotHW::read(time, period);
}

void GroundTruthRobotHW::write(double time, double period) {
  SimRobotHW::write(time, period);
  if (time + 1e-9 < next_publish_) return;
  next_publish_ = time + period_ - 1e-9;
  publishState(time);
}

void GroundTruthRobotHW::publishState(double time) {
  if (time == last_published_) return;
  last_published_ = time;
  const GroundTruth gt = physics().groundTruth();
  nav_msgs::Odometry msg;
  msg.header.stamp = ros::Time(time);
  msg.header.frame_id = "world";
  msg.child_frame_id = "base_link";
  const Eigen::Quaterniond q(gt.pose.linear());
  msg.pose.pose.position.x = gt.pose.translation().x();
  msg.pose.pose.position.y = gt.pose.translation().y();
  msg.pose.pose.position.z = gt.pose.translation().z();
  msg.pose.pose.orientation.x = q.x();
  msg.pose.pose.orientation.y = q.y();
  msg.pose.pose.orientation.z = q.z();
  msg.pose.pose.orientation.w = q.w();
  // nav_msgs/Odometry: the twist is in the child frame.
  const Eigen::Vector3d v = gt.pose.linear().transpose() * gt.linear;
  const Eigen::Vector3d w = gt.pose.linear().transpose() * gt.angular;
  msg.twist.twist.linear.x = v.x();
  msg.twist.twist.linear.y = v.y();
  msg.twist.twist.linear.z = v.z();
  msg.twist.twist.angular.x = w.x();
  msg.twist.twist.angular.y = w.y();
  msg.twist.twist.angular.z = w.z();
  pub_.publish(msg);
}

bool GroundTruthRobotHW::onFault(omni_msgs::SetWheelFault::Request& req, omni_msgs::SetWheelFault::Response& res) {
  try {
    indexOf(req.joint);
  } catch (const std::out_of_range& e) {
    res.success = false;
    res.message = e.what();
    return true;
  }
  std::lock_guard<std::mutex> lock(fault_mutex_);
  faults_.push_back(req);
  res.success = true;
  res.message = req.joint + (req.stalled ? " stalled" : " free");
  return true;
}

void GroundTruthRobotHW::applyFaults() {
  std::lock_guard<std::mutex> lock(fault_mutex_);
  for (const auto& f : faults_) {
    MotorDriver& driver = physics().driver(indexOf(f.joint));
    driver.setStalled(f.stalled);
    if (f.encoder_glitch != 0) driver.injectEncoderGlitch(f.encoder_glitch);
    ROS_WARN("sim: fault injected on %s: %s", f.joint.c_str(), f.stalled ? "stalled" : "free");
  }
  faults_.clear();
}

}  // namespace omni_sim
