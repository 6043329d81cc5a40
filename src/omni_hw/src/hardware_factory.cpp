#include "omni_hw/hardware_factory.hpp"

#include <mutex>

#include <nav_msgs/Odometry.h>
#include <omni_msgs/SetWheelFault.h>

#include "omni_description/ros_params.hpp"
#include "omni_hw/cunet_params.hpp"
#include "omni_hw/cunet_robot_hw.hpp"
#include "omni_hw/sim_robot_hw.hpp"

using omni_description::ParameterError;
using omni_description::readParam;
using omni_description::readRange;

namespace omni_hw {
namespace {

// The Bullet fake hardware, publishing the simulator's ground truth at ground_truth_rate and at
// every cycle a lockstep client waits at (so the simulated camera has a sample at each frame's
// time). Ground truth is for tests and display: it goes to /sim/ground_truth, never into tf.
// It goes out in write(), once the controller has used the cycle's state (read() stepped the
// physics to `time`; write() only stores targets): a client that answers a sample at once,
// whatever the timing, lands its command in the next cycle.
class GroundTruthSimRobotHW : public SimRobotHW {
 public:
  GroundTruthSimRobotHW(std::vector<std::string> joints, std::unique_ptr<OmniPhysics> physics,
                        ros::NodeHandle& nh, double rate)
      : SimRobotHW(std::move(joints), std::move(physics)), period_(1.0 / rate) {
    pub_ = nh.advertise<nav_msgs::Odometry>("sim/ground_truth", 50);
    fault_srv_ = nh.advertiseService("sim/set_wheel_fault", &GroundTruthSimRobotHW::onFault, this);
  }

  void read(double time, double period) override {
    applyFaults();
    SimRobotHW::read(time, period);
  }

  void write(double time, double period) override {
    SimRobotHW::write(time, period);
    if (time + 1e-9 < next_publish_) return;
    next_publish_ = time + period_ - 1e-9;
    publishSimState(time);
  }

