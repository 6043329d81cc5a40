// Cost of one control cycle's core work (loop-back read, wheel odometry, base controller
// update with limits and saturation, write), beside the named baseline: the bare inverse
// kinematics product alone. Compare the two rows of the same run.
#include <benchmark/benchmark.h>

#include "omni_control/base_controller.hpp"
#include "omni_hw/robot_hw.hpp"
#include "test_helpers.hpp"

namespace {
using namespace omni_control;

void BM_Baseline_InverseKinematicsOnly(benchmark::State& state) {
  const OmniKinematics kin(test::paperWheels());
  Twist2D t{0.2, 0.1, 0.3};
  for (auto _ : state) {
    Eigen::VectorXd q = kin.jointVelocities(t);
    benchmark::DoNotOptimize(q.data());
    t.vx += 1e-9;
  }
}

void BM_ControlCycle(benchmark::State& state) {
  const OmniKinematics kin(test::paperWheels());
  BaseController controller(kin, {});
  WheelOdometry odometry(kin);
  omni_hw::LoopbackRobotHW hw({"wheel_0_joint", "wheel_1_joint", "wheel_2_joint", "wheel_3_joint"});
  std::vector<omni_hw::VelocityJointHandle> joints;
  for (const auto& name : hw.jointNames()) joints.push_back(hw.velocityHandle(name));
  const double dt = 0.002;
  double t = 0.0;
  Eigen::VectorXd pos(4), vel(4);
  for (auto _ : state) {
    t += dt;
    controller.setCommand({0.2, 0.1, 0.3}, t);
    hw.read(t, dt);
    for (int i = 0; i < 4; ++i) {
      pos(i) = joints[i].position();
      vel(i) = joints[i].velocity();
    }
    odometry.update(pos, vel);
    const Eigen::VectorXd cmd = controller.update(t, dt);
    for (int i = 0; i < 4; ++i) joints[i].setCommand(cmd(i));
    hw.write(t, dt);
  }
  benchmark::DoNotOptimize(odometry.x());
}
}  // namespace

BENCHMARK(BM_Baseline_InverseKinematicsOnly);
BENCHMARK(BM_ControlCycle);
BENCHMARK_MAIN();
