#include "omni_control/joystick.hpp"

#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace omni_control {

std::vector<JsEvent> JsEventParser::feed(const std::uint8_t* data, std::size_t n) {
  buffer_.insert(buffer_.end(), data, data + n);
  std::vector<JsEvent> events;
  std::size_t offset = 0;
  while (buffer_.size() - offset >= 8) {
    const std::uint8_t* r = buffer_.data() + offset;
    JsEvent e;
    // struct js_event is little-endian on every Linux target this runs on.
    e.time_ms = static_cast<std::uint32_t>(r[0]) | static_cast<std::uint32_t>(r[1]) << 8 |
                static_cast<std::uint32_t>(r[2]) << 16 | static_cast<std::uint32_t>(r[3]) << 24;
    e.value = static_cast<std::int16_t>(static_cast<std::uint16_t>(r[4] | r[5] << 8));
    e.type = r[6];
    e.number = r[7];
    events.push_back(e);
    offset += 8;
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<long>(offset));
  return events;
}

std::string validateDeadzone(double deadzone) {
  if (std::isfinite(deadzone) && deadzone >= 0.0 && deadzone < 1.0) return {};
  std::ostringstream s;
  s << "parameter 'deadzone' is " << deadzone << "; allowed: 0 <= deadzone < 1";
  return s.str();
}

JoyState::JoyState(double deadzone) : deadzone_(deadzone) {
  if (const std::string e = validateDeadzone(deadzone); !e.empty()) throw std::invalid_argument(e);
}

double JoyState::scaleAxis(std::int16_t raw) const {
  const double dead = 32767.0 * deadzone_;
  double v = raw;
  if (v > dead) v -= dead;
  else if (v < -dead) v += dead;
  else v = 0.0;
  // Rescaled so that full deflection still reads ±1; the sign flipped, as the joy node does.
  const double scaled = -v / (32767.0 - dead);
  return std::max(-1.0, std::min(1.0, scaled));
}

bool JoyState::apply(const JsEvent& event) {
  const std::uint8_t type = event.type & static_cast<std::uint8_t>(~JsEvent::kInit);
  if (type == JsEvent::kAxis) {
    if (event.number >= axes_.size()) axes_.resize(event.number + 1u, 0.0f);
    const float v = static_cast<float>(scaleAxis(event.value));
    const bool changed = axes_[event.number] != v;
    axes_[event.number] = v;
    return changed;
  }
  if (type == JsEvent::kButton) {
    if (event.number >= buttons_.size()) buttons_.resize(event.number + 1u, 0);
    const std::int32_t v = event.value ? 1 : 0;
    const bool changed = buttons_[event.number] != v;
    buttons_[event.number] = v;
    return changed;
  }
  return false;  // unknown event types are ignored
}

}  // namespace omni_control
