// cunet_driver_sim: the four motor-driver stations on the CUnet shim, for running
// robot.launch with no robot. Each runs the motor and driver model of the Bullet fake
// hardware (motor.yaml: the same component, the same values) at the driver's own rate on
// the monotonic clock. Faults are injected through ~set_fault (omni_msgs/SetDriverFault); the
// motors' true wheel angles and speeds go out on ~joint_states at 50 Hz.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

#include <diagnostic_updater/diagnostic_updater.h>
#include <omni_msgs/SetDriverFault.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include "omni_description/guarded_thread.hpp"
#include "omni_description/ros_params.hpp"
#include "omni_hw/cunet_params.hpp"
#include "omni_hw/motor_params_ros.hpp"
#include "omni_hw/loop_timing.hpp"
#include "omni_sim/driver_params_ros.hpp"
#include "omni_sim/driver_station.hpp"
#include "omni_sim/unit_faults.hpp"

using omni_description::ParameterError;
using omni_description::readParam;
using omni_description::readRange;
using omni_description::guardedThread;

namespace omni_sim {
namespace {

// The bus, its links and keys, the motor: the real hardware's (omni_hw).
using namespace omni_hw;

class DriverSimNode {
 public:
  DriverSimNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : updater_(nh, pnh) {
    bus_ = readCunetBusConfig(pnh);
    DriverStationParams station;
    station.load_inertia = readRange(pnh, "driver_sim/load_inertia", station.load_inertia, 0.0, 1.0, false);
    station.stall_time = readRange(pnh, "driver_sim/stall_time", station.stall_time, 0.0, 60.0);
    station.stall_speed = readRange(pnh, "driver_sim/stall_speed", station.stall_speed, 0.0, 100.0);
    station.substeps = readParam(pnh, "driver_sim/substeps", station.substeps);
    if (const std::string e = validate(station); !e.empty()) throw ParameterError(e);
    const DriverParams driver = readDriverParams(pnh);
    rate_ = driver.rate;
    const double drop = readRange(pnh, "driver_sim/drop_fraction", 0.0, 0.0, 1.0, false);
    const double corrupt = readRange(pnh, "driver_sim/corrupt_fraction", 0.0, 0.0, 1.0, false);
    const auto seed = static_cast<std::uint32_t>(readParam(pnh, "driver_sim/seed", 1));
    const MotorParams motor = readMotorParams(pnh);
    auto link = openCunetLink(pnh, bus_, CunetRole::Drivers);
    auto key = readCunetKey(pnh, readParam(pnh, "driver_sim/generate_key", false));
    sim_ = std::make_unique<DriverSimulator>(bus_, motor, driver, station, std::move(link), key, seed);
    sim_->faults().setDropFraction(drop);
    sim_->faults().setCorruptFraction(corrupt);
    refused_.assign(bus_.drivers.size(), 0);
    replayed_.assign(bus_.drivers.size(), 0);
    for (const auto& d : bus_.drivers) joint_state_.name.push_back(d.joint);
    joint_state_.position.resize(bus_.drivers.size());
    joint_state_.velocity.resize(bus_.drivers.size());
    joint_state_.effort.resize(bus_.drivers.size());
    joint_pub_ = pnh.advertise<sensor_msgs::JointState>("joint_states", 10);
    updater_.setHardwareID("cunet_driver_sim");
    for (std::size_t i = 0; i < bus_.drivers.size(); ++i)
      updater_.add(bus_.describe(i), [this, i](diagnostic_updater::DiagnosticStatusWrapper& s) { diagnose(i, s); });
    fault_srv_ = pnh.advertiseService("set_fault", &DriverSimNode::onFault, this);
    ROS_INFO("CUnet driver simulator: %zu stations at %.0f Hz on %s", bus_.drivers.size(), rate_,
             sim_->endpoint().link().describe().c_str());
    thread_ = guardedThread("driver_sim", [this] { run(); }, [] {});
  }

  ~DriverSimNode() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

