#include "omni_control/teleop.hpp"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace omni_control {

namespace {

const std::set<std::string> kLinearKeys{"x", "y", "z"};
const std::set<std::string> kAngularKeys{"yaw", "pitch", "roll"};
// The Linux joystick API numbers axes and buttons with one byte.
constexpr int kMaxIndex = 255;

std::string keyList(const std::set<std::string>& keys) {
  std::string s;
  for (const auto& k : keys) s += (s.empty() ? "" : ", ") + k;
  return s;
}

std::string checkIndex(const std::string& name, int index) {
  if (index >= -1 && index <= kMaxIndex) return {};
  std::ostringstream s;
  s << "parameter '" << name << "' is " << index << "; allowed: -1 (none) or an index in [0, "
    << kMaxIndex << "]";
  return s.str();
}

std::string checkAxes(const std::string& axis_name, const std::map<std::string, int>& axes,
                      const std::string& scale_name, const std::map<std::string, double>& scales,
                      const std::string& turbo_name, const std::map<std::string, double>& turbo,
                      const std::set<std::string>& keys) {
  for (const auto& [key, index] : axes) {
    if (!keys.count(key))
      return "parameter '" + axis_name + "' has the key '" + key + "'; allowed keys: " + keyList(keys);
    if (std::string e = checkIndex(axis_name + "/" + key, index); !e.empty()) return e;
    if (index >= 0 && !scales.count(key))
      return "parameter '" + scale_name + "' has no '" + key + "', which '" + axis_name +
             "' maps; allowed: a scale for every mapped axis";
  }
  for (const auto* map : {&scales, &turbo}) {
    const std::string& name = map == &scales ? scale_name : turbo_name;
    for (const auto& [key, scale] : *map) {
      if (!keys.count(key))
        return "parameter '" + name + "' has the key '" + key + "'; allowed keys: " + keyList(keys);
      if (!axes.count(key))
        return "parameter '" + name + "' scales '" + key + "', which '" + axis_name +
               "' does not map; allowed: only mapped axes";
      if (!std::isfinite(scale)) {
        std::ostringstream s;
        s << "parameter '" << name << "/" << key << "' is " << scale << "; allowed: a finite number";
        return s.str();
      }
    }
  }
  return {};
}

double scaled(const std::vector<float>& axes, const std::map<std::string, int>& axis_map,
              const std::map<std::string, double>& scales, const std::map<std::string, double>* turbo,
              const std::string& key) {
  const auto axis = axis_map.find(key);
  if (axis == axis_map.end() || axis->second < 0) return 0.0;
  double scale = scales.at(key);  // validated: every mapped axis has a scale
  if (turbo) {
    const auto t = turbo->find(key);
    if (t != turbo->end()) scale = t->second;
  }
  return static_cast<double>(axes[static_cast<std::size_t>(axis->second)]) * scale;
}

bool held(const std::vector<std::int32_t>& buttons, int index) {
  return index >= 0 && buttons[static_cast<std::size_t>(index)] != 0;
}

}  // namespace

std::string validateTeleopConfig(const TeleopConfig& c) {
  for (const auto& [name, index] : {std::pair<const char*, int>{"enable_button", c.enable_button},
                                    {"enable_turbo_button", c.enable_turbo_button},
                                    {"turn_left_button", c.turn_left_button},
                                    {"turn_right_button", c.turn_right_button}})
    if (std::string e = checkIndex(name, index); !e.empty()) return e;
  if (c.require_enable_button && c.enable_button < 0)
    return "parameter 'enable_button' is -1 while require_enable_button is true; allowed: an "
           "index >= 0, or require_enable_button false";
  if (std::string e = checkAxes("axis_linear", c.axis_linear, "scale_linear", c.scale_linear,
                                "scale_linear_turbo", c.scale_linear_turbo, kLinearKeys);
      !e.empty())
    return e;
  if (std::string e = checkAxes("axis_angular", c.axis_angular, "scale_angular", c.scale_angular,
                                "scale_angular_turbo", c.scale_angular_turbo, kAngularKeys);
      !e.empty())
    return e;
  std::ostringstream s;
  if (!(std::isfinite(c.turn_speed) && c.turn_speed >= 0.0))
    s << "parameter 'turn_speed' is " << c.turn_speed << "; allowed: a finite number >= 0 (rad/s)";
  else if (!(std::isfinite(c.joy_timeout) && c.joy_timeout > 0.0 && c.joy_timeout <= 60.0))
    s << "parameter 'joy_timeout' is " << c.joy_timeout << "; allowed: a number in (0, 60] (s)";
  return s.str();
}

