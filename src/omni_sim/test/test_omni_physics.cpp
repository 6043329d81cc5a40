#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <cstdio>
#include <numeric>

#include "omni_sim/omni_physics.hpp"
#include "omni_sim/sim_robot_hw.hpp"
#include "sim_test_model.hpp"

using namespace omni_sim;
using omni_sim::test::defaultModel;
using omni_sim::test::paperJointSpeeds;

namespace {

std::unique_ptr<OmniPhysics> makePhysics(const std::string& floor = "carpet") {
  return std::make_unique<OmniPhysics>(defaultModel(), floorByName(floor), PhysicsParams{},
                                       MotorParams{}, DriverParams{});
}

// Body twist commands ramped at the base controller's default limits (0.8 m/s², 3 rad/s²),
// as the controller would send them.
struct Driver {
  OmniPhysics& sim;
  double vx = 0, vy = 0, wz = 0;
  void run(double tvx, double tvy, double twz, double seconds, bool ramp = true) {
    const double dt = sim.stepSize();
    for (double t = 0; t < seconds - 1e-9; t += dt) {
      // Speeding up at the acceleration limit, slowing down at the deceleration limit.
      auto toward = [&](double v, double target, double accel, double decel) {
        const double rate = std::abs(target) < std::abs(v) || target * v < 0 ? decel : accel;
        return ramp ? v + std::clamp(target - v, -rate * dt, rate * dt) : target;
      };
      vx = toward(vx, tvx, 0.8, 1.2);
      vy = toward(vy, tvy, 0.8, 1.2);
      wz = toward(wz, twz, 3.0, 4.5);
      sim.setWheelTargets(paperJointSpeeds(vx, vy, wz));
      sim.step();
    }
  }
};

double wrap(double a) { return std::remainder(a, 2 * M_PI); }

}  // namespace

TEST(OmniPhysics, FloorsAndParametersAreValidated) {
  EXPECT_EQ(floorByName("carpet").name, "carpet");
  EXPECT_LT(floorByName("hard").friction, floorByName("carpet").friction);
  EXPECT_THROW(floorByName("ice"), std::invalid_argument);
  PhysicsParams p;
  p.step = 0.0;
  EXPECT_NE(validate(p).find("physics/step"), std::string::npos);
  SimRobotModel no_mass = defaultModel();
  no_mass.mass = 0.0;
  EXPECT_THROW(OmniPhysics(no_mass, floorByName("carpet"), {}, {}, {}), std::invalid_argument);
}

TEST(OmniPhysics, AtRestDriftAndJitter) {
  auto sim = makePhysics();
  sim->reset(0.1, 1.5, 0.3);
  for (int i = 0; i < 500; ++i) sim->step();  // let the suspension settle
  const Eigen::Vector3d start = sim->groundTruth().pose.translation();
  std::vector<Eigen::Vector2d> samples;
  const int steps = 60000;  // one simulated minute
  for (int i = 0; i < steps; ++i) {
    sim->step();
    if (i % 10 == 0) samples.push_back(sim->groundTruth().pose.translation().head<2>());
  }
  const Eigen::Vector3d end = sim->groundTruth().pose.translation();
  const double drift = (end - start).head<2>().norm();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& s : samples) mean += s;
  mean /= static_cast<double>(samples.size());
  double sq = 0;
  for (const auto& s : samples) sq += (s - mean).squaredNorm();
  const double rms = std::sqrt(sq / static_cast<double>(samples.size()));
  RecordProperty("drift_m", std::to_string(drift));
  RecordProperty("jitter_rms_m", std::to_string(rms));
  EXPECT_LE(drift, 1e-3);
  EXPECT_LE(rms, 1e-4);
  EXPECT_NEAR(sim->groundTruth().yaw(), 0.3, 1e-4);
}

TEST(OmniPhysics, DrivesForwardOnCarpetAtTheCommandedSpeed) {
  auto sim = makePhysics();
  sim->reset(0.0, 1.2, 0.0);
  Driver d{*sim};
  d.run(0.2, 0.0, 0.0, 2.0);
  const GroundTruth gt = sim->groundTruth();
  // The PI loop tracks within 1 %, the rollers barely slip on carpet.
  EXPECT_NEAR(gt.linear.x(), 0.2, 0.002);
  EXPECT_NEAR(gt.linear.y(), 0.0, 0.002);
  // Ideal: 0.25 s ramp (0.025 m) then 1.75 s at 0.2 m/s = 0.375 m. The drivers lag the
  // ramp by about their 10 ms time constant (2 mm) and creep adds under 1 mm.
  EXPECT_NEAR(gt.pose.translation().x(), 0.375, 0.004);
  EXPECT_NEAR(gt.pose.translation().y(), 1.2, 0.001);
  EXPECT_NEAR(gt.yaw(), 0.0, 1e-3);
}

