#include "omni_control/joy_driver.hpp"

#include <fcntl.h>
#include <linux/joystick.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

#include <sensor_msgs/Joy.h>

#include "omni_description/guarded_thread.hpp"
#include "omni_description/ros_params.hpp"

namespace omni_control {

using omni_description::ParameterError;
using omni_description::readParam;
using omni_description::readRange;

namespace {

using WallClock = std::chrono::steady_clock;
constexpr auto kRetryPeriod = std::chrono::milliseconds(500);
// The longest the thread blocks (wall time): it must notice stop(), and it lets the ROS-time
// schedule keep up with a simulated clock running up to ~5x faster than the wall.
constexpr double kMaxWait = 0.01;

std::string errnoText(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

}  // namespace

JoyDriver::JoyDriver(ros::NodeHandle nh, ros::NodeHandle pnh)
    : dev_(readParam<std::string>(pnh, "dev", "/dev/input/js0")),
      // joy caps the deadzone at 0.9; here a larger value is refused rather than changed.
      deadzone_(readRange(pnh, "deadzone", 0.05, 0.0, 0.9, false)),
      autorepeat_rate_(readRange(pnh, "autorepeat_rate", 0.0, 0.0, 1000.0, false)),
      coalesce_interval_(readRange(pnh, "coalesce_interval", 0.001, 0.0, 1.0, false)),
      diagnostics_(nh, pnh),
      state_(deadzone_),
      timing_(coalesce_interval_, 0.0) {
  if (dev_.empty())
    throw ParameterError("parameter '" + pnh.resolveName("dev") +
                         "' is empty; allowed: a joystick device or FIFO path, e.g. /dev/input/js0");
  if (const std::string e = validateJoyTiming(coalesce_interval_, autorepeat_rate_); !e.empty())
    throw ParameterError("parameter '" + pnh.resolveName("autorepeat_rate") + "': " + e);
  timing_ = JoyPublishTiming(coalesce_interval_, autorepeat_rate_);
  joy_pub_ = nh.advertise<sensor_msgs::Joy>("joy", 10);
  diagnostics_.setHardwareID(dev_);
  diagnostics_.add("joystick", this, &JoyDriver::diagnose);
  ROS_INFO("joy: %s -> %s, deadzone %.3f, autorepeat %.1f Hz, coalesce %.3f s", dev_.c_str(),
           joy_pub_.getTopic().c_str(), deadzone_, autorepeat_rate_, coalesce_interval_);
}

JoyDriver::~JoyDriver() { stop(); }

void JoyDriver::start() {
  if (running_.exchange(true)) return;
  // An exception here ends the process: /joy goes quiet and teleop's timeout stops the robot.
  thread_ = omni_description::guardedThread("joy_reader", [this] { run(); }, nullptr);
}

void JoyDriver::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void JoyDriver::run() {
  auto next_attempt = WallClock::now();
  diagnostics_.force_update();
  while (running_ && ros::ok()) {
    if (fd_ >= 0 && !connected_ && WallClock::now() >= next_attempt) {
      next_attempt = WallClock::now() + kRetryPeriod;
      // A FIFO waiting for its writer: if the path now names another file, open that one.
      if (!pathStillOurs()) closeDevice();
    }
    if (fd_ < 0) {
      if (WallClock::now() >= next_attempt) {
        next_attempt = WallClock::now() + kRetryPeriod;
        tryOpen();
      }
      if (fd_ < 0) {
        diagnostics_.update();
        std::this_thread::sleep_for(std::min<WallClock::duration>(
            std::max<WallClock::duration>(next_attempt - WallClock::now(), WallClock::duration::zero()),
            std::chrono::milliseconds(50)));
        continue;
      }
    }

    // Coalescing and autorepeat run on ROS time (the simulator's clock in simulation); the
    // wait is bounded, so a clock that runs faster than the wall is followed closely enough.
    double now = ros::Time::now().toSec();
    const double wait = connected_ ? std::clamp(timing_.nextDue() - now, 0.0, kMaxWait) : kMaxWait;
    timespec timeout{0, static_cast<long>(wait * 1e9)};
    pollfd poll_fd{fd_, POLLIN, 0};
    const int ready = ::ppoll(&poll_fd, 1, &timeout, nullptr);
    now = ros::Time::now().toSec();
    if (ready < 0 && errno != EINTR) {
      deviceLost(errnoText("poll"));
      next_attempt = WallClock::now() + kRetryPeriod;
      continue;
    }
    if (ready > 0 && !readAvailable(now)) {
      next_attempt = WallClock::now() + kRetryPeriod;
      continue;
    }
    if (connected_ && timing_.due(now)) publish(now);
    diagnostics_.update();
  }
  closeDevice();
}

void JoyDriver::tryOpen() {
  // Non-blocking: a FIFO opens without a writer, and reads never hold the thread.
  const int fd = ::open(dev_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    last_error_ = errnoText("open");
    ROS_WARN_THROTTLE(10.0, "joystick %s not open (%s); retrying every 0.5 s", dev_.c_str(),
                      last_error_.c_str());
    return;
  }
  struct stat st {};
  ::fstat(fd, &st);
  is_fifo_ = S_ISFIFO(st.st_mode);
  st_dev_ = st.st_dev;
  st_ino_ = st.st_ino;
  fd_ = fd;
  parser_.reset();
  state_ = JoyState(deadzone_);
  // A real device says how many axes and buttons it has (a FIFO cannot): the arrays then
  // have their full size from the first message. An initial event of value 0 sizes them.
  std::uint8_t count = 0;
  if (::ioctl(fd, JSIOCGAXES, &count) == 0 && count > 0)
    state_.apply({0, 0, JsEvent::kAxis | JsEvent::kInit, static_cast<std::uint8_t>(count - 1)});
  count = 0;
  if (::ioctl(fd, JSIOCGBUTTONS, &count) == 0 && count > 0)
    state_.apply({0, 0, JsEvent::kButton | JsEvent::kInit, static_cast<std::uint8_t>(count - 1)});
  if (is_fifo_)
    ROS_INFO("joystick %s is a FIFO: waiting for its writer", dev_.c_str());
  else
    markConnected(ros::Time::now().toSec());
}

bool JoyDriver::readAvailable(double now) {
  std::uint8_t buffer[64 * 8];
  while (true) {
    const ssize_t n = ::read(fd_, buffer, sizeof buffer);
    if (n > 0) {
      if (!connected_) markConnected(now);
      for (const JsEvent& event : parser_.feed(buffer, static_cast<std::size_t>(n))) {
        ++events_;
        const std::uint8_t type = event.type & static_cast<std::uint8_t>(~JsEvent::kInit);
        if (type != JsEvent::kAxis && type != JsEvent::kButton)
          ROS_WARN_THROTTLE(5.0, "joystick %s: unknown event type 0x%x (number %u, value %d) ignored",
                            dev_.c_str(), event.type, event.number, event.value);
        applyAsJoyNode(state_, event);
        if (timing_.onEvent(event, now)) publish(now);
      }
      continue;
    }
    if (n == 0) {
      // End of stream: the FIFO's writer closed it. A writer that came and went without
      // sending anything never connected, so that is no loss.
      if (connected_)
        deviceLost("end of stream (the writer closed it)");
      else
        closeDevice();
      return false;
    }
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return true;
    deviceLost(errnoText("read"));  // ENODEV when a USB pad is unplugged
    return false;
  }
}

void JoyDriver::markConnected(double now) {
  connected_ = true;
  ++connections_;
  timing_.reset(now);
  if (ever_connected_)
    ROS_INFO("joystick %s reconnected", dev_.c_str());
  else
    ROS_INFO("joystick %s connected", dev_.c_str());
  ever_connected_ = true;
  last_error_.clear();
  diagnostics_.force_update();
}

void JoyDriver::deviceLost(const std::string& why) {
  last_error_ = why;
  ROS_WARN_THROTTLE(5.0, "joystick lost: %s (%s); nothing is published until it returns, retrying every 0.5 s",
                    dev_.c_str(), why.c_str());
  closeDevice();
  diagnostics_.force_update();
}

void JoyDriver::closeDevice() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  connected_ = false;
  // As joy does: a reopened device starts from an empty state.
  parser_.reset();
  state_ = JoyState(deadzone_);
}

bool JoyDriver::pathStillOurs() const {
  struct stat st {};
  if (::stat(dev_.c_str(), &st) != 0) return false;
  return st.st_dev == st_dev_ && st.st_ino == st_ino_;
}

void JoyDriver::publish(double now) {
  sensor_msgs::Joy msg;
  msg.header.stamp = ros::Time::now();
  msg.header.frame_id = dev_;  // as the joy node does
  msg.axes = state_.axes();
  msg.buttons = state_.buttons();
  joy_pub_.publish(msg);
  timing_.published(now);
  ++publications_;
}

void JoyDriver::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  if (connected_)
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "joystick open: " + dev_);
  else if (ever_connected_)
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "joystick lost: " + dev_);
  else if (fd_ >= 0)
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "joystick not connected (FIFO without writer): " + dev_);
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "joystick not open: " + dev_);
  stat.add("device", dev_);
  stat.add("deadzone", deadzone_);
  stat.add("autorepeat_rate (Hz)", autorepeat_rate_);
  stat.add("coalesce_interval (s)", coalesce_interval_);
  stat.add("axes", state_.axes().size());
  stat.add("buttons", state_.buttons().size());
  stat.add("events", events_);
  stat.add("publications", publications_);
  stat.add("connections", connections_);
  stat.add("last error", last_error_.empty() ? "none" : last_error_);
}

}  // namespace omni_control
