// Joystick teleoperation: sensor_msgs/Joy state -> a velocity command (ROS-free).
//
// Parameter names and semantics follow teleop_twist_joy: the command is sent while the enable
// button (or the turbo button, which also enables) is held, with axis_* mapping twist fields to
// joystick axes and scale_* (or scale_*_turbo) scaling them; on release exactly one zero command
// goes out, then nothing. Added for the paper's pad: push buttons that turn at turn_speed, and
// a joy_timeout after which a silent joystick stops the robot with one zero command.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace omni_control {

struct TeleopConfig {
  int enable_button = 0;
  int enable_turbo_button = -1;  // -1 = none
  bool require_enable_button = true;
  // Keys: x, y, z for linear; yaw, pitch, roll for angular. An axis index of -1 = unmapped.
  std::map<std::string, int> axis_linear{{"x", 1}, {"y", 0}};
  std::map<std::string, double> scale_linear{{"x", 0.3}, {"y", 0.3}};
  std::map<std::string, double> scale_linear_turbo{{"x", 0.4}, {"y", 0.4}};
  std::map<std::string, int> axis_angular{{"yaw", 3}};
  std::map<std::string, double> scale_angular{{"yaw", 1.0}};
  // A key missing here uses the normal scale (teleop_twist_joy would send 0 for it).
  std::map<std::string, double> scale_angular_turbo;
  int turn_left_button = 4;   // -1 = none
  int turn_right_button = 5;  // -1 = none
  double turn_speed = 1.0;    // rad/s, counter-clockwise for the left button
  double joy_timeout = 0.5;   // s of ROS time without a Joy message before stopping
};

// Empty when the configuration is usable, otherwise what is wrong, naming the parameter.
std::string validateTeleopConfig(const TeleopConfig& config);

struct TeleopTwist {
  double linear_x = 0.0, linear_y = 0.0, linear_z = 0.0;
  double angular_x = 0.0, angular_y = 0.0, angular_z = 0.0;
  bool isZero() const;
};

enum class TeleopState {
  Waiting,   // no Joy message yet
  Active,    // enabled: a command on every Joy message
  Released,  // enable button released (or a refused message): one zero sent, then silence
  TimedOut,  // no Joy message for joy_timeout while active: one zero sent, then silence
};
const char* toString(TeleopState state);

// What to do after an input.
struct TeleopOutput {
  bool publish = false;
  TeleopTwist twist;
  std::string refused;  // non-empty: the Joy message was refused, and why
};

class Teleop {
 public:
  // Throws std::invalid_argument when validateTeleopConfig() finds a problem.
  explicit Teleop(TeleopConfig config);

  // A Joy message received at `now` (s).
  TeleopOutput onJoy(const std::vector<float>& axes, const std::vector<std::int32_t>& buttons,
                     double now);
  // The periodic check at `now` (s): one zero command when the joystick fell silent.
  TeleopOutput onTimer(double now);

  TeleopState state() const { return state_; }
  bool turbo() const { return turbo_; }
  std::uint64_t refusedCount() const { return refused_; }
  const TeleopConfig& config() const { return config_; }

 private:
  // Why these axes/buttons cannot be used with the configuration; empty when they can.
  std::string checkInput(const std::vector<float>& axes, const std::vector<std::int32_t>& buttons) const;
  // Enters `next`, with one zero command unless the last command sent was already zero.
  TeleopOutput stop(TeleopState next);

  TeleopConfig config_;
  TeleopState state_ = TeleopState::Waiting;
  bool turbo_ = false;
  // Nothing has moved at start, so no zero is owed: a released pad stays silent from the
  // start instead of claiming the command mux with a zero.
  bool zero_sent_ = true;
  double last_joy_ = 0.0;
  std::uint64_t refused_ = 0;
};

}  // namespace omni_control