TEST(OmniPhysics, SlipIsSmallOnCarpetAndLimitsAccelerationOnHardFloor) {
  double slip_path[2], rim_error[2];
  const char* floors[2] = {"carpet", "hard"};
  for (int f = 0; f < 2; ++f) {
    auto sim = makePhysics(floors[f]);
    sim->reset(0.0, 1.2, 0.0);
    Driver d{*sim};
    // A square at the controller's limits: +x, +y, -x, -y, each 0.4 m/s for 1 s. Each turn
    // of the square brakes one axis at 1.2 m/s² while the other speeds up at 0.8 m/s²: per
    // driving wheel 2.8 N and 1.9 N of traction, above a hard floor's 0.15 × 9.8 = 1.5 N,
    // well within carpet's 8.8 N.
    slip_path[f] = 0.0;
    const double legs[4][2] = {{0.4, 0.0}, {0.0, 0.4}, {-0.4, 0.0}, {0.0, -0.4}};
    for (const auto& leg : legs) {
      for (int i = 0; i < 1000; ++i) {
        d.run(leg[0], leg[1], 0.0, 0.001);
        for (std::size_t w = 0; w < 4; ++w) slip_path[f] += std::abs(sim->wheel(w).slip) * 0.001;
      }
    }
    d.run(0.0, 0.0, 0.0, 1.0);
    // Wheels 0 and 3 drive +x and +y: their rim travel is what odometry believes.
    const Eigen::Vector2d rim(sim->wheel(0).angle * 0.05, sim->wheel(3).angle * 0.05);
    const Eigen::Vector2d truth = sim->groundTruth().pose.translation().head<2>() - Eigen::Vector2d(0, 1.2);
    rim_error[f] = (rim - truth).norm();
  }
  std::printf("square at the limits: summed |slip| carpet %.4f m, hard %.4f m; rim-odometry "
              "error carpet %.4f m, hard %.4f m\n", slip_path[0], slip_path[1], rim_error[0], rim_error[1]);
  RecordProperty("carpet_slip_path_m", std::to_string(slip_path[0]));
  RecordProperty("hard_slip_path_m", std::to_string(slip_path[1]));
  RecordProperty("carpet_rim_error_m", std::to_string(rim_error[0]));
  RecordProperty("hard_rim_error_m", std::to_string(rim_error[1]));
  // Carpet: creep only, 2 mm/s per N for a few tenths of a second per leg.
  EXPECT_LT(slip_path[0], 0.005);
  EXPECT_LT(rim_error[0], 0.003);
  // Hard floor: the traction limit caps the acceleration the base gets, so the rims run
  // ahead of or behind the ground on every turn of the square.
  EXPECT_GT(slip_path[1], 10.0 * slip_path[0]);
  EXPECT_GT(rim_error[1], 0.01);
}

TEST(OmniPhysics, TurnsOnTheSpot) {
  auto sim = makePhysics();
  sim->reset(0.0, 2.0, 0.0);
  Driver d{*sim};
  d.run(0.0, 0.0, 1.0, 3.0);
  d.run(0.0, 0.0, 0.0, 1.0);
  const GroundTruth gt = sim->groundTruth();
  // Ideal: ramp up at 3 rad/s² (1/6 rad), at 1 rad/s until 3 s (8/3 rad), ramp down at
  // 4.5 rad/s² (1/9 rad): 2.944 rad. The four wheels push tangentially, so turning needs
  // only 0.3 N of traction each: creep and the driver lag are well under 0.01 rad.
  EXPECT_NEAR(wrap(gt.yaw() - (1.0 / 6.0 + 8.0 / 3.0 + 1.0 / 9.0)), 0.0, 0.01);
  EXPECT_NEAR((gt.pose.translation().head<2>() - Eigen::Vector2d(0.0, 2.0)).norm(), 0.0, 0.002);
}

