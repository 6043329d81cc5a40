// omni_control/PoseFusion: the camera fixes (/omni_vision/pose, in world, stamped at
// capture) and wheel odometry (/odom) in; tf world -> odom and the fused pose
// (/omni_control/pose) out, both at every odometry message and stamped with it. The fused
// pose also goes out at each accepted fix, at the newest odometry's stamp, so that the
// follower steers on a fix as soon as it is in (tf does not: its stamp would repeat).
// A thin shell: parameters, message conversion and diagnostics around PoseFusion.
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>

#include <boost/make_shared.hpp>
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include "omni_control/pose_fusion.hpp"
#include "omni_description/inline_callback_queue.hpp"
#include "omni_description/msg_conversions.hpp"
#include "omni_description/ros_params.hpp"

namespace omni_control {

using omni_description::quaternionOf;
using omni_description::yawOf;

namespace {

// tf2 frame ids carry no leading slash; accept one from older publishers.
std::string bare(const std::string& frame) { return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame; }

}  // namespace

class PoseFusionNodelet : public nodelet::Nodelet {
 public:
  // The inputs run on roscpp's network thread, not the nodelet's queue: stop them first.
  ~PoseFusionNodelet() override {
    odom_sub_.shutdown();
    fix_sub_.shutdown();
    position_sub_.shutdown();
    diag_timer_.stop();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      readParameters(pnh);
    } catch (const std::exception& e) {
      NODELET_FATAL("pose fusion not started: %s", e.what());
      throw;
    }
    tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();
    pose_pub_ = nh.advertise<nav_msgs::Odometry>("omni_control/pose", 10);
    diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    diagnostics_->setHardwareID("pose_fusion");
    diagnostics_->add("pose_fusion", this, &PoseFusionNodelet::diagnose);
    // Odometry and fixes are handled as they arrive, on roscpp's network thread: the fused
    // pose is on the simulator's lockstep path at every control step. They and the timer
    // below hold mutex_. They can run before onInit returns, so everything they use
    // (diagnostics_) exists before they are subscribed: an odometry message in between
    // crashed the standalone node.
    odom_sub_ = omni_description::subscribeInline(nh, "odom", 50, &PoseFusionNodelet::onOdometry, this, inline_queue_);
    fix_sub_ = omni_description::subscribeInline(nh, "omni_vision/pose", 10, &PoseFusionNodelet::onFix, this, inline_queue_);
    // The tracker's position-only fixes, while the heading ball is hidden.
    position_sub_ = omni_description::subscribeInline(nh, "omni_vision/position", 10,
                                                      &PoseFusionNodelet::onPositionFix, this, inline_queue_);
    // Freshness is judged at odometry stamps; this timer stands in while odometry is silent,
    // so that a dead base still shows as a stale fusion.
    diag_timer_ = nh.createTimer(ros::Duration(0.5), [this](const ros::TimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex_);
      const ros::Time now = ros::Time::now();
      const PoseHistory& h = fusion_->history();
      if (h.empty() || now.toSec() - h.newest() > 0.1)
        tick(now);
      else
        diagnostics_->update();
    });

