// Pacing and timing statistics of the fixed-rate control loop (ROS-free).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace omni_hw {

// Monotonic clock reading in seconds (CLOCK_MONOTONIC): immune to wall-clock steps.
double monotonicNow();

// Paces a loop on absolute monotonic deadlines, so that sleep overshoot does not
// accumulate as it would with relative sleeps.
class MonotonicRate {
 public:
  explicit MonotonicRate(double frequency_hz);
  // Sleeps until the next deadline; returns the time since the previous wake-up (s).
  // After an overrun of more than one period the schedule restarts from now rather
  // than bursting to catch up.
  double sleep();
  double period() const { return period_; }
  std::uint64_t overruns() const { return overruns_; }

 private:
  double period_;
  std::int64_t period_ns_;
  std::int64_t next_ns_;
  std::int64_t last_wake_ns_;
  std::uint64_t overruns_ = 0;
};

// Statistics over a sliding window of loop cycles.
class LoopTimingStats {
 public:
  explicit LoopTimingStats(double nominal_period, std::size_t window = 5000);
  // period: time since the previous cycle; busy: time spent in read/update/write.
  void addCycle(double period, double busy);
  std::size_t samples() const { return count_ < periods_.size() ? count_ : periods_.size(); }
  std::uint64_t cycles() const { return count_; }
  std::uint64_t overruns() const { return overruns_; }
  double nominalPeriod() const { return nominal_; }
  // q in [0, 1] over the window; 0 when empty.
  double periodQuantile(double q) const;
  // |period - nominal| quantile.
  double jitterQuantile(double q) const;
  double busyQuantile(double q) const;
  void reset();

 private:
  static double quantile(std::vector<double> values, double q);
  std::vector<double> window(const std::vector<double>& ring) const;

  double nominal_;
  std::vector<double> periods_;
  std::vector<double> busy_;
  std::uint64_t count_ = 0;
  std::uint64_t overruns_ = 0;
};

}  // namespace omni_hw
