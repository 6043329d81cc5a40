// Checks of configuration values, shared by every ROS-free core and by readRange (header
// only, no ROS). Each returns "" when the value is allowed, otherwise
// "<what> is <value>; allowed: ...", the message a node stops with.
#pragma once

#include <cmath>
#include <initializer_list>
#include <sstream>
#include <string>

namespace omni_description {

// A value as the messages below write it (shortest round form, as std::ostream does).
inline std::string formatNumber(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

// A finite number in [lo, hi], or (lo, hi] when lo_open.
inline std::string checkRange(const std::string& what, double value, double lo, double hi, bool lo_open = true) {
  if (std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi) return {};
  std::ostringstream s;
  s << what << " is " << value << "; allowed: a number in " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
  return s.str();
}

// A finite number > 0.
inline std::string checkPositive(const std::string& what, double value) {
  if (std::isfinite(value) && value > 0.0) return {};
  std::ostringstream s;
  s << what << " is " << value << "; allowed: a number > 0";
  return s.str();
}

// A finite number >= lo.
inline std::string checkAtLeast(const std::string& what, double value, double lo) {
  if (std::isfinite(value) && value >= lo) return {};
  std::ostringstream s;
  s << what << " is " << value << "; allowed: a number >= " << lo;
  return s.str();
}

// The first non-empty message, or "".
inline std::string firstError(std::initializer_list<std::string> errors) {
  for (const std::string& e : errors)
    if (!e.empty()) return e;
  return {};
}

}  // namespace omni_description