    std::lock_guard<std::mutex> lock(mutex_);
    const Pose2D& c = fusion_->correction();
    NODELET_INFO("pose fusion: %s -> %s from '%s' fixes and '%s'; %s -> %s starts at (%.3f, %.3f, %.3f); "
                 "camera_timeout %.3f s, max_future %.3f s, max_age %.3f s, gain %.2f",
                 world_frame_.c_str(), base_frame_.c_str(), fix_sub_.getTopic().c_str(), odom_sub_.getTopic().c_str(),
                 world_frame_.c_str(), odom_frame_.c_str(), c.x, c.y, c.yaw, config_.camera_timeout,
                 config_.max_future, config_.max_age, config_.correction_gain);
  }

  void readParameters(const ros::NodeHandle& pnh) {
    using omni_description::readParam;
    using omni_description::readRange;
    auto frame = [&](const std::string& name, const std::string& fallback) {
      const std::string f = bare(readParam<std::string>(pnh, name, fallback));
      if (f.empty()) throw omni_description::ParameterError("parameter '" + pnh.resolveName(name) + "' is ''; allowed: a frame name");
      return f;
    };
    world_frame_ = frame("world_frame", "world");
    odom_frame_ = frame("odom_frame", "odom");
    base_frame_ = frame("base_frame", "base_link");
    if (world_frame_ == odom_frame_ || odom_frame_ == base_frame_ || world_frame_ == base_frame_)
      throw omni_description::ParameterError("parameters '" + pnh.resolveName("world_frame") + "', 'odom_frame', 'base_frame' are '" +
                                    world_frame_ + "', '" + odom_frame_ + "', '" + base_frame_ +
                                    "'; allowed: three different frames");
    const PoseFusionConfig d;
    config_.max_future = readRange(pnh, "max_future", d.max_future, 0.0, 10.0, false);
    config_.max_age = readRange(pnh, "max_age", d.max_age, 0.0, 60.0);
    config_.camera_timeout = readRange(pnh, "camera_timeout", d.camera_timeout, 0.0, kMaxCameraTimeout);
    config_.correction_gain = readRange(pnh, "correction_gain", d.correction_gain, 0.0, 1.0);
    // The history must reach back as far as a fix may: at least max_age.
    config_.history_length = readRange(pnh, "history_length", std::max(d.history_length, config_.max_age),
                                       config_.max_age, 600.0, false);
    config_.max_extrapolation = readRange(pnh, "max_extrapolation", d.max_extrapolation, 0.0, 1.0, false);
    config_.max_heading_age = readRange(pnh, "max_heading_age", d.max_heading_age, 0.0, 10.0);
    config_.initial.x = readRange(pnh, "initial_x", 0.0, -1000.0, 1000.0, false);
    config_.initial.y = readRange(pnh, "initial_y", 0.0, -1000.0, 1000.0, false);
    config_.initial.yaw = readRange(pnh, "initial_yaw", 0.0, -2.0 * M_PI, 2.0 * M_PI, false);
    fusion_ = std::make_unique<PoseFusion>(config_);  // validated above; throws otherwise
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time stamp = msg->header.stamp;
    if (bare(msg->header.frame_id) != odom_frame_ || bare(msg->child_frame_id) != base_frame_) {
      NODELET_WARN_THROTTLE(2.0, "odometry refused: frames '%s' -> '%s'; expected '%s' -> '%s'",
                            msg->header.frame_id.c_str(), msg->child_frame_id.c_str(), odom_frame_.c_str(),
                            base_frame_.c_str());
      return;
    }
    const auto& p = msg->pose.pose;
    const Pose2D odom{p.position.x, p.position.y, yawOf(p.orientation)};
    const PoseHistory& history = fusion_->history();
    if (!history.empty() && stamp.toSec() < history.newest()) {
      // Time went back: a simulation started again, or the clock was set. Start over.
      NODELET_WARN("odometry stamp %.3f s is before the previous one (%.3f s): time went back; pose fusion "
                   "starts again from the initial correction", stamp.toSec(), history.newest());
      fusion_->reset();
      pending_fix_.reset();
      pending_heading_seen_ = true;
      was_fresh_ = false;
      force_diagnostics_ = true;
    }
    if (!fusion_->addOdometry(stamp.toSec(), odom)) {
      if (history.empty() || stamp.toSec() != history.newest())  // a repeat is harmless
        NODELET_WARN_THROTTLE(2.0, "odometry refused: stamp %.3f s, pose (%g, %g, %g) not finite", stamp.toSec(),
                              odom.x, odom.y, odom.yaw);
      return;
    }

    // world -> odom at the odometry's stamp: the tree is whole at every odom -> base_link.
    const Pose2D& c = fusion_->correction();
    geometry_msgs::TransformStamped tf;
    tf.header.stamp = stamp;
    tf.header.frame_id = world_frame_;
    tf.child_frame_id = odom_frame_;
    tf.transform.translation.x = c.x;
    tf.transform.translation.y = c.y;
    tf.transform.rotation = quaternionOf(c.yaw);
    tf_broadcaster_->sendTransform(tf);

    odom_twist_ = msg->twist;
    publishPose();
    // A fix that came before this odometry (which is at or before its stamp) goes in now,
    // after this odometry's pose: the same order as had the odometry come first.
    takePendingFix();
    tick(stamp);
  }

  // The fused pose at the newest odometry, only while the camera is fresh: silence means
  // "camera lost" (lock held).
  void publishPose() {
    const std::optional<StampedPose> w = fusion_->latest();
    if (!w) return;
    // A shared pointer: the follower in the same manager gets it without a copy, inside
    // publish() (its callback is inline).
    auto out = boost::make_shared<nav_msgs::Odometry>();
    out->header.stamp = ros::Time(w->stamp);
    out->header.frame_id = world_frame_;
    out->child_frame_id = base_frame_;
    out->pose.pose.position.x = w->pose.x;
    out->pose.pose.position.y = w->pose.y;
    out->pose.pose.orientation = quaternionOf(w->pose.yaw);
    // The fix's own uncertainty: odometry adds well under a millimetre over a camera_timeout
    // (and a gain below 1 averages noise down, so this errs on the safe side).
    out->pose.covariance = fix_covariance_;
    out->twist = odom_twist_;  // body frame, as the newest odometry gives it
    pose_pub_.publish(out);
  }

  // The newest time known to have passed on this PC: ROS time, or the newest odometry stamp
  // (this PC's control loop stamps it) if that is later. A process short of CPU in a
  // simulation at many times real time takes /clock late, and a fix then looked "from the
  // future" by the lag.
  ros::Time knownNow() const {
    const ros::Time now = ros::Time::now();
    const PoseHistory& h = fusion_->history();
    return h.empty() || h.newest() <= now.toSec() ? now : ros::Time(h.newest());
  }

  void onFix(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) { onAnyFix(msg, true); }
  void onPositionFix(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) { onAnyFix(msg, false); }

  void onAnyFix(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg, bool heading_seen) {
    std::lock_guard<std::mutex> lock(mutex_);
    // Odometry due at or before the fix's stamp is waited for (the next odometry message),
    // so that the fix is taken in on the same odometry whichever message came first: in
    // simulation a frame at an odometry instant races that odometry here.
    if (!pending_fix_ && bare(msg->header.frame_id) == world_frame_ && fusion_->odometryDue(msg->header.stamp.toSec())) {
      pending_fix_ = msg;
      pending_heading_seen_ = heading_seen;
      return;
    }
    takePendingFix();  // no odometry came: the older fix first
    takeFix(msg, heading_seen);
  }

  // The fix waiting for its odometry, if any (lock held).
  void takePendingFix() {
    if (!pending_fix_) return;
    const auto fix = std::move(pending_fix_);
    pending_fix_.reset();
    takeFix(fix, pending_heading_seen_);
  }

  void takeFix(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg, bool heading_seen) {
    const ros::Time now = knownNow();
    if (bare(msg->header.frame_id) != world_frame_) {
      ++wrong_frame_;
      if (warnDue("wrong frame", now))
        NODELET_WARN("camera fix refused: frame '%s'; expected '%s'", msg->header.frame_id.c_str(),
                     world_frame_.c_str());
      noteRejection("wrong frame", "camera fix refused: frame '" + msg->header.frame_id + "', expected '" +
                                       world_frame_ + "'");
      pushIfForced();
      return;
    }
    const auto& p = msg->pose.pose;
    const double stamp = msg->header.stamp.toSec();
    const FixResult result =
        fusion_->addFix(stamp, {p.position.x, p.position.y, yawOf(p.orientation)}, now.toSec(), heading_seen);
    if (result == FixResult::Accepted) {
      // A position-only fix keeps the last full fix's heading variance: the odometry carries it.
      const double yaw_variance = fix_covariance_[35];
      fix_covariance_ = msg->pose.covariance;
      if (!heading_seen) fix_covariance_[35] = yaw_variance;
      if (fusion_->accepted() == 1) {
        const Pose2D& c = fusion_->correction();
        NODELET_INFO("first camera fix at %.3f s (%.3f s old): %s -> %s = (%.4f, %.4f, %.4f)", stamp,
                     now.toSec() - stamp, world_frame_.c_str(), odom_frame_.c_str(), c.x, c.y, c.yaw);
      }
      last_outcome_ = toString(result);
      // Now, not at the next odometry: that wait was most of the camera-to-command latency.
      publishPose();
      return;
    }
    std::ostringstream why;
    why.precision(3);
    why << std::fixed << "camera fix at " << stamp << " s refused: " << toString(result);
    const double delay = fusion_->lastDelay();
    switch (result) {
      case FixResult::Future:
        why << ", " << -delay << " s ahead of ROS time (allowed: max_future " << config_.max_future
            << " s); is the camera computer's clock ahead? Synchronise the clocks (chrony/NTP)";
        break;
      case FixResult::TooOld:
        why << ", " << delay << " s behind ROS time (allowed: max_age " << config_.max_age
            << " s, and not before the odometry history, which starts at " << fusion_->history().oldest()
            << " s); a clock behind, or a huge latency?";
        break;
      case FixResult::OutOfOrder:
        why << " (the last accepted one is at " << fusion_->lastFixStamp() << " s)";
        break;
      case FixResult::NoOdometry:
        why << " (odometry ends at " << fusion_->history().newest() << " s; allowed: max_extrapolation "
            << config_.max_extrapolation << " s past it)";
        break;
      case FixResult::NoHeading:
        why << " (the heading ball has been hidden for more than " << config_.max_heading_age << " s)";
        break;
      default:
        break;
    }
    if (warnDue(toString(result), now)) NODELET_WARN("%s", why.str().c_str());
    noteRejection(toString(result), why.str());
    pushIfForced();
  }

  void pushIfForced() {
    if (!force_diagnostics_) return;
    force_diagnostics_ = false;
    diagnostics_->force_update();
  }

  // Throttled per reason, on ROS time: one reason does not hide another.
  bool warnDue(const std::string& reason, const ros::Time& now) {
    ros::Time& last = last_warned_[reason];
    if (!last.isZero() && now >= last && (now - last).toSec() < 1.0) return false;
    last = now;
    return true;
  }

  void noteRejection(const std::string& reason, const std::string& why) {
    // A fault is pushed at once, but only when it starts: not 30 times a second.
    if (reason != last_outcome_) force_diagnostics_ = true;
    last_outcome_ = reason;
    last_rejection_ = why;
    ++rejected_since_report_;
  }

  // Freshness transitions at time `now`; diagnostics pushed at once on a fault, else at
  // the updater's period.
  void tick(const ros::Time& now) {
    const bool fresh = fusion_->fresh(now.toSec());
    if (was_fresh_ && !fresh) {
      // Throttled: a camera at the edge of camera_timeout flips at its frame rate.
      NODELET_WARN_THROTTLE(1.0, "camera fix stale: the last is %.3f s old (camera_timeout %.3f s); %s stays silent",
                   fusion_->fixAge(now.toSec()), config_.camera_timeout, pose_pub_.getTopic().c_str());
      force_diagnostics_ = true;
    } else if (!was_fresh_ && fresh && fusion_->accepted() > 1) {
      NODELET_INFO_THROTTLE(1.0, "camera fixes fresh again");
    }
    was_fresh_ = fresh;
    if (force_diagnostics_)
      pushIfForced();
    else
      diagnostics_->update();
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const double now = knownNow().toSec();
    using diagnostic_msgs::DiagnosticStatus;
    if (!fusion_->hasFix())
      stat.summary(DiagnosticStatus::WARN, std::string("no camera fix yet: ") + world_frame_ + " -> " + odom_frame_ +
                                               " is the initial value, " + pose_pub_.getTopic() + " silent");
    else if (!fusion_->fresh(now))
      stat.summary(DiagnosticStatus::WARN, "camera fix stale: " + pose_pub_.getTopic() + " silent");
    else if (rejected_since_report_ > 0)
      stat.summary(DiagnosticStatus::WARN, "camera fixes refused");
    else
      stat.summary(DiagnosticStatus::OK, "fused on fresh camera fixes");
    if (rejected_since_report_ > 0) stat.mergeSummaryf(DiagnosticStatus::WARN, "%lu refused, last: %s",
                                                       static_cast<unsigned long>(rejected_since_report_),
                                                       last_rejection_.c_str());
    rejected_since_report_ = 0;
    stat.add("fix age (s)", fusion_->hasFix() ? fusion_->fixAge(now) : -1.0);
    stat.add("fix rate (Hz)", fusion_->fixRate(now));
    stat.add("camera_timeout (s)", config_.camera_timeout);
    stat.add("arrival - stamp of the last fix (s)", fusion_->lastDelay());
    stat.add("fixes accepted", fusion_->accepted());
    stat.add("position-only fixes accepted (heading ball hidden)", fusion_->acceptedPositionOnly());
    for (FixResult r : {FixResult::NonFinite, FixResult::Future, FixResult::TooOld, FixResult::OutOfOrder,
                        FixResult::NoOdometry, FixResult::NoHeading})
      stat.add(std::string("refused: ") + toString(r), fusion_->count(r));
    stat.add("refused: wrong frame", wrong_frame_);
    stat.add("last refusal", last_rejection_);
    const Pose2D& c = fusion_->correction();
    stat.add("correction x (m)", c.x);
    stat.add("correction y (m)", c.y);
    stat.add("correction yaw (rad)", c.yaw);
  }

  omni_description::InlineCallbackQueue inline_queue_;  // outlives the subscribers
  std::mutex mutex_;  // the inputs (network thread) against the timer (the nodelet's queue)
  std::string world_frame_, odom_frame_, base_frame_;
  PoseFusionConfig config_;
  std::unique_ptr<PoseFusion> fusion_;
  boost::array<double, 36> fix_covariance_{};
  geometry_msgs::TwistWithCovariance odom_twist_;  // of the newest odometry
  geometry_msgs::PoseWithCovarianceStamped::ConstPtr pending_fix_;  // waits for the odometry due before it
  bool pending_heading_seen_ = true;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_broadcaster_;
  ros::Publisher pose_pub_;
  ros::Subscriber odom_sub_, fix_sub_, position_sub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::Timer diag_timer_;
  bool was_fresh_ = false;
  bool force_diagnostics_ = false;
  std::string last_outcome_ = "accepted";  // of the last fix: accepted or why not
  std::uint64_t wrong_frame_ = 0, rejected_since_report_ = 0;
  std::string last_rejection_;
  std::map<std::string, ros::Time> last_warned_;
};

}  // namespace omni_control

PLUGINLIB_EXPORT_CLASS(omni_control::PoseFusionNodelet, nodelet::Nodelet)