bool TeleopTwist::isZero() const {
  return linear_x == 0.0 && linear_y == 0.0 && linear_z == 0.0 && angular_x == 0.0 &&
         angular_y == 0.0 && angular_z == 0.0;
}

const char* toString(TeleopState state) {
  switch (state) {
    case TeleopState::Waiting: return "waiting for joy";
    case TeleopState::Active: return "active";
    case TeleopState::Released: return "released";
    case TeleopState::TimedOut: return "timed out";
  }
  return "?";
}

Teleop::Teleop(TeleopConfig config) : config_(std::move(config)) {
  if (const std::string e = validateTeleopConfig(config_); !e.empty()) throw std::invalid_argument(e);
}

std::string Teleop::checkInput(const std::vector<float>& axes,
                               const std::vector<std::int32_t>& buttons) const {
  std::ostringstream s;
  for (std::size_t i = 0; i < axes.size(); ++i)
    if (!std::isfinite(axes[i])) {
      s << "axis " << i << " is " << axes[i];
      return s.str();
    }
  for (const auto* map : {&config_.axis_linear, &config_.axis_angular})
    for (const auto& [key, index] : *map)
      if (index >= 0 && static_cast<std::size_t>(index) >= axes.size()) {
        s << axes.size() << " axes, but " << (map == &config_.axis_linear ? "axis_linear/" : "axis_angular/")
          << key << " is axis " << index;
        return s.str();
      }
  const std::pair<const char*, int> needed[] = {
      {"enable_button", config_.require_enable_button ? config_.enable_button : -1},
      {"enable_turbo_button", config_.enable_turbo_button},
      {"turn_left_button", config_.turn_left_button},
      {"turn_right_button", config_.turn_right_button}};
  for (const auto& [name, index] : needed)
    if (index >= 0 && static_cast<std::size_t>(index) >= buttons.size()) {
      s << buttons.size() << " buttons, but " << name << " is button " << index;
      return s.str();
    }
  return {};
}

TeleopOutput Teleop::stop(TeleopState next) {
  state_ = next;
  turbo_ = false;
  TeleopOutput out;
  if (!zero_sent_) {
    out.publish = true;  // the twist is zero
    zero_sent_ = true;
  }
  return out;
}

TeleopOutput Teleop::onJoy(const std::vector<float>& axes, const std::vector<std::int32_t>& buttons,
                           double now) {
  last_joy_ = now;
  if (std::string why = checkInput(axes, buttons); !why.empty()) {
    // A message that cannot be read is no proof that the button is still held.
    ++refused_;
    TeleopOutput out = stop(TeleopState::Released);
    out.refused = std::move(why);
    return out;
  }
  const bool turbo = held(buttons, config_.enable_turbo_button);
  // As in teleop_twist_joy, the turbo button enables on its own.
  const bool enabled = turbo || !config_.require_enable_button || held(buttons, config_.enable_button);
  if (!enabled) return stop(TeleopState::Released);

  const auto* linear_turbo = turbo ? &config_.scale_linear_turbo : nullptr;
  const auto* angular_turbo = turbo ? &config_.scale_angular_turbo : nullptr;
  TeleopOutput out;
  out.publish = true;
  TeleopTwist& t = out.twist;
  t.linear_x = scaled(axes, config_.axis_linear, config_.scale_linear, linear_turbo, "x");
  t.linear_y = scaled(axes, config_.axis_linear, config_.scale_linear, linear_turbo, "y");
  t.linear_z = scaled(axes, config_.axis_linear, config_.scale_linear, linear_turbo, "z");
  t.angular_z = scaled(axes, config_.axis_angular, config_.scale_angular, angular_turbo, "yaw");
  t.angular_y = scaled(axes, config_.axis_angular, config_.scale_angular, angular_turbo, "pitch");
  t.angular_x = scaled(axes, config_.axis_angular, config_.scale_angular, angular_turbo, "roll");
  // A held turn button is an explicit request: it replaces the stick's yaw; both cancel.
  const bool left = held(buttons, config_.turn_left_button);
  const bool right = held(buttons, config_.turn_right_button);
  if (left || right) t.angular_z = config_.turn_speed * ((left ? 1.0 : 0.0) - (right ? 1.0 : 0.0));

  state_ = TeleopState::Active;
  turbo_ = turbo;
  zero_sent_ = false;  // even a zero stick: the release still sends its one zero, as teleop_twist_joy
  return out;
}

TeleopOutput Teleop::onTimer(double now) {
  if (state_ != TeleopState::Active) return {};
  // A clock that jumped back (a restarted simulation) makes the last message stale too.
  if (now - last_joy_ >= config_.joy_timeout || now < last_joy_) return stop(TeleopState::TimedOut);
  return {};
}

}  // namespace omni_control
