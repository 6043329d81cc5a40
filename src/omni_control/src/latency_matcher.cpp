#include "omni_control/latency_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace omni_control {

LatencyMatcher::LatencyMatcher(double commanding_window, double answer_window)
    : commanding_window_(commanding_window), answer_window_(answer_window) {
  if (!(commanding_window > 0.0) || !(answer_window > 0.0) || !std::isfinite(commanding_window) ||
      !std::isfinite(answer_window))
    throw std::invalid_argument("latency matcher: the windows must be positive");
}

double LatencyMatcher::Frame::first() const {
  double t = 1e300;
  for (double v : {t_info, t_fix, t_fused})
    if (v >= 0.0) t = std::min(t, v);
  return t;
}

void LatencyMatcher::expire(double t) {
  while (!frames_.empty() && t - frames_.front().first() > answer_window_) {
    if (frames_.front().t_fused >= 0.0) ++unanswered_;
    frames_.pop_front();
  }
  while (!answers_.empty() && t - answers_.front().t > answer_window_) answers_.pop_front();
  while (!commands_.empty() && t - commands_.front() > answer_window_) commands_.pop_front();
}

LatencyMatcher::Frame* LatencyMatcher::record(std::int64_t stamp_ns, double t) {
  for (Frame& f : frames_)
    if (f.stamp == stamp_ns) return &f;
  if (!commanding(t) || (!frames_.empty() && stamp_ns < frames_.back().stamp)) return nullptr;
  frames_.push_back({stamp_ns});
  return &frames_.back();
}

void LatencyMatcher::frame(std::int64_t stamp_ns, double t) {
  expire(t);
  if (Frame* f = record(stamp_ns, t)) f->t_info = t;
  // Older frames with no camera_info of their own by now never get one here.
  while (!frames_.empty() && frames_.front().stamp < stamp_ns && frames_.front().t_info < 0.0) frames_.pop_front();
  complete();
}

void LatencyMatcher::fix(std::int64_t stamp_ns, double t) {
  expire(t);
  if (stamp_ns <= last_fix_stamp_) return;  // out of order: its frame was given up
  // A fused pose that came in before this fix answers it when stamped after the fix before it
  // (older ones answered fixes no frame here waited for).
  double answer = -1.0;
  while (!answers_.empty() && answers_.front().stamp <= stamp_ns) {
    if (answers_.front().stamp > last_fix_stamp_) answer = answers_.front().t;
    answers_.pop_front();
  }
  last_fix_stamp_ = stamp_ns;
  // Older frames with no fix by now got none: the tracker dropped them.
  while (!frames_.empty() && frames_.front().stamp < stamp_ns && frames_.front().t_fix < 0.0) frames_.pop_front();
  if (Frame* f = record(stamp_ns, t)) {
    f->t_fix = t;
    if (answer >= 0.0) f->t_fused = answer;
  }
  complete();
}

void LatencyMatcher::fused(std::int64_t stamp_ns, double t) {
  expire(t);
  // A fused pose on odometry has a stamp of its own; one on a fix repeats the last stamp.
  const bool on_fix = stamp_ns == last_fused_stamp_;
  last_fused_stamp_ = stamp_ns;
  if (!on_fix) return;
  for (auto it = frames_.begin(); it != frames_.end(); ++it)
    if (it->t_fix >= 0.0 && it->t_fused < 0.0 && it->stamp >= stamp_ns) {
      it->t_fused = t;
      // Older fixes with no fused pose were refused by the fusion: none answers them.
      frames_.erase(std::remove_if(frames_.begin(), it,
                                   [](const Frame& f) { return f.t_fix >= 0.0 && f.t_fused < 0.0; }),
                    it);
      complete();
      return;
    }
  answers_.push_back({stamp_ns, t});
}

void LatencyMatcher::command(double t) {
  expire(t);
  last_command_ = t;
  commands_.push_back(t);
  complete();
}

void LatencyMatcher::complete() {
  for (auto it = frames_.begin(); it != frames_.end();) {
    const Frame& f = *it;
    const auto cmd = std::upper_bound(commands_.begin(), commands_.end(), f.t_fused);
    if (f.t_info < 0.0 || f.t_fix < 0.0 || f.t_fused < 0.0 || cmd == commands_.end()) {
      ++it;
      continue;
    }
    const double t0 = f.first();
    samples_.push_back({f.stamp, *cmd - t0, f.t_fix - t0, f.t_fused - t0, *cmd - f.t_fused});
    it = frames_.erase(it);
  }
}

std::string LatencyMatcher::summary(std::vector<double> v) {
  if (v.empty()) return "no samples";
  std::sort(v.begin(), v.end());
  const auto pct = [&](double p) {
    const std::size_t i = static_cast<std::size_t>(std::max(0.0, std::ceil(p / 100.0 * v.size()) - 1.0));
    return 1e3 * v[std::min(v.size() - 1, i)];
  };
  const double median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  char text[128];
  std::snprintf(text, sizeof text, "median %.2f, p90 %.2f, p99 %.2f, max %.2f ms", 1e3 * median, pct(90), pct(99),
                1e3 * v.back());
  return text;
}

std::string LatencyMatcher::report() const {
  std::vector<double> total, a, b, c;
  for (const LatencySample& s : samples_) {
    total.push_back(s.total);
    a.push_back(s.frame_to_fix);
    b.push_back(s.frame_to_fused);
    c.push_back(s.fused_to_command);
  }
  return std::to_string(samples_.size()) + " frames: camera image -> cmd_vel " + summary(total) +
         "; image -> fix " + summary(a) + "; image -> fused pose " + summary(b) + "; fused pose -> cmd_vel " +
         summary(c) + "; " + std::to_string(unanswered_) + " fused poses with no command within " +
         std::to_string(static_cast<int>(std::lround(answer_window_ * 1e3))) + " ms";
}

}  // namespace omni_control