 private:
  struct Snapshot {
    std::uint8_t faults = 0;
    bool dropped = false;
    bool deaf = false;
    double speed = 0.0, target = 0.0;
    double last_command = 0.0;  // rad/s, the last one accepted
    bool pc_stale = true;
  };

  void run() {
    MonotonicRate rate(rate_);
    const auto start = std::chrono::steady_clock::now();
    double last = 0.0;
    std::vector<std::uint8_t> last_faults(bus_.drivers.size(), 0);
    constexpr double kJointStatePeriod = 0.02;  // 50 Hz
    double next_joint_state = 0.0;
    while (running_ && ros::ok()) {
      // Driver time is the monotonic clock; a late cycle integrates the real gap (capped so
      // that the plant's fixed substeps stay stable).
      const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double dt = std::min(now - last, 5.0 / rate_);
      last = now;
      const bool publish = now >= next_joint_state;
      if (publish) next_joint_state = std::max(next_joint_state + kJointStatePeriod, now);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        applyPending();
        sim_->cycle(now, dt);
        bool changed = false;
        snapshot_.resize(sim_->size());
        for (std::size_t i = 0; i < sim_->size(); ++i) {
          auto& st = sim_->station(i);
          snapshot_[i] = {st.faults(),        sim_->dropped(i),
                          sim_->deaf(i),      st.wheelSpeed(),
                          st.driver().target(), st.lastCommand().wheel_speed,
                          st.pcHeartbeatStale()};
          if (publish) {
            // The simulated wheel's truth, under the joint where the wheel is (its station may
            // be cabled to another joint's).
            const std::size_t u = sim_->wiring().unitOf(i);
            joint_state_.position[u] = st.wheelAngle();
            joint_state_.velocity[u] = st.wheelSpeed();
            joint_state_.effort[u] = st.driver().wheelTorque(st.driver().voltage(), st.wheelSpeed());
          }
          if (st.faults() != last_faults[i]) changed = true;
          last_faults[i] = st.faults();
        }
        frames_accepted_ = sim_->endpoint().count(cunet::Verdict::Accepted);
        frames_rejected_ = sim_->endpoint().rejected();
        for (std::size_t i = 0; i < sim_->size(); ++i) {
          refused_[i] = sim_->commandCount(i, cunet::SecureSession::Result::BadTag);
          replayed_[i] = sim_->commandCount(i, cunet::SecureSession::Result::Replayed);
        }
        if (changed) force_ = true;
      }
      if (publish) {  // outside the lock: publishing may take a while
        joint_state_.header.stamp = ros::Time::now();
        joint_pub_.publish(joint_state_);
      }
      if (force_.exchange(false))
        updater_.force_update();
      else
        updater_.update();
      rate.sleep();
    }
  }

  // Under mutex_, in the loop thread.
  void applyPending() {
    for (const auto& f : pending_) {
      if (!f.joint.empty()) {
        const std::size_t i = indexOf(f.joint);
        // The station's own faults, then its wheel unit's (wherever that is cabled).
        sim_->setDropped(i, f.dropped);
        sim_->setDeaf(i, f.deaf);
        MotorDriver& unit = sim_->stationOfUnit(i).driver();
        apply(unitFaultsOf(f), unit);
        sim_->swapUnits(i, f.swap_with.empty() ? i : indexOf(f.swap_with));
        const std::size_t u = sim_->wiring().unitOf(i);
        ROS_WARN("driver_sim: %s%s%s, its wheel %s%s%s%s", bus_.describe(i).c_str(), f.dropped ? " dropped" : " on the bus",
                 f.deaf ? ", deaf to the PC" : "", describe(unit).c_str(), f.encoder_glitch ? ", encoder glitch" : "",
                 u == i ? "" : ", cabled to the wheel of ", u == i ? "" : bus_.drivers[u].joint.c_str());
      }
      if (f.drop_fraction >= 0.0) sim_->faults().setDropFraction(f.drop_fraction);
      if (f.corrupt_fraction >= 0.0) sim_->faults().setCorruptFraction(f.corrupt_fraction);
    }
    pending_.clear();
  }

