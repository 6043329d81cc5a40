// Runaway detection on the control loop's side of the wheels (ROS-free). A motor or an
// encoder reversed on its own turns the driver's own speed loop into positive feedback: the
// wheel then turns against its command, ever faster, and even a zero command does not stop
// it; only cutting the drives does. The detector compares each wheel's sensed speed with the
// command it was sent, every control cycle, and latches the first wheel found.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace omni_control {

struct RunawayParams {
  // rad/s: a smaller command counts as none (the wheel is held).
  double min_command = 0.3;
  // rad/s a commanded wheel may turn against its command while its loop brings it round
  // (a reversal lags the command by the loop's response).
  double against_speed = 0.3;
  // rad/s a wheel may turn beyond its command in its own direction (a push, a stop's lag).
  double over_speed = 2.0;
  // Consecutive cycles the wheel must get worse, each one by its own motion (further against
  // the command, or faster): a healthy loop always brings the wheel back toward its command,
  // and a push or a lag behind a falling command does not keep the wheel speeding up.
  int cycles = 2;
};

// Empty when valid; otherwise names the parameter, the value and what is allowed.
std::string validate(const RunawayParams& p);

class RunawayDetector {
 public:
  RunawayDetector(std::size_t wheels, RunawayParams params);

  // One control cycle: each wheel's last sent command and its sensed speed (rad/s, joint
  // convention). Returns true on the cycle a runaway is found; it stays latched until rearm().
  // Throws std::invalid_argument for the wrong number of values; non-finite speeds count as
  // a runaway of that wheel (nothing can be trusted from it).
  bool update(const std::vector<double>& commands, const std::vector<double>& speeds);
  bool tripped() const { return tripped_; }
  // The wheel found, its command and its speed at that cycle (valid while tripped()).
  std::size_t wheel() const { return wheel_; }
  double command() const { return command_; }
  double speed() const { return speed_; }
  void rearm();

 private:
  RunawayParams params_;
  std::vector<double> last_badness_;
  std::vector<int> worse_for_;
  std::vector<double> last_speed_;
  bool tripped_ = false;
  std::size_t wheel_ = 0;
  double command_ = 0.0, speed_ = 0.0;
};

}  // namespace omni_control
