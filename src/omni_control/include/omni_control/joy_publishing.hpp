// When the joystick driver publishes /joy, as the ROS joy node decides it (ROS-free).
//
// joy sends a button press or release at once, so that none is missed; axis events and the
// initial-state burst start a coalesce window, and everything that arrives within it goes out
// as one message. With autorepeat on, the last state is sent again whenever nothing has been
// published for 1/autorepeat_rate. Times are seconds on any clock that the caller keeps using.
#pragma once

#include <string>

#include "omni_control/joystick.hpp"

namespace omni_control {

class JoyPublishTiming {
 public:
  // coalesce_interval >= 0 s; autorepeat_rate >= 0 Hz, 0 = off. Throws std::invalid_argument.
  JoyPublishTiming(double coalesce_interval, double autorepeat_rate);

  // The device (re)connected at `now`: nothing pending, autorepeat counts from now.
  void reset(double now);
  // An event arrived at `now`. True: publish at once. Otherwise a publication may be pending.
  bool onEvent(const JsEvent& event, double now);
  // True when a publication is due at `now` (end of the coalesce window, or autorepeat).
  bool due(double now) const;
  // The earliest time at which due() turns true; +infinity when nothing is scheduled.
  double nextDue() const;
  // Call after every publication.
  void published(double now);
  bool pending() const { return pending_; }

 private:
  double coalesce_interval_;
  double autorepeat_period_;  // 0 = off
  bool pending_ = false;
  double pending_since_ = 0.0;
  double last_publication_ = 0.0;
};

// Applies `event` to `state` as the joy node does with its default default_trig_val=false:
// the kernel's initial axis values are not trusted, so an initial axis event only adds the
// axis (reading 0) and never sets its value. Returns JoyState::apply's "changed".
bool applyAsJoyNode(JoyState& state, const JsEvent& event);

// Empty when the pair is usable, otherwise what is wrong with it.
std::string validateJoyTiming(double coalesce_interval, double autorepeat_rate);

}  // namespace omni_control
