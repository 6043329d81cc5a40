#include <gtest/gtest.h>

#include <cmath>

#include "omni_hw/motor_model.hpp"

using namespace omni_hw;

TEST(MotorModel, TorqueLimitAndBackEmfSpeedLimit) {
  const MotorParams p;
  // Stalled at full voltage: the current limit (3 A), not 12 V / 2 Ω = 6 A, sets the torque.
  EXPECT_NEAR(motorWheelTorque(p, 12.0, 0.0), p.torque_constant * p.current_limit * p.pulley_ratio, 1e-12);
  EXPECT_NEAR(motorWheelTorque(p, 100.0, 0.0), motorWheelTorque(p, 12.0, 0.0), 1e-12);  // bridge saturates
  // At the no-load speed the back-EMF cancels the supply: only friction remains.
  const double w_max = noLoadWheelSpeed(p);
  EXPECT_NEAR(w_max, 24.0, 1e-12);
  EXPECT_LT(motorWheelTorque(p, 12.0, w_max), 0.0);
  EXPECT_NEAR(reflectedInertia(p), 2e-5 * 25.0, 1e-15);
}

TEST(MotorModel, ValidationNamesParameter) {
  MotorParams m;
  m.resistance = -1.0;
  EXPECT_NE(validate(m).find("motor/resistance"), std::string::npos);
  m = MotorParams{};
  EXPECT_EQ(validate(m), "");
}
