#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "omni_control/pose_fusion.hpp"

using namespace omni_control;

namespace {

constexpr double kOdomPeriod = 0.02;  // 50 Hz, as the control loop publishes
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void expectPose(const Pose2D& expected, const Pose2D& actual, double tol_m, double tol_rad) {
  EXPECT_NEAR(expected.x, actual.x, tol_m);
  EXPECT_NEAR(expected.y, actual.y, tol_m);
  EXPECT_NEAR(0.0, wrapAngle(expected.yaw - actual.yaw), tol_rad) << expected.yaw << " vs " << actual.yaw;
}

// A robot whose true pose in world is truth(t), with odometry that started at `odom_origin`
// in world (the true world -> odom), feeding the fusion at 50 Hz.
struct Scenario {
  std::function<Pose2D(double)> truth;
  Pose2D odom_origin;
  Pose2D odomAt(double t) const { return compose(inverse(odom_origin), truth(t)); }
  void feed(PoseFusion& f, double from, double to) const {
    for (double t = from; t <= to + 1e-9; t += kOdomPeriod) ASSERT_TRUE(f.addOdometry(t, odomAt(t)));
  }
};

// Constant body twist (v forward, w turning) from `start`: an arc, or a line for w = 0.
Pose2D arc(const Pose2D& start, double v, double w, double t) {
  if (std::abs(w) < 1e-12) return compose(start, {v * t, 0.0, 0.0});
  const double th = w * t, r = v / w;
  return compose(start, {r * std::sin(th), r * (1.0 - std::cos(th)), th});
}

}  // namespace

