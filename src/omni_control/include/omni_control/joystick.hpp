// Linux joystick events to the joy package's sensor_msgs/Joy layout (ROS-free).
//
// The kernel streams `struct js_event` records (8 bytes: u32 time in ms, s16 value, u8 type,
// u8 number) from /dev/input/js*; a FIFO of the same records works too. Reads may return any
// number of bytes, so the parser keeps partial records. Axes are mapped as the joy node does:
// a deadzone around zero, rescaled so that the range still reaches ±1, and the sign flipped
// (the kernel reports "up" and "left" as negative, the joy node as positive). Buttons are 0/1.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace omni_control {

struct JsEvent {
  std::uint32_t time_ms = 0;
  std::int16_t value = 0;
  std::uint8_t type = 0;    // 0x01 button, 0x02 axis, | 0x80 for the initial state
  std::uint8_t number = 0;  // axis or button index
  static constexpr std::uint8_t kButton = 0x01, kAxis = 0x02, kInit = 0x80;
};

// Splits a byte stream into js_event records, across short reads.
class JsEventParser {
 public:
  // Appends `n` bytes; returns the complete events they finish.
  std::vector<JsEvent> feed(const std::uint8_t* data, std::size_t n);
  std::size_t pending() const { return buffer_.size(); }
  void reset() { buffer_.clear(); }

 private:
  std::vector<std::uint8_t> buffer_;
};

// The state the joy node publishes, updated event by event.
class JoyState {
 public:
  // deadzone in [0, 1): the fraction of the axis range around zero that reads 0.
  explicit JoyState(double deadzone = 0.05);
  // Applies one event; returns true when the published state changed.
  bool apply(const JsEvent& event);
  const std::vector<float>& axes() const { return axes_; }
  const std::vector<std::int32_t>& buttons() const { return buttons_; }
  // joy's mapping of a raw axis value.
  double scaleAxis(std::int16_t raw) const;

 private:
  double deadzone_;
  std::vector<float> axes_;
  std::vector<std::int32_t> buttons_;
};

std::string validateDeadzone(double deadzone);

}  // namespace omni_control
