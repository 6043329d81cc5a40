#include "omni_control/command_mux.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

namespace omni_control {

CommandMux::CommandMux(std::vector<MuxInput> inputs) : inputs_(std::move(inputs)), slots_(inputs_.size()) {
  std::set<std::string> names;
  for (const MuxInput& in : inputs_) {
    if (in.name.empty()) throw std::invalid_argument("mux: an input has no name");
    if (!names.insert(in.name).second) throw std::invalid_argument("mux: input '" + in.name + "' is listed twice");
    if (!std::isfinite(in.timeout) || in.timeout <= 0.0)
      throw std::invalid_argument("mux: input '" + in.name + "' needs a timeout > 0");
  }
}

bool CommandMux::command(std::size_t index, const Twist2D& twist, double now) {
  if (index >= slots_.size()) return false;
  if (!std::isfinite(twist.vx) || !std::isfinite(twist.vy) || !std::isfinite(twist.wz) || !std::isfinite(now))
    return false;
  slots_[index] = {twist, now, true, false};
  return true;
}

void CommandMux::release(std::size_t index) {
  if (index < slots_.size()) slots_[index].have = false;
}

std::optional<std::size_t> CommandMux::active(double now) const {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    const Slot& s = slots_[i];
    // A command from the future (a clock that went back) is as good as none.
    if (!s.have || now - s.stamp > inputs_[i].timeout || s.stamp > now + 1e-9) continue;
    if (!best || inputs_[i].priority > inputs_[*best].priority) best = i;
  }
  return best;
}

std::optional<Twist2D> CommandMux::update(double now) {
  const std::optional<std::size_t> winner = active(now);
  if (winner) {
    was_active_ = true;
    Slot& slot = slots_[*winner];
    if (slot.sent) return std::nullopt;
    slot.sent = true;
    return slot.twist;
  }
  if (was_active_) {
    was_active_ = false;
    return Twist2D{};
  }
  return std::nullopt;
}

std::optional<std::size_t> CommandMux::indexOf(const std::string& name) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].name == name) return i;
  return std::nullopt;
}

}  // namespace omni_control
