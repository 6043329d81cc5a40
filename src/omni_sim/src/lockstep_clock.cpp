#include "omni_sim/lockstep_clock.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include <rosgraph_msgs/Clock.h>

#include "omni_description/ros_params.hpp"
#include "omni_description/validation.hpp"

using omni_description::formatNumber;
using omni_description::readParam;
using omni_description::readRange;
using omni_hw::monotonicNow;

namespace omni_sim {
namespace {

// Node names as the master gives them (caller ids), whether or not a client wrote the slash.
std::string globalName(const std::string& name) {
  return !name.empty() && name[0] == '/' ? name : "/" + name;
}

}  // namespace

LockstepClock::LockstepClock(ros::NodeHandle nh, const ros::NodeHandle& pnh, double loop_rate,
                             PublishState publish_state)
    : period_(1.0 / loop_rate), publish_state_(std::move(publish_state)) {
  // The simulator owns time: everything else runs with use_sim_time on its /clock.
  sim_speed_ = readRange(pnh, "sim_speed", 1.0, 0.0, 1000.0, false);
  sync_timeout_ = readRange(pnh, "sync_timeout", 2.0, 0.0, 600.0);
  expected_clients_ = readParam(pnh, "sync_clients", std::vector<std::string>{});
  for (auto& name : expected_clients_) name = globalName(name);
  // /clock goes to every node with use_sim_time: at every 2 ms cycle it was most of the
  // simulation's cost. Lockstep clients get it at the times they wait for; the others see
  // now() up to a clock period late.
  const double clock_rate = readRange(pnh, "clock_rate", 100.0, 0.0, loop_rate);
  clock_divider_ = std::max<std::int64_t>(1, std::llround(loop_rate / clock_rate));
  // Every lockstep client listens to /clock: when its process goes, so does its link, and
  // the loop stops waiting for it at once rather than after sync_timeout.
  ros::AdvertiseOptions clock_ops = ros::AdvertiseOptions::create<rosgraph_msgs::Clock>(
      "/clock", 10, ros::SubscriberStatusCallback(),
      [this](const ros::SingleSubscriberPublisher& link) { onClockUnsubscribed(link.getSubscriberName()); },
      ros::VoidConstPtr(), nullptr);
  clock_pub_ = nh.advertise(clock_ops);
  sync_sub_ = omni_description::subscribeInline(nh, "/sim/sync", 100, &LockstepClock::onSync, this, inline_queue_);
}

void LockstepClock::waitForExpectedClients(const std::atomic<bool>& running) {
  rosgraph_msgs::Clock clock;
  clock.clock = ros::Time(period_);
  std::unique_lock<std::mutex> lock(mutex_);
  const double give_up = monotonicNow() + std::max(sync_timeout_, 10.0);
  for (const std::string& name : expected_clients_) {
    while (running && ros::ok() && !barrier_.has(name) && monotonicNow() < give_up) {
      lock.unlock();
      clock_pub_.publish(clock);  // lets clients with use_sim_time start their clocks
      lock.lock();
      cv_.wait_for(lock, std::chrono::milliseconds(50));
    }
    if (!barrier_.has(name))
      ROS_WARN("sim: lockstep client '%s' never appeared; starting without it", name.c_str());
  }
}

void LockstepClock::run(const Cycle& cycle, const std::atomic<bool>& running, omni_hw::LoopTimingStats& timing) {
  // Simulated time starts at one period: ros::Time(0) means "no time yet" to ROS.
  std::int64_t cycle_index = 0;
  // Clients named in sync_clients are waited for before simulated time starts, so that
  // their runs start at the same simulated time at any speed.
  if (!expected_clients_.empty()) waitForExpectedClients(running);
  // sim_speed paces from here: the wait for the clients must not be made up at full speed.
  const double wall_start = monotonicNow();
  double wall_last = wall_start;
  double rtf_wall = wall_start, rtf_sim = 0.0;
  while (running && ros::ok()) {
    ++cycle_index;
    const double t = static_cast<double>(cycle_index) * period_;  // no accumulated rounding
    waitForClients(t, running);
    const double busy_start = monotonicNow();
    const ros::Time now(t);
    cycle(now, t, period_);
    // /clock goes out at clock_rate, and always just before a lockstep client would hold the
    // loop, with the simulation's state, so that every client sees the time it asked for.
    const bool hold_next = clientWouldHold(t + period_);
    if (hold_next) publish_state_(t);
    if (cycle_index % clock_divider_ == 0 || hold_next) {
      rosgraph_msgs::Clock clock;
      clock.clock = now;
      clock_pub_.publish(clock);
    }
    const double busy_end = monotonicNow();
    timing.addCycle(busy_start - wall_last, busy_end - busy_start);
    wall_last = busy_start;
    if (busy_end - rtf_wall >= 1.0) {
      std::lock_guard<std::mutex> lock(mutex_);
      real_time_factor_ = (t - rtf_sim) / (busy_end - rtf_wall);
      lockstep_wait_share_ = lockstep_wait_ / (busy_end - rtf_wall);
      lockstep_wait_ = 0.0;
      rtf_wall = busy_end;
      rtf_sim = t;
    }
    if (sim_speed_ > 0.0) {
      // Keep simulated time at sim_speed × wall time since the start.
      const double wait = wall_start + t / sim_speed_ - monotonicNow();
      if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    }
  }
}

void LockstepClock::commandFrom(const std::string& publisher) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    barrier_.input(publisher);
  }
  cv_.notify_all();
}

