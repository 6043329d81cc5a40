#include "omni_control/joy_publishing.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace omni_control {

std::string validateJoyTiming(double coalesce_interval, double autorepeat_rate) {
  std::ostringstream s;
  if (!(std::isfinite(coalesce_interval) && coalesce_interval >= 0.0))
    s << "coalesce_interval is " << coalesce_interval << " s; allowed: a number >= 0";
  else if (!(std::isfinite(autorepeat_rate) && autorepeat_rate >= 0.0))
    s << "autorepeat_rate is " << autorepeat_rate << " Hz; allowed: a number >= 0 (0 = off)";
  else if (autorepeat_rate * coalesce_interval > 1.0)
    // The joy node only warns; repeating faster than events may be coalesced is meaningless.
    s << "autorepeat_rate is " << autorepeat_rate << " Hz, faster than 1/coalesce_interval = "
      << 1.0 / coalesce_interval << " Hz; allowed: autorepeat_rate <= 1/coalesce_interval";
  return s.str();
}

JoyPublishTiming::JoyPublishTiming(double coalesce_interval, double autorepeat_rate)
    : coalesce_interval_(coalesce_interval),
      autorepeat_period_(autorepeat_rate > 0.0 ? 1.0 / autorepeat_rate : 0.0) {
  if (const std::string e = validateJoyTiming(coalesce_interval, autorepeat_rate); !e.empty())
    throw std::invalid_argument(e);
}

void JoyPublishTiming::reset(double now) {
  pending_ = false;
  last_publication_ = now;
}

bool JoyPublishTiming::onEvent(const JsEvent& event, double now) {
  const bool init = event.type & JsEvent::kInit;
  const std::uint8_t type = event.type & static_cast<std::uint8_t>(~JsEvent::kInit);
  if (type == JsEvent::kButton && !init) return true;
  if (type != JsEvent::kButton && type != JsEvent::kAxis) return false;  // ignored, as joy does
  // The window opens with the first event and is not extended by later ones, so a steady
  // stream of axis events is still published at least every coalesce_interval.
  if (!pending_) {
    pending_ = true;
    pending_since_ = now;
  }
  return false;
}

double JoyPublishTiming::nextDue() const {
  if (pending_) return pending_since_ + coalesce_interval_;
  if (autorepeat_period_ > 0.0) return last_publication_ + autorepeat_period_;
  return std::numeric_limits<double>::infinity();
}

bool JoyPublishTiming::due(double now) const {
  if (!pending_ && autorepeat_period_ <= 0.0) return false;
  // A clock that jumped back (a restarted simulation) must not hold publications back.
  const double since = pending_ ? pending_since_ : last_publication_;
  return now >= nextDue() || now < since;
}

void JoyPublishTiming::published(double now) {
  pending_ = false;
  last_publication_ = now;
}

bool applyAsJoyNode(JoyState& state, const JsEvent& event) {
  const bool init = event.type & JsEvent::kInit;
  const std::uint8_t type = event.type & static_cast<std::uint8_t>(~JsEvent::kInit);
  if (type == JsEvent::kAxis && init) {
    if (event.number < state.axes().size()) return false;
    JsEvent add = event;
    add.value = 0;
    return state.apply(add);
  }
  return state.apply(event);
}

}  // namespace omni_control