  std::size_t indexOf(const std::string& joint) const {
    for (std::size_t i = 0; i < bus_.drivers.size(); ++i)
      if (bus_.drivers[i].joint == joint) return i;
    throw std::out_of_range("no driver for joint '" + joint + "'");
  }

  bool onFault(omni_msgs::SetDriverFault::Request& req, omni_msgs::SetDriverFault::Response& res) {
    res.success = false;
    if (!req.joint.empty()) {
      try {
        indexOf(req.joint);
        if (!req.swap_with.empty()) indexOf(req.swap_with);
      } catch (const std::out_of_range& e) {
        res.message = e.what();
        return true;
      }
      if (const std::string e = validate(unitFaultsOf(req)); !e.empty()) {
        res.message = e;
        return true;
      }
    }
    if (req.drop_fraction > 1.0 || req.corrupt_fraction > 1.0 || std::isnan(req.drop_fraction) ||
        std::isnan(req.corrupt_fraction)) {
      res.message = "fractions are in [0, 1] (negative: unchanged)";
      return true;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.push_back(req);
    res.success = true;
    res.message = "queued for the next driver cycle";
    return true;
  }

  void diagnose(std::size_t i, diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    const Snapshot snap = i < snapshot_.size() ? snapshot_[i] : Snapshot{};
    using diagnostic_msgs::DiagnosticStatus;
    if (snap.dropped)
      s.summary(DiagnosticStatus::ERROR, "dropped from the bus (fault injection)");
    else if (snap.deaf)
      s.summary(DiagnosticStatus::ERROR, "deaf to the PC (fault injection)");
    else if (snap.faults & motor_protocol::kFaultStall)
      s.summary(DiagnosticStatus::ERROR, "motor stalled: output off until commanded zero");
    else if (snap.faults & motor_protocol::kFaultWatchdog)
      s.summary(DiagnosticStatus::WARN, "PC heartbeat stale: motor stopped");
    else if (snap.faults & motor_protocol::kFaultBadCommand)
      s.summary(DiagnosticStatus::WARN, "command failed its check or tag: ignored");
    else
      s.summary(DiagnosticStatus::OK, "driving");
    s.add("wheel speed (rad/s)", snap.speed);
    s.add("target (rad/s)", snap.target);
    s.add("last accepted command (rad/s)", snap.last_command);
    s.add("PC heartbeat", snap.pc_stale ? "stale" : "fresh");
    s.add("fault bits", static_cast<int>(snap.faults));
    s.add("frames accepted", frames_accepted_);
    s.add("frames rejected", frames_rejected_);
    s.add("commands refused: bad tag", i < refused_.size() ? refused_[i] : 0);
    s.add("commands refused: replayed", i < replayed_.size() ? replayed_[i] : 0);
    s.add("frames dropped by fault injection", sim_->faults().dropped());
    s.add("frames corrupted by fault injection", sim_->faults().corrupted());
  }

  CunetBusConfig bus_;
  double rate_ = 1000.0;
  std::unique_ptr<DriverSimulator> sim_;
  diagnostic_updater::Updater updater_;
  ros::ServiceServer fault_srv_;
  std::mutex mutex_;
  std::vector<omni_msgs::SetDriverFault::Request> pending_;
  std::vector<Snapshot> snapshot_;
  std::uint64_t frames_accepted_ = 0, frames_rejected_ = 0;
  std::vector<std::uint64_t> refused_, replayed_;  // commands, per driver
  ros::Publisher joint_pub_;
  sensor_msgs::JointState joint_state_;  // only the loop thread touches it
  std::atomic<bool> force_{false};
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace
}  // namespace omni_sim

int main(int argc, char** argv) {
  ros::init(argc, argv, "cunet_driver_sim");
  ros::NodeHandle nh, pnh("~");
  try {
    omni_sim::DriverSimNode node(nh, pnh);
    ros::spin();
  } catch (const omni_description::ParameterError& e) {
    ROS_FATAL("cunet_driver_sim: %s", e.what());
    return 1;
  } catch (const std::exception& e) {
    ROS_FATAL("cunet_driver_sim: %s", e.what());
    return 1;
  }
  return 0;
}
