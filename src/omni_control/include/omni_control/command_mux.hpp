// Velocity command multiplexer (ROS-free), in the manner of twist_mux: each input has a
// priority and a timeout; the freshest command of the highest-priority active input wins.
// Output is produced only while some input is active, plus one zero when the last one
// goes quiet, so that an idle mux leaves /cmd_vel silent.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "omni_control/kinematics.hpp"

namespace omni_control {

struct MuxInput {
  std::string name;
  int priority = 0;      // higher wins
  double timeout = 0.5;  // s after its last command an input is inactive
};

class CommandMux {
 public:
  // Throws std::invalid_argument for an empty or duplicate name or a non-positive timeout.
  explicit CommandMux(std::vector<MuxInput> inputs);

  // A command from input `index` at time `now` (s). Non-finite commands are refused and
  // count as nothing received (false).
  bool command(std::size_t index, const Twist2D& twist, double now);
  // Silences an input at once (e.g. a goal that ended).
  void release(std::size_t index);
  // What to send at `now`: the winning command, one zero after the last input went
  // quiet, or nothing.
  std::optional<Twist2D> update(double now);

  // Index of the input in control at `now`, if any.
  std::optional<std::size_t> active(double now) const;
  const std::vector<MuxInput>& inputs() const { return inputs_; }
  std::optional<std::size_t> indexOf(const std::string& name) const;

 private:
  struct Slot {
    Twist2D twist;
    double stamp = 0.0;
    bool have = false;
  };
  std::vector<MuxInput> inputs_;
  std::vector<Slot> slots_;
  bool was_active_ = false;
};

}  // namespace omni_control