void LockstepClock::onSync(const omni_msgs::SimSync& msg) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    barrier_.sync(globalName(msg.client), msg.until.toSec(), msg.published,
                  msg.publisher.empty() ? "" : globalName(msg.publisher), monotonicNow());
  }
  cv_.notify_all();
}

void LockstepClock::onClockUnsubscribed(const std::string& caller_id) {
  std::vector<std::string> dropped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    dropped = barrier_.dropPublisher(globalName(caller_id));
  }
  for (const std::string& name : dropped)
    ROS_WARN("sim: lockstep client '%s' dropped: its process %s left /clock", name.c_str(), caller_id.c_str());
  if (!dropped.empty()) cv_.notify_all();
}

bool LockstepClock::clientWouldHold(double t) {
  std::lock_guard<std::mutex> lock(mutex_);
  return barrier_.wouldHold(t);
}

void LockstepClock::waitForClients(double t, const std::atomic<bool>& running) {
  std::unique_lock<std::mutex> lock(mutex_);
  const double wait_start = monotonicNow();
  while (running && ros::ok()) {
    const std::optional<std::string> blocking = barrier_.blocking(t);
    if (!blocking) {
      lockstep_wait_ += monotonicNow() - wait_start;
      return;
    }
    const LockstepBarrier::Client& client = *barrier_.find(*blocking);
    const auto received = static_cast<unsigned long>(barrier_.receivedFrom(client.publisher));
    if (monotonicNow() - client.heard > sync_timeout_) {
      ROS_WARN("sim: lockstep client '%s' silent for %.1f s of wall time at %.3f s (it allowed "
               "%.3f s; %lu of its %lu inputs arrived); dropped",
               blocking->c_str(), sync_timeout_, t, client.until, received,
               static_cast<unsigned long>(client.published));
      barrier_.drop(*blocking);
      continue;
    }
    if (monotonicNow() - wait_start > 1.0)
      ROS_WARN_THROTTLE(1.0, "sim: waiting at %.3f s for lockstep client '%s' (it allowed %.3f s; %lu of its %lu inputs arrived)",
                        t, blocking->c_str(), client.until, received, static_cast<unsigned long>(client.published));
    const double before = monotonicNow();
    cv_.wait_for(lock, std::chrono::milliseconds(20));
    barrier_.addWait(*blocking, monotonicNow() - before);  // by name: it may have been dropped meanwhile
  }
}

omni_hw::DiagnosticValues LockstepClock::diagnosticValues() const {
  std::lock_guard<std::mutex> lock(mutex_);
  omni_hw::DiagnosticValues values = {
      {"sim_speed (0 = as fast as possible)", formatNumber(sim_speed_)},
      {"real-time factor", formatNumber(real_time_factor_)},
      {"share of wall time waiting for lockstep clients", formatNumber(lockstep_wait_share_)}};
  for (const auto& [name, client] : barrier_.clients())
    values.emplace_back("wall time waited for " + name + " (s)", formatNumber(client.waited));
  return values;
}

}  // namespace omni_sim
