// Real-time factor of the simulation: Bullet physics at its 1 kHz step plus the control
// loop's core work at 500 Hz (odometry, base controller, hardware read/write), on one core,
// with the robot driving. Beside it the named baseline: the same control loop on the
// loop-back fake, which shows what the physics costs. Counters: simulated s per wall s.
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "omni_control/base_controller.hpp"
#include "omni_description/urdf_geometry.hpp"
#include "omni_sim/sim_robot_hw.hpp"

using omni_description::wheelGeometryFromUrdf;
using omni_description::simModelFromUrdf;
using omni_description::defaultWheelJoints;

namespace {
using namespace omni_control;

std::string urdf() {
  std::ifstream in(OMNI_URDF_PATH);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void runLoop(benchmark::State& state, omni_hw::RobotHW& hw, const OmniKinematics& kin) {
  BaseController controller(kin, {});
  WheelOdometry odometry(kin);
  std::vector<omni_hw::VelocityJointHandle> joints;
  for (const auto& name : hw.jointNames()) joints.push_back(hw.velocityHandle(name));
  const double dt = 0.002;
  double t = 0.0;
  Eigen::VectorXd pos(4), vel(4);
  for (auto _ : state) {
    t += dt;
    // A slowly turning command keeps the wheels and contacts busy.
    controller.setCommand({0.2, 0.1 * std::sin(t), 0.5}, t);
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
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * dt, benchmark::Counter::kIsRate);
}

void BM_Baseline_ControlLoopOnLoopback(benchmark::State& state) {
  const std::string xml = urdf();
  const auto joints = defaultWheelJoints();
  const OmniKinematics kin(wheelGeometryFromUrdf(xml, joints));
  omni_hw::LoopbackRobotHW hw(joints);
  runLoop(state, hw, kin);
}

void BM_ControlLoopOnBulletPhysics(benchmark::State& state) {
  const std::string xml = urdf();
  const auto joints = defaultWheelJoints();
  const OmniKinematics kin(wheelGeometryFromUrdf(xml, joints));
  auto physics = std::make_unique<omni_sim::OmniPhysics>(simModelFromUrdf(xml, joints),
                                                        omni_sim::floorByName("carpet"),
                                                        omni_sim::PhysicsParams{},
                                                        omni_hw::MotorParams{}, omni_sim::DriverParams{});
  physics->reset(0.0, 1.2, 0.0);
  omni_sim::SimRobotHW hw(joints, std::move(physics));
  runLoop(state, hw, kin);
}
}  // namespace

BENCHMARK(BM_Baseline_ControlLoopOnLoopback);
BENCHMARK(BM_ControlLoopOnBulletPhysics);
BENCHMARK_MAIN();
