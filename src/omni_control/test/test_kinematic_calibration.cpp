// The kinematic calibration's least squares on synthetic motion: exact data recovered
// exactly, camera noise within its confidence intervals, motion that cannot determine every
// parameter refused; the calibrated geometry's checks; the odometry drift measure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "omni_control/kinematic_calibration.hpp"
#include "omni_control/wheel_calibration.hpp"
#include "test_helpers.hpp"

using namespace omni_control;
using omni_control::test::kL;
using omni_control::test::kRadius;
using omni_control::test::paperWheels;

namespace {

// The robot as it really is: radii 4 % off either way, l 3 % long.
const std::vector<double> kTrueRadius{1.04 * kRadius, 0.96 * kRadius, 1.02 * kRadius, 0.97 * kRadius};
const double kTrueL = 1.03 * kL;

constexpr double kRamp = 0.25;  // s

// A stretch of motion from rest to rest at `start`: the body twist (vx, vy, wz) ramped up and
// down for `seconds` (it travels (seconds - kRamp) times the twist), seen by a camera at 30 Hz with Gaussian noise of
// `noise_m` and `noise_rad`; joint positions from the true geometry, rolling without slip.
struct Motion {
  Pose2D pose{0.0, 2.0, 0.0};
  Eigen::VectorXd joints = Eigen::VectorXd::Zero(4);
  std::mt19937 rng{7};
  double noise_m = 0.0, noise_rad = 0.0;

