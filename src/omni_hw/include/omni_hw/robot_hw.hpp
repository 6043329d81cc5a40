// ROS-free hardware abstraction in the shape of ros_control's RobotHW: joint state
// handles, velocity command handles, and read()/write() called by a fixed-rate loop.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace omni_hw {

// Read-only view of one joint's state, owned by a RobotHW.
class JointStateHandle {
 public:
  JointStateHandle(std::string name, const double* position, const double* velocity,
                   const double* effort);
  const std::string& name() const { return name_; }
  double position() const { return *position_; }
  double velocity() const { return *velocity_; }
  double effort() const { return *effort_; }

 private:
  std::string name_;
  const double* position_;
  const double* velocity_;
  const double* effort_;
};

// A joint's state plus its velocity command (rad/s), as ros_control's JointHandle.
class VelocityJointHandle : public JointStateHandle {
 public:
  VelocityJointHandle(const JointStateHandle& state, double* command);
  void setCommand(double velocity) { *command_ = velocity; }
  double command() const { return *command_; }

 private:
  double* command_;
};

// How the hardware is doing; anything but Ok stops the wheels.
struct HardwareHealth {
  enum class Level { Ok, Warn, Error };
  Level level = Level::Ok;
  std::string message = "ok";
};

using DiagnosticValues = std::vector<std::pair<std::string, std::string>>;

class RobotHW {
 public:
  // The joints, in the order of the paper's eq. 1 (wheel_0_joint ... wheel_3_joint).
  explicit RobotHW(std::vector<std::string> joint_names);
  virtual ~RobotHW() = default;
  RobotHW(const RobotHW&) = delete;
  RobotHW& operator=(const RobotHW&) = delete;

  // Brings the joint states up to `time` (seconds); `period` is the time since the last read.
  virtual void read(double time, double period) = 0;
  // Sends the current commands to the hardware.
  virtual void write(double time, double period) = 0;
  virtual HardwareHealth health() const { return {}; }
  // Key/value detail for /diagnostics (counters, per-device state); called at its 1 Hz.
  virtual DiagnosticValues diagnosticValues() const { return {}; }

  // Drives off cuts every motor's output (the drivers disabled), whatever the commands: a
  // speed loop turned into positive feedback (a motor or an encoder reversed on its own)
  // runs away even at a zero command, so only cutting the output stops it.
  void setDrivesEnabled(bool enabled) { drive_enabled_.assign(size(), enabled); }
  // One joint's drive (i in joint order): a wheel tested alone turns with the others' cut.
  void setDriveEnabled(std::size_t i, bool enabled) { drive_enabled_.at(i) = enabled; }
  bool driveEnabled(std::size_t i) const { return drive_enabled_.at(i); }
  // Bench current: the drivers' low current limit, while one lifted wheel is tested on its
  // own. A loop that runs away then gains speed slowly enough to be stopped in time.
  void setBenchCurrent(bool on) { bench_current_ = on; }
  bool benchCurrent() const { return bench_current_; }

  const std::vector<std::string>& jointNames() const { return names_; }
  std::size_t size() const { return names_.size(); }
  // Throw std::out_of_range for a joint this hardware does not have.
  JointStateHandle stateHandle(const std::string& joint) const;
  VelocityJointHandle velocityHandle(const std::string& joint);

 protected:
  std::size_t indexOf(const std::string& joint) const;
  // Storage the handles point into; derived classes fill state and read commands.
  std::vector<double> position_, velocity_, effort_, command_;
  std::vector<bool> drive_enabled_;  // per joint, all true at start
  bool bench_current_ = false;

 private:
  std::vector<std::string> names_;
};

// Ideal wheels for tests and the first demo: each joint's velocity follows its command
// exactly, one cycle later, and its position integrates that velocity.
class LoopbackRobotHW : public RobotHW {
 public:
  using RobotHW::RobotHW;
  void read(double time, double period) override;
  void write(double time, double period) override;

 private:
  std::vector<double> sent_;  // commands as last written
};

}  // namespace omni_hw
