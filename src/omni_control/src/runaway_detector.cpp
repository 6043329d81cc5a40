#include "omni_control/runaway_detector.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "omni_description/validation.hpp"

using omni_description::checkRange;
using omni_description::firstError;

namespace omni_control {

std::string validate(const RunawayParams& p) {
  if (p.cycles < 1 || p.cycles > 100)
    return "parameter 'runaway/cycles' is " + std::to_string(p.cycles) + "; allowed: 1..100";
  return firstError({checkRange("parameter 'runaway/min_command'", p.min_command, 0.0, 10.0, false),
                     checkRange("parameter 'runaway/against_speed'", p.against_speed, 0.0, 10.0),
                     checkRange("parameter 'runaway/over_speed'", p.over_speed, 0.0, 100.0)});
}

RunawayDetector::RunawayDetector(std::size_t wheels, RunawayParams params) : params_(params) {
  if (const std::string e = validate(params_); !e.empty()) throw std::invalid_argument(e);
  if (wheels == 0) throw std::invalid_argument("RunawayDetector needs at least one wheel");
  last_badness_.assign(wheels, -std::numeric_limits<double>::infinity());
  worse_for_.assign(wheels, 0);
  last_speed_.assign(wheels, 0.0);
}

void RunawayDetector::rearm() {
  tripped_ = false;
  std::fill(last_badness_.begin(), last_badness_.end(), -std::numeric_limits<double>::infinity());
  std::fill(worse_for_.begin(), worse_for_.end(), 0);
  std::fill(last_speed_.begin(), last_speed_.end(), 0.0);
}

bool RunawayDetector::update(const std::vector<double>& commands, const std::vector<double>& speeds) {
  if (commands.size() != last_badness_.size() || speeds.size() != last_badness_.size())
    throw std::invalid_argument("RunawayDetector: expected " + std::to_string(last_badness_.size()) + " wheels");
  if (tripped_) return false;
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    const double c = std::isfinite(commands[i]) ? commands[i] : 0.0;
    const double v = speeds[i];
    bool found = !std::isfinite(v);
    if (!found) {
      // How far the wheel is past what it may do, in rad/s: against a command, or beyond it
      // in its own direction (beyond zero for a held wheel).
      const bool commanded = std::fabs(c) >= params_.min_command;
      const double along = commanded ? v * (c > 0.0 ? 1.0 : -1.0) : 0.0;
      const double badness = commanded && along < 0.0 ? -along - params_.against_speed
                                                       : std::fabs(v) - (commanded ? std::fabs(c) : 0.0) - params_.over_speed;
      // Worse by the wheel's own doing, not by its command changing (a command falling faster
      // than the wheel can follow is a lag): further against the command, or faster.
      const double change = v - last_speed_[i];
      const bool moving_away = commanded && along < 0.0 ? change * (c > 0.0 ? 1.0 : -1.0) < 0.0 : change * v > 0.0;
      const bool worse = badness > 0.0 && badness > last_badness_[i] && moving_away;
      worse_for_[i] = worse ? worse_for_[i] + 1 : 0;
      last_badness_[i] = badness;
      last_speed_[i] = v;
      found = worse_for_[i] >= params_.cycles;
    }
    if (found) {
      tripped_ = true;
      wheel_ = i;
      command_ = c;
      speed_ = v;
      return true;
    }
  }
  return false;
}

}  // namespace omni_control
