// The simulated robot's true geometry: checked, applied to the model, and felt by the physics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "omni_sim/omni_physics.hpp"
#include "omni_sim/true_geometry.hpp"
#include "sim_test_model.hpp"

using namespace omni_sim;
using omni_sim::test::defaultModel;
using omni_sim::test::paperJointSpeeds;

namespace {

// Drives the nominal joint speeds of a body twist for `seconds` from rest, then stops;
// returns the ground truth at rest.
GroundTruth drive(const SimRobotModel& model, double vx, double vy, double wz, double seconds) {
  OmniPhysics sim(model, floorByName("carpet"), PhysicsParams{}, MotorParams{}, DriverParams{});
  for (double t = 0.0; t < seconds + 1.0; t += sim.stepSize()) {
    // A 0.25 s ramp each way keeps the traction (and so the creep) small.
    const double ramp = std::clamp(std::min(t, seconds - t) / 0.25, 0.0, 1.0);
    sim.setWheelTargets(paperJointSpeeds(ramp * vx, ramp * vy, ramp * wz));
    sim.step();
  }
  return sim.groundTruth();
}

}  // namespace

TEST(TrueGeometry, EmptyIsTheUrdf) {
  const SimRobotModel nominal = defaultModel();
  const SimRobotModel same = withTrueGeometry(nominal, {});
  for (std::size_t i = 0; i < nominal.wheels.size(); ++i) {
    EXPECT_EQ(same.wheels[i].radius, nominal.wheels[i].radius);
    EXPECT_EQ(same.wheels[i].hub, nominal.wheels[i].hub);
  }
}

TEST(TrueGeometry, ScalesRadiiAndMovesHubs) {
  const SimRobotModel nominal = defaultModel();
  const SimRobotModel real = withTrueGeometry(nominal, {{1.04, 0.97, 1.0, 1.02}, 0.155});
  const double scale[4] = {1.04, 0.97, 1.0, 1.02};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& w = real.wheels[i];
    EXPECT_NEAR(w.radius, 0.05 * scale[i], 1e-12);
    EXPECT_NEAR(w.hub.head<2>().norm(), 0.155, 1e-12);
    // Same direction from the centre; the tyre's bottom stays on the URDF's floor plane.
    EXPECT_NEAR(w.hub.head<2>().normalized().dot(nominal.wheels[i].hub.head<2>().normalized()), 1.0, 1e-12);
    EXPECT_NEAR(w.hub.z() - w.radius, nominal.wheels[i].hub.z() - nominal.wheels[i].radius, 1e-12);
  }
}

TEST(TrueGeometry, BadValuesAreRefusedByName) {
  const SimRobotModel m = defaultModel();
  EXPECT_NE(validate({{1.0, 1.0, 1.0}, 0.0}, m).find("true_wheel_radius_scale has 3 values"), std::string::npos);
  EXPECT_NE(validate({{1.0, 1.3, 1.0, 1.0}, 0.0}, m).find("true_wheel_radius_scale is 1.3"), std::string::npos);
  EXPECT_NE(validate({{1.0, NAN, 1.0, 1.0}, 0.0}, m).find("true_wheel_radius_scale"), std::string::npos);
  EXPECT_NE(validate({{}, 0.05}, m).find("true_wheel_distance is 0.05"), std::string::npos);
  EXPECT_NE(validate({{}, -0.15}, m).find("true_wheel_distance"), std::string::npos);
  EXPECT_NE(validate({{}, INFINITY}, m).find("true_wheel_distance"), std::string::npos);
  EXPECT_EQ(validate({{0.96, 1.04, 1.0, 1.0}, 0.146}, m), "");
  EXPECT_THROW(withTrueGeometry(m, {{2.0, 1.0, 1.0, 1.0}, 0.0}), std::invalid_argument);
}

// The physics rolls on the true wheels: 4 % larger wheels go 4 % further on the same
// commands (less the carpet's creep, about 0.1 % at these gentle ramps), and hubs 3 % further
// out turn the base 3 % less for the same rim travel.
TEST(TrueGeometry, ThePhysicsFollowsTheTruth) {
  const SimRobotModel nominal = defaultModel();
  const double x_nominal = drive(nominal, 0.2, 0.0, 0.0, 2.0).pose.translation().x();
  const double x_large =
      drive(withTrueGeometry(nominal, {{1.04, 1.04, 1.04, 1.04}, 0.0}), 0.2, 0.0, 0.0, 2.0).pose.translation().x();
  EXPECT_NEAR(x_large / x_nominal, 1.04, 0.002);
  const double yaw_nominal = drive(nominal, 0.0, 0.0, 1.0, 2.0).yaw();
  const double yaw_wide = drive(withTrueGeometry(nominal, {{}, 0.15 * 1.03}), 0.0, 0.0, 1.0, 2.0).yaw();
  EXPECT_NEAR(yaw_wide / yaw_nominal, 1.0 / 1.03, 0.002);
}
