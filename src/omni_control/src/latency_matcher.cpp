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

void LatencyMatcher::expire(double t) {
  for (std::deque<Waiting>* q : {&frames_, &fixes_, &fused_})
    while (!q->empty() && t - q->front().t_frame > answer_window_) q->pop_front();
  while (!answers_.empty() && t - answers_.front().t > answer_window_) answers_.pop_front();
}

void LatencyMatcher::answered(Waiting w, double t) {
  w.t_fused = t;
  fused_.push_back(w);
}

void LatencyMatcher::frame(std::int64_t stamp_ns, double t) {
  expire(t);
  if (t - last_command_ > commanding_window_) return;  // the follower is not commanding
  frames_.push_back({stamp_ns, t});
}

void LatencyMatcher::fix(std::int64_t stamp_ns, double t) {
  expire(t);
  // A fused pose that came in before this fix answers it when stamped after the fix before it
  // (older ones answered fixes no frame here waited for).
  double answer = -1.0;
  while (!answers_.empty() && answers_.front().stamp <= stamp_ns) {
    if (answers_.front().stamp > last_fix_stamp_) answer = answers_.front().t;
    answers_.pop_front();
  }
  last_fix_stamp_ = stamp_ns;
  for (auto it = frames_.begin(); it != frames_.end(); ++it)
    if (it->stamp == stamp_ns) {
      Waiting w = *it;
      w.t_fix = t;
      frames_.erase(frames_.begin(), it + 1);  // older frames got no fix: dropped by the tracker
      if (answer >= 0.0)
        answered(w, answer);
      else
        fixes_.push_back(w);
      return;
    }
}

void LatencyMatcher::fused(std::int64_t stamp_ns, double t) {
  expire(t);
  // A fused pose on odometry has a stamp of its own; one on a fix repeats the last stamp.
  const bool on_fix = stamp_ns == last_fused_stamp_;
  last_fused_stamp_ = stamp_ns;
  if (!on_fix) return;
  for (auto it = fixes_.begin(); it != fixes_.end(); ++it)
    if (it->stamp >= stamp_ns) {
      const Waiting w = *it;
      fixes_.erase(fixes_.begin(), it + 1);  // older fixes were refused: no fused pose answers them
      answered(w, t);
      return;
    }
  answers_.push_back({stamp_ns, t});
}

void LatencyMatcher::command(double t) {
  expire(t);
  last_command_ = t;
  for (const Waiting& w : fused_)
    samples_.push_back({t - w.t_frame, w.t_fix - w.t_frame, w.t_fused - w.t_frame, t - w.t_fused});
  fused_.clear();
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
         summary(c);
}

}  // namespace omni_control