  void publishSimState(double time) override {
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

 private:
  // Service calls come on the spinner thread; the faults are applied in the loop thread.
  bool onFault(omni_msgs::SetWheelFault::Request& req, omni_msgs::SetWheelFault::Response& res) {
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

  void applyFaults() {
    std::lock_guard<std::mutex> lock(fault_mutex_);
    for (const auto& f : faults_) {
      MotorDriver& driver = physics().driver(indexOf(f.joint));
      driver.setStalled(f.stalled);
      if (f.encoder_glitch != 0) driver.injectEncoderGlitch(f.encoder_glitch);
      ROS_WARN("sim: fault injected on %s: %s", f.joint.c_str(), f.stalled ? "stalled" : "free");
    }
    faults_.clear();
  }

  ros::Publisher pub_;
  ros::ServiceServer fault_srv_;
  std::mutex fault_mutex_;
  std::vector<omni_msgs::SetWheelFault::Request> faults_;
  double period_;
  double next_publish_ = 0.0;
  double last_published_ = -1.0;
};

std::unique_ptr<RobotHW> createBullet(const std::vector<std::string>& joints,
                                      const SimRobotModel& model, ros::NodeHandle& nh,
                                      ros::NodeHandle& pnh) {
  FloorParams floor;
  try {
    floor = floorByName(readParam<std::string>(pnh, "floor", "carpet"));
  } catch (const std::invalid_argument& e) {
    throw ParameterError(e.what());
  }
  PhysicsParams physics;
  physics.step = readRange(pnh, "physics/step", physics.step, 0.0, 0.01);
  physics.suspension_stiffness =
      readRange(pnh, "physics/suspension_stiffness", physics.suspension_stiffness, 0.0, 1e7);
  physics.suspension_damping =
      readRange(pnh, "physics/suspension_damping", physics.suspension_damping, 0.0, 1e5, false);
  physics.contact_iterations = readParam(pnh, "physics/contact_iterations", physics.contact_iterations);
  if (const std::string e = validate(physics); !e.empty()) throw ParameterError(e);
  const double start_x = readRange(pnh, "start_x", 0.0, -100.0, 100.0, false);
  const double start_y = readRange(pnh, "start_y", 0.0, -100.0, 100.0, false);
  const double start_yaw = readRange(pnh, "start_yaw", 0.0, -10.0, 10.0, false);
  const double gt_rate = readRange(pnh, "ground_truth_rate", 100.0, 0.0, 1000.0);

  auto sim = std::make_unique<OmniPhysics>(model, floor, physics, readMotorParams(pnh),
                                           readDriverParams(pnh));
  sim->reset(start_x, start_y, start_yaw);
  ROS_INFO("Bullet fake hardware: floor '%s' (mu %.2f), start (%.3f, %.3f, %.3f rad), %.0f Hz physics",
           floor.name.c_str(), floor.friction, start_x, start_y, start_yaw, 1.0 / physics.step);
  return std::make_unique<GroundTruthSimRobotHW>(joints, std::move(sim), nh, gt_rate);
}

// The real robot: the PC's station on CUnet (config/cunet.yaml under the control loop).
std::unique_ptr<RobotHW> createCunet(const std::vector<std::string>& joints, ros::NodeHandle& pnh) {
  const CunetBusConfig bus = readCunetBusConfig(pnh);
  std::vector<std::string> mapped;
  for (const auto& d : bus.drivers) mapped.push_back(d.joint);
  if (mapped != joints) {
    std::string want, got;
    for (const auto& j : joints) want += (want.empty() ? "" : ", ") + j;
    for (const auto& j : mapped) got += (got.empty() ? "" : ", ") + j;
    throw ParameterError("parameter '" + pnh.resolveName("cunet/joints") + "' is [" + got +
                         "]; allowed: the control loop's joints in the same order, [" + want + "]");
  }
  auto link = openCunetLink(pnh, bus, CunetRole::Pc);
  auto hw = std::make_unique<CunetRobotHW>(bus, readMotorParams(pnh), std::move(link), readCunetKey(pnh));
  ROS_INFO("CUnet hardware: PC station %d, %zu drivers, %s", bus.pc_address, bus.drivers.size(),
           hw->endpoint().link().describe().c_str());
  return hw;
}

}  // namespace

std::vector<std::string> hardwareTypes() { return {"loopback", "bullet", "cunet"}; }

MotorParams readMotorParams(const ros::NodeHandle& nh) {
  MotorParams p;
  p.supply_voltage = readRange(nh, "motor/supply_voltage", p.supply_voltage, 0.0, 100.0);
  p.resistance = readRange(nh, "motor/resistance", p.resistance, 0.0, 100.0);
  p.back_emf = readRange(nh, "motor/back_emf", p.back_emf, 0.0, 10.0);
  p.torque_constant = readRange(nh, "motor/torque_constant", p.torque_constant, 0.0, 10.0);
  p.current_limit = readRange(nh, "motor/current_limit", p.current_limit, 0.0, 100.0);
  p.rotor_inertia = readRange(nh, "motor/rotor_inertia", p.rotor_inertia, 0.0, 1.0, false);
  p.viscous_friction = readRange(nh, "motor/viscous_friction", p.viscous_friction, 0.0, 1.0, false);
  p.pulley_ratio = readRange(nh, "motor/pulley_ratio", p.pulley_ratio, 0.0, 100.0);
  return p;
}

DriverParams readDriverParams(const ros::NodeHandle& nh) {
  DriverParams p;
  p.rate = readRange(nh, "driver/rate", p.rate, 0.0, 100000.0);
  p.kp = readRange(nh, "driver/kp", p.kp, 0.0, 1000.0, false);
  p.ki = readRange(nh, "driver/ki", p.ki, 0.0, 100000.0, false);
  p.encoder_cpr = readRange(nh, "driver/encoder_cpr", p.encoder_cpr, 0.0, 1e7);
  p.speed_filter = readRange(nh, "driver/speed_filter", p.speed_filter, 0.0, 1.0, false);
  return p;
}

std::unique_ptr<RobotHW> createRobotHW(const std::string& type,
                                       const std::vector<std::string>& joints,
                                       const SimRobotModel& model, ros::NodeHandle& nh,
                                       ros::NodeHandle& pnh) {
  if (type == "loopback") return std::make_unique<LoopbackRobotHW>(joints);
  if (type == "bullet") return createBullet(joints, model, nh, pnh);
  if (type == "cunet") return createCunet(joints, pnh);
  std::string allowed;
  for (const auto& t : hardwareTypes()) allowed += (allowed.empty() ? "" : ", ") + t;
  throw ParameterError("parameter '" + pnh.resolveName("hardware") + "' is '" + type +
                       "'; allowed: " + allowed);
}

}  // namespace omni_hw
