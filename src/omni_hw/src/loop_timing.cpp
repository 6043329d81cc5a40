#include "omni_hw/loop_timing.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <ctime>
#include <stdexcept>
#include <string>

namespace omni_hw {
namespace {

std::int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void sleepUntilNs(std::int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(deadline_ns % 1000000000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

double monotonicNow() { return static_cast<double>(monotonicNs()) * 1e-9; }

MonotonicRate::MonotonicRate(double frequency_hz) {
  if (!(frequency_hz > 0.0) || !std::isfinite(frequency_hz))
    throw std::invalid_argument("loop frequency must be finite and > 0, got " +
                                std::to_string(frequency_hz));
  period_ = 1.0 / frequency_hz;
  period_ns_ = static_cast<std::int64_t>(std::llround(1e9 / frequency_hz));
  last_wake_ns_ = monotonicNs();
  next_ns_ = last_wake_ns_ + period_ns_;
}

double MonotonicRate::sleep() {
  const std::int64_t now = monotonicNs();
  if (now > next_ns_ + period_ns_) {
    // Missed a whole period: count it and restart the schedule.
    ++overruns_;
    next_ns_ = now;
  } else {
    sleepUntilNs(next_ns_);
  }
  const std::int64_t wake = monotonicNs();
  const double actual = static_cast<double>(wake - last_wake_ns_) * 1e-9;
  last_wake_ns_ = wake;
  next_ns_ += period_ns_;
  return actual;
}

LoopTimingStats::LoopTimingStats(double nominal_period, std::size_t window)
    : nominal_(nominal_period), periods_(std::max<std::size_t>(window, 1), 0.0),
      busy_(periods_.size(), 0.0) {
  if (!(nominal_period > 0.0)) throw std::invalid_argument("nominal period must be > 0");
}

void LoopTimingStats::addCycle(double period, double busy) {
  const std::size_t slot = count_ % periods_.size();
  periods_[slot] = period;
  busy_[slot] = busy;
  ++count_;
  // A cycle whose work outlasts its period, or that wakes a whole period late.
  if (busy > nominal_ || period > 2.0 * nominal_) ++overruns_;
}

std::vector<double> LoopTimingStats::window(const std::vector<double>& ring) const {
  return std::vector<double>(ring.begin(), ring.begin() + static_cast<long>(samples()));
}

double LoopTimingStats::quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  const std::size_t k = static_cast<std::size_t>(std::llround(q * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

double LoopTimingStats::periodQuantile(double q) const { return quantile(window(periods_), q); }

double LoopTimingStats::jitterQuantile(double q) const {
  std::vector<double> jitter = window(periods_);
  for (double& p : jitter) p = std::abs(p - nominal_);
  return quantile(std::move(jitter), q);
}

double LoopTimingStats::busyQuantile(double q) const { return quantile(window(busy_), q); }

void LoopTimingStats::reset() {
  count_ = 0;
  overruns_ = 0;
}

}  // namespace omni_hw
