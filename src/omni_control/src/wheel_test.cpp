#include "omni_control/wheel_test.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "omni_description/validation.hpp"

using omni_description::checkRange;
using omni_description::firstError;

namespace omni_control {

std::string validate(const WheelTestLimits& l) {
  return firstError({checkRange("parameter 'wheel_test/max_speed'", l.max_speed, 0.0, 5.0),
                     checkRange("parameter 'wheel_test/max_angle'", l.max_angle, 0.0, 2.0 * M_PI),
                     checkRange("parameter 'wheel_test/max_timeout'", l.max_timeout, 0.0, 60.0),
                     checkRange("parameter 'wheel_test/settle'", l.settle, 0.0, 5.0, false),
                     checkRange("parameter 'wheel_test/release'", l.release, 0.0, 1.0),
                     checkRange("parameter 'wheel_test/moving_fraction'", l.moving_fraction, 0.0, 1.0)});
}

const char* toString(WheelTestResult::Outcome o) {
  switch (o) {
    case WheelTestResult::Outcome::Ok: return "ok";
    case WheelTestResult::Outcome::Runaway: return "runaway";
    case WheelTestResult::Outcome::NotMoving: return "not_moving";
    case WheelTestResult::Outcome::Slow: return "slow";
    case WheelTestResult::Outcome::Aborted: return "aborted";
  }
  return "?";
}

WheelTest::WheelTest(std::size_t wheels, WheelTestLimits limits) : wheels_(wheels), limits_(limits) {
  if (const std::string e = validate(limits_); !e.empty()) throw std::invalid_argument(e);
}

std::string WheelTest::start(const WheelTestRequest& r, double now, bool cmd_fresh, bool goal_active,
                             const std::vector<double>& positions) {
  std::ostringstream why;
  if (running())
    why << "a wheel test is running";
  else if (goal_active)
    why << "a goal is running";
  else if (cmd_fresh)
    why << "a cmd_vel is fresh: someone is driving";
  else if (r.wheel >= wheels_ || positions.size() != wheels_)
    why << "no wheel " << r.wheel << " (" << wheels_ << " wheels)";
  else if (!(std::isfinite(r.speed) && r.speed > 0.0 && r.speed <= limits_.max_speed))
    why << "speed " << r.speed << " rad/s; allowed: (0, " << limits_.max_speed << "]";
  // The limit is half a turn as a decimal: pi given to more digits than the YAML's is that too.
  else if (!(std::isfinite(r.angle) && r.angle != 0.0 && std::fabs(r.angle) <= limits_.max_angle + 1e-6))
    why << "angle " << r.angle << " rad; allowed: non-zero, |angle| <= " << limits_.max_angle;
  else if (!(std::isfinite(r.timeout) && r.timeout > 0.0 && r.timeout <= limits_.max_timeout))
    why << "timeout " << r.timeout << " s; allowed: (0, " << limits_.max_timeout << "]";
  if (why.tellp() > 0) return why.str();
  request_ = r;
  phase_ = Phase::Turning;
  started_ = now;
  start_position_ = positions[r.wheel];
  pending_ = WheelTestResult{};
  return "";
}

void WheelTest::finish(double now, WheelTestResult::Outcome o, const std::string& message) {
  pending_.outcome = o;
  pending_.message = message;
  pending_.duration = now - started_;
  result_ = pending_;
  phase_ = Phase::Idle;
  ++finished_;
}

bool WheelTest::driveEnabled(std::size_t i) const {
  if (!running()) return true;
  return phase_ != Phase::Releasing && i == request_.wheel;
}

void WheelTest::abort(double now, const std::string& why) {
  if (running()) finish(now, WheelTestResult::Outcome::Aborted, why);
}

std::vector<double> WheelTest::update(double now, const std::vector<double>& positions,
                                      const std::vector<double>& speeds, bool runaway) {
  std::vector<double> commands(wheels_, 0.0);
  if (!running()) return commands;
  if (positions.size() != wheels_ || speeds.size() != wheels_)
    throw std::invalid_argument("WheelTest: expected " + std::to_string(wheels_) + " wheels");
  const std::size_t w = request_.wheel;
  if (std::isfinite(positions[w])) pending_.turned = positions[w] - start_position_;
  if (std::isfinite(speeds[w])) pending_.peak_speed = std::max(pending_.peak_speed, std::fabs(speeds[w]));
  if (runaway) {
    finish(now, WheelTestResult::Outcome::Runaway, "the wheel ran against its command: drives cut");
    return commands;
  }
  const double want = std::fabs(request_.angle);
  const double along = request_.angle > 0.0 ? pending_.turned : -pending_.turned;
  if (phase_ == Phase::Turning) {
    if (along >= want || now - started_ >= request_.timeout) {
      phase_ = Phase::Settling;
      settle_from_ = now;
    } else {
      commands[w] = request_.angle > 0.0 ? request_.speed : -request_.speed;
      return commands;
    }
  }
  if (phase_ == Phase::Settling) {
    if (now - settle_from_ < limits_.settle) return commands;
    phase_ = Phase::Releasing;
    release_from_ = now;
  }
  if (now - release_from_ < limits_.release) return commands;
  std::ostringstream m;
  m << "turned " << pending_.turned << " rad of " << request_.angle << ", peak " << pending_.peak_speed << " rad/s";
  if (along < limits_.moving_fraction * want)
    finish(now, WheelTestResult::Outcome::NotMoving, m.str() + ": the wheel did not move");
  else if (along < (1.0 - limits_.moving_fraction) * want)
    finish(now, WheelTestResult::Outcome::Slow, m.str() + ": short of the angle within the timeout");
  else
    finish(now, WheelTestResult::Outcome::Ok, m.str());
  return commands;
}

}  // namespace omni_control
