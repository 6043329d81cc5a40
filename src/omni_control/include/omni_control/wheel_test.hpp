// One lifted wheel turned on its own, for the wiring check (ROS-free): a bounded speed and
// angle, a time limit, and the outcome from what the wheel's encoder reported. The control
// loop runs it in place of the base controller while it lasts, with the drivers' bench
// current on and the runaway detector watching.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace omni_control {

struct WheelTestLimits {
  double max_speed = 1.0;         // rad/s
  double max_angle = 3.14159265358979;  // rad: half a turn
  double max_timeout = 10.0;      // s
  double settle = 0.3;            // s at zero after turning, before the result
  // s with the tested drive off after settling: turning the bridge off clears the driver's
  // speed-loop integral, so a blocked wheel's stored push does not leap out when it is freed.
  double release = 0.05;
  // Below this fraction of the angle asked for, the wheel did not move.
  double moving_fraction = 0.2;
};
std::string validate(const WheelTestLimits& l);

struct WheelTestRequest {
  std::size_t wheel = 0;
  double speed = 0.5;   // rad/s, > 0
  double angle = 1.0;   // rad, signed: which way to turn
  double timeout = 5.0; // s for the turning
};

struct WheelTestResult {
  enum class Outcome { Ok, Runaway, NotMoving, Slow, Aborted };
  Outcome outcome = Outcome::Aborted;
  double turned = 0.0;      // rad, as the encoder saw it
  double peak_speed = 0.0;  // rad/s, the largest sensed |speed|
  double duration = 0.0;    // s
  std::string message;
};
const char* toString(WheelTestResult::Outcome o);

class WheelTest {
 public:
  WheelTest(std::size_t wheels, WheelTestLimits limits);

  // Starts a test at `now`, or says why not: another test running, a fresh cmd_vel, an
  // active goal, or a request out of bounds.
  std::string start(const WheelTestRequest& r, double now, bool cmd_fresh, bool goal_active,
                    const std::vector<double>& positions);
  // One control cycle while running: the encoder positions and speeds, and whether the runaway
  // detector has tripped. Returns the wheel commands (zero but for the wheel under test).
  std::vector<double> update(double now, const std::vector<double>& positions, const std::vector<double>& speeds,
                             bool runaway);
  // Ends a running test as aborted (a cmd_vel arrived, the hardware failed).
  void abort(double now, const std::string& why);

  bool running() const { return phase_ != Phase::Idle; }
  // The wheel under test (valid while running()).
  std::size_t wheel() const { return request_.wheel; }
  // Whether wheel i's drive is on: every one outside a test; only the tested one while it
  // turns and settles (a held wheel whose loop is positive feedback would run away from any
  // creep); none while it is released.
  bool driveEnabled(std::size_t i) const;
  // The last finished test's result; `finished()` counts them, for a waiting caller.
  const WheelTestResult& result() const { return result_; }
  unsigned finished() const { return finished_; }

 private:
  enum class Phase { Idle, Turning, Settling, Releasing };
  void finish(double now, WheelTestResult::Outcome o, const std::string& message);

  std::size_t wheels_;
  WheelTestLimits limits_;
  WheelTestRequest request_;
  Phase phase_ = Phase::Idle;
  double started_ = 0.0, settle_from_ = 0.0, release_from_ = 0.0;
  double start_position_ = 0.0;
  WheelTestResult result_, pending_;
  unsigned finished_ = 0;
};

}  // namespace omni_control