  // `rest_fixes` more fixes at rest before and after the motion.
  std::vector<CalibrationSample> stretch(double vx, double vy, double wz, double seconds, int rest_fixes = 0) {
    const OmniKinematics truth(calibrated(paperWheels(), {kTrueRadius, kTrueL}));
    std::vector<CalibrationSample> out{sample()};
    for (int k = 0; k < rest_fixes; ++k) out.push_back(sample());
    const double dt = 1.0 / 30.0, sub = dt / 20.0;
    for (double t = 0.0; t < seconds - 1e-9; t += dt) {
      for (int k = 0; k < 20; ++k) {
        // Up and down in 0.25 s, as the base controller ramps: rest to rest, and the first
        // fix after the start has moved past kRestTolerance.
        const double u = t + (k + 0.5) * sub;
        const double profile = std::clamp(std::min(u, seconds - u) / kRamp, 0.0, 1.0);
        const Twist2D body{profile * vx, profile * vy, profile * wz};
        joints += truth.jointVelocities(body) * sub;
        const double mid = pose.yaw + 0.5 * body.wz * sub;
        pose.x += (std::cos(mid) * body.vx - std::sin(mid) * body.vy) * sub;
        pose.y += (std::sin(mid) * body.vx + std::cos(mid) * body.vy) * sub;
        pose.yaw += body.wz * sub;
      }
      out.push_back(sample());
    }
    for (int k = 0; k < rest_fixes; ++k) out.push_back(sample());
    return out;
  }
  CalibrationSample sample() {
    std::normal_distribution<double> m(0.0, noise_m), a(0.0, noise_rad);
    const double ex = noise_m > 0 ? m(rng) : 0.0, ey = noise_m > 0 ? m(rng) : 0.0;
    return {{pose.x + ex, pose.y + ey, wrapAngle(pose.yaw + (noise_rad > 0 ? a(rng) : 0.0))}, joints};
  }
};

// The calibration pattern: lines there and back along x, y and both diagonals, and spins
// both ways, `rounds` times.
std::vector<std::vector<CalibrationSample>> pattern(Motion& m, int rounds = 1, int rest_fixes = 0) {
  std::vector<std::vector<CalibrationSample>> out;
  for (int r = 0; r < rounds; ++r) {
    for (const auto& [vx, vy] : std::vector<std::pair<double, double>>{{0.2, 0}, {0, 0.2}, {0.14, 0.14}, {0.14, -0.14}}) {
      out.push_back(m.stretch(vx, vy, 0.0, 2.0, rest_fixes));
      out.push_back(m.stretch(-vx, -vy, 0.0, 2.0, rest_fixes));
    }
    out.push_back(m.stretch(0.0, 0.0, 2.0, 4.0, rest_fixes));
    out.push_back(m.stretch(0.0, 0.0, -2.0, 4.0, rest_fixes));
  }
  return out;
}

KinematicFit fitOf(const std::vector<std::vector<CalibrationSample>>& stretches) {
  KinematicCalibration calibration(paperWheels());
  for (const auto& s : stretches) calibration.addStretch(s);
  return calibration.fit();
}

std::string refusal(const std::vector<std::vector<CalibrationSample>>& stretches) {
  try {
    fitOf(stretches);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(KinematicCalibration, ExactDataGivesTheTruth) {
  Motion m;
  const KinematicFit fit = fitOf(pattern(m));
  for (std::size_t i = 0; i < 4; ++i) {
    // Only the integration of 30 Hz camera steps at their mid heading errs: far below 1 µm.
    EXPECT_NEAR(fit.geometry.wheel_radius[i], kTrueRadius[i], 1e-7) << i;
    EXPECT_LT(fit.radius_ci[i], 1e-6);
  }
  EXPECT_NEAR(fit.geometry.wheel_distance, kTrueL, 1e-7);
  EXPECT_LT(fit.residual_rms, 1e-6);
  EXPECT_EQ(fit.stretches, 10u);
}

// Turning while translating (a line driven at a slowly changing heading) is integrated at each
// camera step's heading, not the stretch's.
TEST(KinematicCalibration, LinesWhileTurningAreIntegrated) {
  Motion m;
  std::vector<std::vector<CalibrationSample>> stretches;
  for (double wz : {0.3, -0.3}) {
    stretches.push_back(m.stretch(0.2, 0.05, wz, 2.0));
    stretches.push_back(m.stretch(-0.05, 0.2, wz, 2.0));
    stretches.push_back(m.stretch(0.0, 0.0, 6.0 * wz, 2.0));
  }
  const KinematicFit fit = fitOf(stretches);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(fit.geometry.wheel_radius[i], kTrueRadius[i], 1e-6) << i;
  EXPECT_NEAR(fit.geometry.wheel_distance, kTrueL, 1e-6);
}

// The tracker's noise (about 1 mm and 0.3° per fix, worse than the simulated camera's) over
// three patterns: each stretch's ends carry √2 of it, against ~0.4 m of travel, so the radii
// come within ~0.2 % and the intervals hold the truth.
TEST(KinematicCalibration, NoisyDataWithinItsConfidenceIntervals) {
  Motion m;
  m.noise_m = 0.001;
  m.noise_rad = 0.005;
  const KinematicFit fit = fitOf(pattern(m, 3));
  for (std::size_t i = 0; i < 4; ++i) {
    const double error = fit.geometry.wheel_radius[i] - kTrueRadius[i];
    EXPECT_LT(std::abs(error) / kTrueRadius[i], 0.003) << i;
    EXPECT_LT(std::abs(error), 2.0 * fit.radius_ci[i]) << i;  // 2 × the 95 % interval: 4 σ
    EXPECT_GT(fit.radius_ci[i], 0.0);
    EXPECT_LT(fit.radius_ci[i] / kTrueRadius[i], 0.005) << i;
  }
  const double error = fit.geometry.wheel_distance - kTrueL;
  EXPECT_LT(std::abs(error) / kTrueL, 0.003);
  EXPECT_LT(std::abs(error), 2.0 * fit.wheel_distance_ci);
  // The residual is the fixes' noise at both ends of a stretch: about √2 mm, plus heading noise.
  EXPECT_GT(fit.residual_rms, 0.0005);
  EXPECT_LT(fit.residual_rms, 0.004);
}

// Sixteen fixes at rest at each end, averaged, have a quarter of one fix's noise: the
// intervals shrink about fourfold, and the truth stays inside them.
TEST(KinematicCalibration, FixesAtRestAreAveraged) {
  Motion single, averaged;
  single.noise_m = averaged.noise_m = 0.001;
  single.noise_rad = averaged.noise_rad = 0.005;
  const KinematicFit a = fitOf(pattern(single, 3));
  const KinematicFit b = fitOf(pattern(averaged, 3, 15));
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_LT(b.radius_ci[i], 0.4 * a.radius_ci[i]) << i;
    EXPECT_LT(std::abs(b.geometry.wheel_radius[i] - kTrueRadius[i]), 2.0 * b.radius_ci[i]) << i;
  }
  EXPECT_LT(b.wheel_distance_ci, 0.4 * a.wheel_distance_ci);
  EXPECT_LT(std::abs(b.geometry.wheel_distance - kTrueL), 2.0 * b.wheel_distance_ci);
}

TEST(KinematicCalibration, MotionThatCannotDetermineEveryParameterIsRefused) {
  Motion m;
  EXPECT_NE(refusal({}).find("too little motion"), std::string::npos);
  EXPECT_NE(refusal({m.stretch(0.2, 0.0, 0.0, 2.0)}).find("too little motion"), std::string::npos);
  // Lines along x only: wheels 2 and 3 never roll along their drive direction.
  const auto along_x = std::vector<std::vector<CalibrationSample>>{
      m.stretch(0.2, 0, 0, 2), m.stretch(-0.2, 0, 0, 2), m.stretch(0, 0, 2, 4)};
  EXPECT_NE(refusal(along_x).find("no line along wheel_2_joint"), std::string::npos) << refusal(along_x);
  // Lines but no spin: l is not seen.
  const auto no_spin = std::vector<std::vector<CalibrationSample>>{
      m.stretch(0.2, 0, 0, 2), m.stretch(0, 0.2, 0, 2), m.stretch(-0.2, -0.2, 0, 2)};
  EXPECT_NE(refusal(no_spin).find("no turn"), std::string::npos) << refusal(no_spin);
  // Every stretch the same blend of line and turn: the radii and l trade off.
  const auto blended = std::vector<std::vector<CalibrationSample>>{
      m.stretch(0.2, 0.2, 1.0, 2), m.stretch(0.2, 0.2, 1.0, 2), m.stretch(-0.2, -0.2, -1.0, 2)};
  EXPECT_NE(refusal(blended).find("cannot be told apart"), std::string::npos) << refusal(blended);
}

TEST(KinematicCalibration, BadSamplesAreRefused) {
  KinematicCalibration calibration(paperWheels());
  Motion m;
  auto s = m.stretch(0.2, 0.0, 0.0, 1.0);
  EXPECT_THROW(calibration.addStretch({s.front()}), std::invalid_argument);
  auto wrong_size = s;
  wrong_size[1].joints = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(calibration.addStretch(wrong_size), std::invalid_argument);
  auto non_finite = s;
  non_finite[1].camera.yaw = NAN;
  EXPECT_THROW(calibration.addStretch(non_finite), std::invalid_argument);
  EXPECT_EQ(calibration.stretches(), 0u);
  EXPECT_THROW(KinematicCalibration({paperWheels()[0], paperWheels()[1]}), std::invalid_argument);
}

TEST(WheelCalibration, CalibratedGeometryReplacesRadiiAndDistance) {
  const auto wheels = calibrated(paperWheels(), {kTrueRadius, kTrueL});
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(wheels[i].radius, kTrueRadius[i]);
    EXPECT_NEAR(wheels[i].position.norm(), kTrueL, 1e-12);
    EXPECT_EQ(wheels[i].drive_direction, paperWheels()[i].drive_direction);
  }
  EXPECT_NEAR(wheelDistance(wheels), kTrueL, 1e-12);
  const WheelCalibration nominal = nominalCalibration(paperWheels());
  EXPECT_EQ(nominal.wheel_radius, std::vector<double>(4, kRadius));
  EXPECT_DOUBLE_EQ(nominal.wheel_distance, kL);
}

TEST(WheelCalibration, BadValuesAreRefusedByName) {
  const auto w = paperWheels();
  EXPECT_NE(validate({{0.05, 0.05, 0.05}, kL}, w, "~kinematics/").find("~kinematics/wheel_radius has 3 values"),
            std::string::npos);
  EXPECT_NE(validate({{0.05, 0.05, -0.05, 0.05}, kL}, w).find("wheel_radius[2] is -0.05"), std::string::npos);
  EXPECT_NE(validate({{0.05, 0.05, 0.07, 0.05}, kL}, w).find("wheel_radius[2] is 0.07"), std::string::npos);
  EXPECT_NE(validate({{0.05, NAN, 0.05, 0.05}, kL}, w).find("wheel_radius[1]"), std::string::npos);
  EXPECT_NE(validate({{0.05, 0.05, 0.05, 0.05}, 0.0}, w).find("wheel_distance is 0"), std::string::npos);
  EXPECT_NE(validate({{0.05, 0.05, 0.05, 0.05}, 0.3}, w).find("wheel_distance is 0.3"), std::string::npos);
  EXPECT_EQ(validate({kTrueRadius, kTrueL}, w), "");
  EXPECT_THROW(calibrated(w, {{0.05}, kL}), std::invalid_argument);
}

TEST(OdometryDrift, TheTrueGeometryDoesNotDriftAndTheNominalDoes) {
  Motion m;
  std::vector<CalibrationSample> track;
  for (const auto& s : pattern(m)) track.insert(track.end(), s.begin(), s.end());
  const OdometryDrift truth = odometryDrift(track, OmniKinematics(calibrated(paperWheels(), {kTrueRadius, kTrueL})));
  EXPECT_LT(truth.max_position_error, 1e-5);
  EXPECT_LT(std::abs(truth.final_yaw_error), 1e-5);
  // Radii 3-4 % off over 0.4 m lines, and ±2 turns with l 3 % off: centimetres.
  const OdometryDrift nominal = odometryDrift(track, OmniKinematics(paperWheels()));
  EXPECT_GT(nominal.max_position_error, 0.01);
  EXPECT_GT(std::abs(nominal.final_yaw_error), 0.0);
}

TEST(KinematicCalibration, RelativeChangeIsTheLargestOfAnyValue) {
  const WheelCalibration a{{0.05, 0.05, 0.05, 0.05}, 0.15};
  EXPECT_EQ(relativeChange(a, a), 0.0);
  EXPECT_NEAR(relativeChange({{0.05, 0.0505, 0.05, 0.05}, 0.15}, a), 0.01, 1e-12);
  EXPECT_NEAR(relativeChange({{0.05, 0.05, 0.05, 0.05}, 0.1503}, a), 0.002, 1e-12);
  EXPECT_THROW(relativeChange({{0.05}, 0.15}, a), std::invalid_argument);
}

// The tool's pattern, driven by the synthetic robot leg by leg, determines every parameter.
TEST(KinematicCalibration, TheToolsPatternDeterminesEveryParameter) {
  const auto legs = calibrationLegs({0.0, 2.0}, 0.3, 0.3);
  ASSERT_EQ(legs.size(), 10u);
  Motion m;
  m.pose = {0.0, 2.0, 0.3};
  KinematicCalibration calibration(paperWheels());
  for (const auto& leg : legs) {
    for (const Pose2D& target : leg) {
      // Straight to the waypoint in body axes at a constant heading step, in 2 s.
      const double dx = target.x - m.pose.x, dy = target.y - m.pose.y, dyaw = wrapAngle(target.yaw - m.pose.yaw);
      const double c = std::cos(m.pose.yaw), s = std::sin(m.pose.yaw);
      ASSERT_TRUE(std::abs(dyaw) < 1e-9 || std::hypot(dx, dy) < 1e-9) << "a leg both turns and translates";
      const double scale = 1.0 / (2.0 - kRamp);
      calibration.addStretch(m.stretch(scale * (c * dx + s * dy), scale * (-s * dx + c * dy), scale * dyaw, 2.0));
    }
    EXPECT_NEAR(m.pose.x, leg.back().x, 1e-3);
    EXPECT_NEAR(m.pose.y, leg.back().y, 1e-3);
  }
  const KinematicFit fit = calibration.fit();
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(fit.geometry.wheel_radius[i], kTrueRadius[i], 1e-6) << i;
  EXPECT_NEAR(fit.geometry.wheel_distance, kTrueL, 1e-6);
}