TEST(Pose2D, ComposeInverseAndWrap) {
  const Pose2D p{0.4, -1.3, 2.9};
  expectPose({0, 0, 0}, compose(inverse(p), p), 1e-12, 1e-12);
  expectPose({0, 0, 0}, compose(p, inverse(p)), 1e-12, 1e-12);
  // A point 1 m ahead of a robot at (1, 2) facing +y is at (1, 3).
  expectPose({1.0, 3.0, M_PI / 2}, compose({1.0, 2.0, M_PI / 2}, {1.0, 0.0, 0.0}), 1e-12, 1e-12);
  EXPECT_NEAR(wrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(wrapAngle(-M_PI), M_PI);  // half-open (−π, π]
  EXPECT_DOUBLE_EQ(wrapAngle(M_PI), M_PI);
}

TEST(PoseHistory, InterpolatesBetweenSamples) {
  PoseHistory h(2.0);
  ASSERT_TRUE(h.add(1.00, {0.0, 0.0, 0.0}));
  ASSERT_TRUE(h.add(1.02, {0.02, -0.01, 0.1}));
  expectPose({0.005, -0.0025, 0.025}, *h.at(1.005), 1e-12, 1e-12);
  expectPose({0.02, -0.01, 0.1}, *h.at(1.02), 1e-12, 1e-12);
  expectPose({0.0, 0.0, 0.0}, *h.at(1.00), 1e-12, 1e-12);
  EXPECT_FALSE(h.at(0.999));        // before the oldest sample
  EXPECT_FALSE(h.at(1.021));        // after the newest, no extrapolation allowed
  // Extrapolated along the last two samples, within the allowance only.
  expectPose({0.03, -0.015, 0.15}, *h.at(1.03, 0.05), 1e-12, 1e-12);
  EXPECT_FALSE(h.at(1.08, 0.05));
}

TEST(PoseHistory, YawTakesTheShortWayAcrossPi) {
  PoseHistory h(2.0);
  ASSERT_TRUE(h.add(0.0, {0.0, 0.0, M_PI - 0.1}));
  ASSERT_TRUE(h.add(0.02, {0.0, 0.0, -M_PI + 0.1}));  // 0.2 rad on, across ±π
  EXPECT_NEAR(std::abs(h.at(0.01)->yaw), M_PI, 1e-12);  // not 0, the long way round
  EXPECT_NEAR(h.at(0.005)->yaw, M_PI - 0.05, 1e-12);
  EXPECT_NEAR(h.at(0.015)->yaw, -M_PI + 0.05, 1e-12);
}

TEST(PoseHistory, RefusesBadSamplesAndStaysBounded) {
  PoseHistory h(2.0);
  EXPECT_FALSE(h.add(kNaN, {}));
  EXPECT_FALSE(h.add(0.0, {kNaN, 0.0, 0.0}));
  EXPECT_FALSE(h.add(0.0, {0.0, 0.0, std::numeric_limits<double>::infinity()}));
  ASSERT_TRUE(h.add(0.0, {}));
  EXPECT_FALSE(h.add(0.0, {}));    // not newer
  EXPECT_FALSE(h.add(-0.1, {}));   // older
  for (int i = 1; i <= 1000; ++i) ASSERT_TRUE(h.add(i * kOdomPeriod, {i * 0.001, 0.0, 0.0}));
  // 20 s fed, 2 s kept (+ one sample to bracket the span's start).
  EXPECT_LE(h.size(), 102u);
  EXPECT_LE(h.oldest(), 20.0 - 2.0);
  EXPECT_GT(h.oldest(), 20.0 - 2.0 - 2 * kOdomPeriod);
  EXPECT_TRUE(h.at(18.0));
}

TEST(PoseFusion, IdentityOrInitialBeforeTheFirstFix) {
  PoseFusion f{PoseFusionConfig{}};
  expectPose({0, 0, 0}, f.correction(), 0.0, 0.0);
  ASSERT_TRUE(f.addOdometry(0.02, {0.3, 0.1, 0.2}));
  expectPose({0.3, 0.1, 0.2}, f.fuse({0.3, 0.1, 0.2}), 1e-15, 1e-15);
  EXPECT_FALSE(f.hasFix());
  EXPECT_FALSE(f.fresh(0.02));
  EXPECT_TRUE(std::isinf(f.fixAge(0.02)));
  EXPECT_EQ(f.fixRate(0.02), 0.0);

  PoseFusionConfig c;
  c.initial = {0.0, 1.2, 0.5};
  PoseFusion g(c);
  expectPose(c.initial, g.correction(), 0.0, 0.0);
  // 0.1 m along odom's x, which is turned 0.5 rad in world.
  expectPose({0.1 * std::cos(0.5), 1.2 + 0.1 * std::sin(0.5), 0.5}, g.fuse({0.1, 0.0, 0.0}), 1e-12, 1e-12);
}

TEST(PoseFusion, LatencyCompensatedCorrectionOnALine) {
  // 0.3 m/s diagonally, heading 0.7 rad; fix 50 ms late, stamped between odometry samples.
  Scenario s;
  s.odom_origin = {0.0, 1.2, 0.3};
  s.truth = [](double t) { return arc({-0.2, 1.3, 0.7}, 0.3, 0.0, t); };
  PoseFusion f{PoseFusionConfig{}};
  s.feed(f, 0.0, 1.0);
  const double now = 1.0, stamp = now - 0.0537;
  ASSERT_EQ(f.addFix(stamp, s.truth(stamp), now), FixResult::Accepted);
  // On a line, interpolation is exact: the correction is the true world -> odom.
  expectPose(s.odom_origin, f.correction(), 1e-9, 1e-9);
  expectPose(s.truth(now), f.fuse(s.odomAt(now)), 1e-9, 1e-9);
  // Odometry at arrival instead would be off by v × latency.
  const Pose2D naive = compose(compose(s.truth(stamp), inverse(s.odomAt(now))), s.odomAt(now));
  EXPECT_NEAR(std::hypot(naive.x - s.truth(now).x, naive.y - s.truth(now).y), 0.3 * 0.0537, 1e-9);
  EXPECT_TRUE(f.fresh(now));
  EXPECT_NEAR(f.fixAge(now), 0.0537, 1e-12);
}

TEST(PoseFusion, LatencyCompensatedCorrectionOnAnArc) {
  // 0.3 m/s while turning at 0.8 rad/s, crossing yaw ±π; fixes at 30 Hz, 50 ms late.
  Scenario s;
  s.odom_origin = {0.4, 2.0, -2.5};
  s.truth = [](double t) { return arc({0.0, 1.5, 2.9}, 0.3, 0.8, t); };
  PoseFusion f{PoseFusionConfig{}};
  // Linear interpolation of a 0.375 m-radius arc over a 6 mm chord is off by the
  // sagitta c²/8r = 12 µm; yaw is linear in time and exact.
  const double tol = 2e-5;
  double next_fix = 0.1;
  for (int i = 0; i <= 150; ++i) {
    const double t = i * kOdomPeriod;
    ASSERT_TRUE(f.addOdometry(t, s.odomAt(t)));
    for (; next_fix + 0.05 <= t + 1e-9; next_fix += 1.0 / 30.0) {
      ASSERT_EQ(f.addFix(next_fix, s.truth(next_fix), t), FixResult::Accepted);
      expectPose(s.truth(t), f.fuse(s.odomAt(t)), tol, 1e-9);
      expectPose(s.odom_origin, f.correction(), tol, 1e-9);
    }
  }
  EXPECT_GT(f.accepted(), 80u);
  EXPECT_EQ(f.rejected(), 0u);
  EXPECT_NEAR(f.fixRate(3.0), 30.0, 1.0);
}

TEST(PoseFusion, RejectsBadFixesAndCountsThem) {
  Scenario s;
  s.odom_origin = {0.1, 1.0, 0.2};
  s.truth = [](double t) { return arc({0.0, 1.2, 0.0}, 0.2, 0.3, t); };
  PoseFusionConfig c;  // max_future 0.05, max_age 1.0
  PoseFusion f(c);
  EXPECT_EQ(f.addFix(0.5, s.truth(0.5), 0.55), FixResult::NoOdometry);  // nothing yet
  s.feed(f, 0.0, 3.0);
  const double now = 3.0;
  ASSERT_EQ(f.addFix(2.9, s.truth(2.9), now), FixResult::Accepted);
  const Pose2D good = f.correction();
  const Pose2D wrong{5.0, 5.0, 1.0};

  // The camera clock ahead: beyond max_future refused, with the delay measured.
  EXPECT_EQ(f.addFix(now + 0.051, wrong, now), FixResult::Future);
  EXPECT_NEAR(f.lastDelay(), -0.051, 1e-12);
  EXPECT_EQ(f.addFix(now + 1.0, wrong, now), FixResult::Future);
  // Too old: beyond max_age, or before the odometry history.
  EXPECT_EQ(f.addFix(now - 1.001, wrong, now), FixResult::TooOld);
  PoseFusionConfig long_age = c;
  long_age.max_age = 5.0;
  long_age.history_length = 5.0;
  PoseFusion g(long_age);
  s.feed(g, 2.0, 3.0);
  EXPECT_EQ(g.addFix(1.5, wrong, now), FixResult::TooOld);
  // Out of order: the same stamp again, or an older one.
  EXPECT_EQ(f.addFix(2.9, wrong, now), FixResult::OutOfOrder);
  EXPECT_EQ(f.addFix(2.85, wrong, now), FixResult::OutOfOrder);
  // Non-finite anywhere.
  EXPECT_EQ(f.addFix(2.95, {kNaN, 1.0, 0.0}, now), FixResult::NonFinite);
  EXPECT_EQ(f.addFix(2.95, {0.0, 1.0, std::numeric_limits<double>::infinity()}, now), FixResult::NonFinite);
  EXPECT_EQ(f.addFix(kNaN, {0.0, 1.0, 0.0}, now), FixResult::NonFinite);
  EXPECT_EQ(f.addFix(2.95, {0.0, 1.0, 0.0}, kNaN), FixResult::NonFinite);
  // Odometry that stopped: the stamp is beyond what may be extrapolated.
  EXPECT_EQ(f.addFix(3.06, wrong, 3.07), FixResult::NoOdometry);  // newest sample 3.00, allowance 0.05

  // None of them moved the correction.
  expectPose(good, f.correction(), 0.0, 0.0);
  EXPECT_EQ(f.accepted(), 1u);
  EXPECT_EQ(f.count(FixResult::Future), 2u);
  EXPECT_EQ(f.count(FixResult::TooOld), 1u);
  EXPECT_EQ(f.count(FixResult::OutOfOrder), 2u);
  EXPECT_EQ(f.count(FixResult::NonFinite), 4u);
  EXPECT_EQ(f.count(FixResult::NoOdometry), 2u);
  EXPECT_EQ(f.rejected(), 11u);

  // Within the tolerances it is taken: slightly ahead of now (extrapolated odometry).
  EXPECT_EQ(f.addFix(now + 0.02, s.truth(now + 0.02), now), FixResult::Accepted);
  // Linear extrapolation 20 ms past the last 20 ms chord of an arc with v·w = 0.06 m/s²
  // of centripetal acceleration: off by a·d·(d + h)/2 = 24 µm.
  expectPose(s.odom_origin, f.correction(), 4e-5, 1e-6);
}

TEST(PoseFusion, LatestBringsEachFixForwardToTheNewestOdometry) {
  // 0.3 m/s on a line; the odometry slips about 13 mm and 0.02 rad between two fixes (its
  // origin in world moves), and the second fix, 50 ms old, must correct the pose at the newest
  // odometry sample at once, with no odometry after it.
  Scenario s;
  s.odom_origin = {0.0, 1.2, 0.0};
  s.truth = [](double t) { return arc({0.0, 1.2, 0.4}, 0.3, 0.0, t); };
  PoseFusion f{PoseFusionConfig{}};
  EXPECT_FALSE(f.latest());  // no odometry
  s.feed(f, 0.0, 1.0);
  EXPECT_FALSE(f.latest());  // no fix: not fresh
  ASSERT_EQ(f.addFix(0.95, s.truth(0.95), 1.0), FixResult::Accepted);
  ASSERT_TRUE(f.latest());
  EXPECT_DOUBLE_EQ(f.latest()->stamp, 1.0);
  expectPose(s.truth(1.0), f.latest()->pose, 1e-9, 1e-9);

  s.odom_origin = {0.004, 1.188, -0.02};
  s.feed(f, 1.02, 1.08);
  const Pose2D before = f.latest()->pose;  // the old correction on slipped odometry
  EXPECT_GT(std::hypot(before.x - s.truth(1.08).x, before.y - s.truth(1.08).y), 0.01);
  ASSERT_EQ(f.addFix(1.03, s.truth(1.03), 1.08), FixResult::Accepted);
  ASSERT_TRUE(f.latest());
  EXPECT_DOUBLE_EQ(f.latest()->stamp, 1.08);
  expectPose(s.truth(1.08), f.latest()->pose, 1e-9, 1e-9);
}

TEST(PoseFusion, LatestAfterAFixNewerThanTheOdometry) {
  // No camera latency (the simulated camera): a fix between odometry samples is newer than
  // the newest one. The odometry is extrapolated to the fix's stamp for the correction, and
  // the pose goes out at the newest odometry sample, not at the fix's stamp.
  Scenario s;
  s.odom_origin = {0.1, 1.0, 0.2};
  s.truth = [](double t) { return arc({0.0, 1.2, 0.0}, 0.25, 0.0, t); };
  PoseFusion f{PoseFusionConfig{}};
  s.feed(f, 0.0, 0.12);
  const double stamp = 0.1 + 1.0 / 30.0;  // 13 ms past the newest odometry
  ASSERT_EQ(f.addFix(stamp, s.truth(stamp), stamp + 0.001), FixResult::Accepted);
  ASSERT_TRUE(f.latest());
  EXPECT_DOUBLE_EQ(f.latest()->stamp, 0.12);
  expectPose(s.truth(0.12), f.latest()->pose, 1e-9, 1e-9);
  // Fresh until camera_timeout past the fix, judged at the newest odometry.
  PoseFusionConfig c;
  c.camera_timeout = 0.075;
  PoseFusion g(c);
  s.feed(g, 0.0, 0.12);
  ASSERT_EQ(g.addFix(0.1, s.truth(0.1), 0.12), FixResult::Accepted);
  s.feed(g, 0.14, 0.16);
  EXPECT_TRUE(g.latest());
  s.feed(g, 0.18, 0.18);
  EXPECT_FALSE(g.latest());  // 80 ms after the fix
}

TEST(PoseFusion, OdometryDueByItsPeriod) {
  PoseFusion f{PoseFusionConfig{}};
  EXPECT_FALSE(f.odometryDue(1.0));  // no odometry
  ASSERT_TRUE(f.addOdometry(0.08, {}));
  EXPECT_TRUE(std::isnan(f.history().spacing()));
  EXPECT_FALSE(f.odometryDue(1.0));  // no period yet
  ASSERT_TRUE(f.addOdometry(0.10, {}));
  EXPECT_NEAR(f.history().spacing(), 0.02, 1e-12);
  EXPECT_FALSE(f.odometryDue(0.1 + 1.0 / 60.0));  // before the next sample: none due before it
  EXPECT_TRUE(f.odometryDue(0.12));               // the next sample's own time
  EXPECT_TRUE(f.odometryDue(0.13));
  EXPECT_FALSE(f.odometryDue(0.09));              // older than the newest (camera latency)
}

TEST(PoseFusion, StaleAfterCameraTimeout) {
  PoseFusionConfig c;
  c.camera_timeout = 0.2;
  PoseFusion f(c);
  for (int i = 0; i <= 100; ++i) ASSERT_TRUE(f.addOdometry(i * kOdomPeriod, {}));
  ASSERT_EQ(f.addFix(1.0, {0.0, 1.2, 0.0}, 1.05), FixResult::Accepted);
  EXPECT_TRUE(f.fresh(1.05));
  EXPECT_TRUE(f.fresh(1.2));
  EXPECT_FALSE(f.fresh(1.2001));
  EXPECT_NEAR(f.fixAge(1.5), 0.5, 1e-12);
  // The rate counts arrivals within the window and decays to zero without fixes.
  EXPECT_NEAR(f.fixRate(1.5), 1.0, 1e-12);
  EXPECT_EQ(f.fixRate(2.06), 0.0);
  // The correction is kept while stale: tf stays whole.
  expectPose({0.0, 1.2, 0.0}, f.correction(), 1e-12, 1e-12);
}

TEST(PoseFusion, APositionOnlyFixKeepsTheOdometryHeading) {
  PoseFusionConfig c;
  c.camera_timeout = 0.2;
  c.max_heading_age = 2.0;
  PoseFusion f(c);
  // Odometry turning at 0.1 rad/s on the spot, fed up to each fix's arrival.
  int fed = 0;
  auto feed = [&](double until) {
    for (; fed * kOdomPeriod <= until + 1e-9; ++fed)
      ASSERT_TRUE(f.addOdometry(fed * kOdomPeriod, {0.0, 0.0, 0.1 * fed * kOdomPeriod}));
  };
  // Before any full fix a position says nothing about the heading: refused.
  feed(0.52);
  EXPECT_EQ(f.addFix(0.5, {0.3, 1.2, 2.0}, 0.52, false), FixResult::NoHeading);
  EXPECT_FALSE(f.hasFix());
  // A full fix: world -> odom turned by 0.3 rad.
  feed(1.02);
  ASSERT_EQ(f.addFix(1.0, {0.3, 1.2, 0.1 + 0.3}, 1.02), FixResult::Accepted);
  // Position only, 1.5 s later, the robot moved 0.05 m: its position is taken, its yaw (2.0
  // here, not measured) is not; the heading stays the odometry's through the correction.
  feed(2.52);
  ASSERT_EQ(f.addFix(2.5, {0.35, 1.2, 2.0}, 2.52, false), FixResult::Accepted);
  const Pose2D at = f.fuse({0.0, 0.0, 0.25});
  EXPECT_NEAR(at.x, 0.35, 1e-12);
  EXPECT_NEAR(at.y, 1.2, 1e-12);
  EXPECT_NEAR(at.yaw, 0.25 + 0.3, 1e-12);
  // It keeps the fused pose fresh like any fix.
  EXPECT_TRUE(f.fresh(2.6));
  // More than max_heading_age after the last full fix: refused, and the pose goes stale.
  feed(3.12);
  EXPECT_EQ(f.addFix(3.1, {0.36, 1.2, 2.0}, 3.12, false), FixResult::NoHeading);
  EXPECT_EQ(f.count(FixResult::NoHeading), 2u);
  EXPECT_FALSE(f.fresh(2.71));
  // A full fix starts the allowance again.
  feed(3.22);
  ASSERT_EQ(f.addFix(3.2, {0.36, 1.2, 0.32 + 0.3}, 3.22, true), FixResult::Accepted);
  feed(4.92);
  EXPECT_EQ(f.addFix(4.9, {0.37, 1.2, 0.0}, 4.92, false), FixResult::Accepted);
  EXPECT_EQ(f.acceptedPositionOnly(), 2u);
  EXPECT_EQ(f.accepted(), 4u);
  // reset() forgets the full fix.
  f.reset();
  for (int i = 0; i <= 10; ++i) ASSERT_TRUE(f.addOdometry(i * kOdomPeriod, {}));
  EXPECT_EQ(f.addFix(0.1, {0.0, 1.2, 0.0}, 0.12, false), FixResult::NoHeading);
  c.max_heading_age = -1.0;
  EXPECT_NE(validate(c).find("max_heading_age"), std::string::npos);
}

TEST(PoseFusion, GainBlendsTheRobotPoseNotTheCorrection) {
  PoseFusionConfig c;
  c.correction_gain = 0.5;
  PoseFusion f(c);
  // Odometry holds the robot at (2, 0) in odom, heading 0.
  const Pose2D odom{2.0, 0.0, 0.0};
  for (int i = 0; i <= 100; ++i) ASSERT_TRUE(f.addOdometry(i * kOdomPeriod, odom));
  // The first fix is taken whole: there is nothing to blend with.
  ASSERT_EQ(f.addFix(1.0, {2.0, 0.0, 0.0}, 1.05), FixResult::Accepted);
  expectPose({2.0, 0.0, 0.0}, f.fuse(odom), 1e-12, 1e-12);
  // A heading-only innovation of 0.4 rad: the robot turns half of it in place; its
  // position does not swing (blending the correction's yaw would move it by 2 m × 0.2).
  ASSERT_EQ(f.addFix(1.1, {2.0, 0.0, 0.4}, 1.15), FixResult::Accepted);
  expectPose({2.0, 0.0, 0.2}, f.fuse(odom), 1e-12, 1e-12);
  // Position innovation: 10 mm, halved per fix: 5, 2.5, 1.25 mm left.
  double t = 1.2;
  for (double left : {0.005, 0.0025, 0.00125}) {
    ASSERT_EQ(f.addFix(t, {2.01, 0.0, 0.2}, t + 0.05), FixResult::Accepted);
    expectPose({2.01 - left, 0.0, 0.2}, f.fuse(odom), 1e-12, 1e-12);
    t += 0.1;
  }
  // Across ±π the heading blends the short way.
  PoseFusion g(c);
  for (int i = 0; i <= 100; ++i) ASSERT_TRUE(g.addOdometry(i * kOdomPeriod, odom));
  ASSERT_EQ(g.addFix(1.0, {2.0, 0.0, M_PI - 0.1}, 1.05), FixResult::Accepted);
  ASSERT_EQ(g.addFix(1.1, {2.0, 0.0, -M_PI + 0.1}, 1.15), FixResult::Accepted);
  EXPECT_NEAR(std::abs(g.fuse(odom).yaw), M_PI, 1e-12);
}

TEST(PoseFusion, ConfigValidationAndReset) {
  PoseFusionConfig c;
  EXPECT_EQ(validate(c), "");
  c.correction_gain = 0.0;
  EXPECT_NE(validate(c).find("correction_gain is 0; allowed: a number in (0, 1]"), std::string::npos)
      << validate(c);
  EXPECT_THROW(PoseFusion{c}, std::invalid_argument);
  c = PoseFusionConfig{};
  c.max_future = -0.1;
  EXPECT_NE(validate(c).find("max_future"), std::string::npos);
  c = PoseFusionConfig{};
  c.camera_timeout = 1.0;
  EXPECT_EQ(validate(c), "");
  c.camera_timeout = 2.0;  // wheels alone for 2 s: refused
  EXPECT_NE(validate(c).find("camera_timeout is 2; allowed: a number in (0, 1]"), std::string::npos) << validate(c);
  c = PoseFusionConfig{};
  c.max_age = 3.0;  // beyond the 2 s history
  EXPECT_NE(validate(c).find("history_length"), std::string::npos);
  c = PoseFusionConfig{};
  c.initial.yaw = kNaN;
  EXPECT_NE(validate(c).find("initial"), std::string::npos);

  c = PoseFusionConfig{};
  c.initial = {0.0, 1.2, 0.0};
  PoseFusion f(c);
  for (int i = 0; i <= 10; ++i) ASSERT_TRUE(f.addOdometry(i * kOdomPeriod, {}));
  ASSERT_EQ(f.addFix(0.1, {1.0, 1.0, 1.0}, 0.15), FixResult::Accepted);
  f.reset();  // a simulation started again
  EXPECT_FALSE(f.hasFix());
  EXPECT_TRUE(f.history().empty());
  expectPose(c.initial, f.correction(), 0.0, 0.0);
  EXPECT_TRUE(f.addOdometry(0.02, {}));
  EXPECT_EQ(f.accepted(), 1u);  // counters survive
}
