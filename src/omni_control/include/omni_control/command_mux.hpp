// Velocity command multiplexer (ROS-free), in the manner of twist_mux: each input has a
// priority and a timeout; the highest-priority active input wins, and its commands are
// passed on once each, as they come (never repeated, so the base's own command timeout still
// catches a silent source). A winner that falls silent keeps its precedence until its
// timeout. When the last input goes quiet, one zero follows; an idle mux stays silent.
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
  // What to send at `now`: the winner's command if not sent yet, one zero after the last
  // input went quiet, or nothing.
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
    bool sent = false;
  };
  std::vector<MuxInput> inputs_;
  std::vector<Slot> slots_;
  bool was_active_ = false;
};

}  // namespace omni_control