TEST(OmniPhysics, BadTargetsNeverExplode) {
  auto sim = makePhysics();
  sim->reset(0.0, 1.2, 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 1000; ++i) {
    sim->setWheelTargets({nan, 1e12, -1e12, std::numeric_limits<double>::infinity()});
    sim->step();
  }
  const GroundTruth gt = sim->groundTruth();
  EXPECT_TRUE(gt.pose.matrix().allFinite());
  EXPECT_TRUE(gt.linear.allFinite());
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(std::isfinite(sim->wheel(i).speed));
    EXPECT_LE(std::abs(sim->wheel(i).speed), noLoadWheelSpeed(MotorParams{}) + 1e-6);
  }
  EXPECT_NEAR(sim->groundTruth().pose.translation().z(), 0.0, 0.01);  // still on the floor
  EXPECT_THROW(sim->setWheelTargets({1.0, 2.0}), std::invalid_argument);
}

TEST(OmniPhysics, SameInputsGiveTheSameRun) {
  Eigen::Matrix4d end[2];
  for (int k = 0; k < 2; ++k) {
    auto sim = makePhysics("hard");
    sim->reset(0.2, 1.5, 0.5);
    Driver d{*sim};
    d.run(0.3, -0.2, 1.0, 1.5);
    d.run(0.0, 0.4, -1.0, 1.0, false);
    end[k] = sim->groundTruth().pose.matrix();
  }
  EXPECT_EQ(end[0], end[1]);
}

TEST(SimRobotHW, StepsPhysicsInWholeStepsFromCommands) {
  SimRobotHW hw({"wheel_0_joint", "wheel_1_joint", "wheel_2_joint", "wheel_3_joint"}, makePhysics());
  auto cmd = hw.velocityHandle("wheel_0_joint");
  auto cmd1 = hw.velocityHandle("wheel_1_joint");
  cmd.setCommand(4.0);
  cmd1.setCommand(-4.0);
  hw.write(0.0, 0.002);
  for (int i = 1; i <= 500; ++i) hw.read(i * 0.002, 0.002);
  EXPECT_NEAR(hw.physics().time(), 1.0, 1e-9);
  EXPECT_NEAR(hw.stateHandle("wheel_0_joint").velocity(), 4.0, 0.05);
  EXPECT_GT(hw.physics().groundTruth().linear.x(), 0.19);
  EXPECT_THROW(SimRobotHW({"a", "b"}, makePhysics()), std::invalid_argument);
}

TEST(SimRobotHW, WiringFaultsShowAsTheirEncodersSeeThem) {
  SimRobotHW hw({"wheel_0_joint", "wheel_1_joint", "wheel_2_joint", "wheel_3_joint"}, makePhysics());
  hw.physics().reset(0.0, 0.0, 0.0);
  auto w0 = hw.velocityHandle("wheel_0_joint");
  auto w2 = hw.velocityHandle("wheel_2_joint");
  // Joint 0's and joint 2's stations swapped, and the wheel at joint 2 mirrored: joint 0's
  // command turns the wheel at joint 2 backwards, and joint 0 reads it as turning forwards.
  hw.wiring().swap(0, 2);
  hw.physics().driver(2).setMirrored(true);
  w0.setCommand(2.0);
  w2.setCommand(0.0);
  double t = 0.0;
  for (int i = 0; i < 250; ++i) {
    hw.write(t, 0.002);
    t += 0.002;
    hw.read(t, 0.002);
  }
  EXPECT_NEAR(hw.physics().wheel(2).speed, -2.0, 0.1);
  EXPECT_NEAR(w0.velocity(), 2.0, 0.1);
  EXPECT_NEAR(w2.velocity(), hw.physics().wheel(0).speed, 1e-12);
  // Drives off: every driver disabled, whatever the commands.
  hw.setDrivesEnabled(false);
  hw.write(t, 0.002);
  hw.read(t + 0.002, 0.002);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_FALSE(hw.physics().driver(i).enabled()) << i;
}

TEST(OmniPhysics, OnBlocksTheWheelsTurnInTheAirAndTheChassisStaysPut) {
  auto sim = makePhysics();
  sim->reset(0.3, 1.2, 0.5);
  EXPECT_THROW(sim->holdLifted(0.005), std::invalid_argument);  // the wheels would still touch
  sim->holdLifted(0.05);
  sim->setWheelTargets({1.0, 0.0, 0.0, 0.0});
  for (int i = 0; i < 1000; ++i) sim->step();
  EXPECT_NEAR(sim->wheel(0).speed, 1.0, 0.05);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_FALSE(sim->wheel(i).in_contact) << i;
  const GroundTruth g = sim->groundTruth();
  EXPECT_NEAR(g.pose.translation().x(), 0.3, 1e-9);
  EXPECT_NEAR(g.pose.translation().y(), 1.2, 1e-9);
  EXPECT_NEAR(g.pose.translation().z(), 0.05, 1e-9);
  EXPECT_NEAR(g.yaw(), 0.5, 1e-9);
}
