#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "omni_control/teleop.hpp"

using namespace omni_control;

namespace {

// A pad of the usual size: 8 axes, 12 buttons, all at rest.
struct Pad {
  std::vector<float> axes = std::vector<float>(8, 0.0f);
  std::vector<std::int32_t> buttons = std::vector<std::int32_t>(12, 0);
  Pad& axis(int i, float v) { axes[static_cast<std::size_t>(i)] = v; return *this; }
  Pad& press(int i) { buttons[static_cast<std::size_t>(i)] = 1; return *this; }
};

TeleopOutput joy(Teleop& t, const Pad& pad, double now) { return t.onJoy(pad.axes, pad.buttons, now); }

}  // namespace

TEST(Teleop, DefaultsAreValidAndMatchTheYaml) {
  const TeleopConfig c;
  EXPECT_EQ(validateTeleopConfig(c), "");
  EXPECT_EQ(c.enable_button, 0);
  EXPECT_EQ(c.enable_turbo_button, -1);
  EXPECT_TRUE(c.require_enable_button);
  EXPECT_EQ(c.axis_linear.at("x"), 1);
  EXPECT_EQ(c.axis_linear.at("y"), 0);
  EXPECT_EQ(c.axis_angular.at("yaw"), 3);
  EXPECT_DOUBLE_EQ(c.joy_timeout, 0.5);
}

TEST(Teleop, EnableButtonScalesAndAxisMapping) {
  Teleop teleop{TeleopConfig{}};
  // Stick deflected but no enable button: nothing at all (nothing moved, no zero owed).
  Pad pad;
  pad.axis(1, 1.0f).axis(0, -0.5f).axis(3, 0.25f);
  EXPECT_FALSE(joy(teleop, pad, 0.0).publish);
  EXPECT_EQ(teleop.state(), TeleopState::Released);

  pad.press(0);
  const TeleopOutput out = joy(teleop, pad, 0.1);
  ASSERT_TRUE(out.publish);
  EXPECT_TRUE(out.refused.empty());
  EXPECT_DOUBLE_EQ(out.twist.linear_x, 0.3);     // axis 1 × scale_linear/x
  EXPECT_DOUBLE_EQ(out.twist.linear_y, -0.15);   // axis 0 × scale_linear/y
  EXPECT_DOUBLE_EQ(out.twist.angular_z, 0.25);   // axis 3 × scale_angular/yaw
  EXPECT_EQ(out.twist.linear_z, 0.0);
  EXPECT_EQ(out.twist.angular_x, 0.0);
  EXPECT_EQ(out.twist.angular_y, 0.0);
  EXPECT_EQ(teleop.state(), TeleopState::Active);
  EXPECT_FALSE(teleop.turbo());
}

TEST(Teleop, TurboButtonEnablesOnItsOwnWithTurboScales) {
  TeleopConfig c;
  c.enable_turbo_button = 6;
  c.turn_left_button = c.turn_right_button = -1;
  Teleop teleop(c);
  Pad pad;
  pad.axis(1, 0.5f).axis(0, 1.0f).axis(3, -1.0f).press(6);
  const TeleopOutput out = joy(teleop, pad, 0.0);
  ASSERT_TRUE(out.publish);
  EXPECT_DOUBLE_EQ(out.twist.linear_x, 0.2);  // 0.5 × scale_linear_turbo/x 0.4
  EXPECT_DOUBLE_EQ(out.twist.linear_y, 0.4);
  // No scale_angular_turbo/yaw: the normal scale applies.
  EXPECT_DOUBLE_EQ(out.twist.angular_z, -1.0);
  EXPECT_TRUE(teleop.turbo());
  // Both buttons: turbo wins, as in teleop_twist_joy.
  pad.press(0);
  EXPECT_DOUBLE_EQ(joy(teleop, pad, 0.1).twist.linear_x, 0.2);
  pad.buttons[6] = 0;
  EXPECT_DOUBLE_EQ(joy(teleop, pad, 0.2).twist.linear_x, 0.15);
  EXPECT_FALSE(teleop.turbo());
}

TEST(Teleop, WithoutRequiredEnableButtonEveryMessageDrives) {
  TeleopConfig c;
  c.require_enable_button = false;
  c.enable_button = -1;
  Teleop teleop(c);
  Pad pad;
  pad.axis(1, -1.0f);
  const TeleopOutput out = joy(teleop, pad, 0.0);
  ASSERT_TRUE(out.publish);
  EXPECT_DOUBLE_EQ(out.twist.linear_x, -0.3);
}

TEST(Teleop, CustomAxisMapsAllSixFieldsAndUnmappedAxes) {
  TeleopConfig c;
  c.axis_linear = {{"x", 4}, {"y", -1}, {"z", 5}};
  c.scale_linear = {{"x", -2.0}, {"y", 7.0}, {"z", 0.5}};
  c.scale_linear_turbo = {};
  c.axis_angular = {{"yaw", 0}, {"pitch", 2}, {"roll", 7}};
  c.scale_angular = {{"yaw", 3.0}, {"pitch", 1.0}, {"roll", -1.0}};
  Teleop teleop(c);
  Pad pad;
  pad.axis(4, 0.5f).axis(5, 1.0f).axis(0, 0.5f).axis(2, -0.5f).axis(7, 1.0f).axis(1, 1.0f).press(0);
  const TeleopOutput out = joy(teleop, pad, 0.0);
  ASSERT_TRUE(out.publish);
  EXPECT_DOUBLE_EQ(out.twist.linear_x, -1.0);  // a negative scale inverts the axis
  EXPECT_EQ(out.twist.linear_y, 0.0);          // axis -1: unmapped, axis 1 is not read
  EXPECT_DOUBLE_EQ(out.twist.linear_z, 0.5);
  EXPECT_DOUBLE_EQ(out.twist.angular_z, 1.5);
  EXPECT_DOUBLE_EQ(out.twist.angular_y, -0.5);
  EXPECT_DOUBLE_EQ(out.twist.angular_x, -1.0);
}

TEST(Teleop, TurnButtonsReplaceTheStickYaw) {
  Teleop teleop{TeleopConfig{}};
  Pad pad;
  pad.press(0).axis(3, 0.75f).axis(1, 0.5f);  // values exact in float32
  EXPECT_DOUBLE_EQ(joy(teleop, pad, 0.0).twist.angular_z, 0.75);
  Pad left = pad;
  left.press(4);
  TeleopOutput out = joy(teleop, left, 0.1);
  EXPECT_DOUBLE_EQ(out.twist.angular_z, 1.0);   // turn_speed, counter-clockwise
  EXPECT_DOUBLE_EQ(out.twist.linear_x, 0.15);   // translation unchanged
  Pad right = pad;
  right.press(5);
  EXPECT_DOUBLE_EQ(joy(teleop, right, 0.2).twist.angular_z, -1.0);
  Pad both = left;
  both.press(5);
  EXPECT_EQ(joy(teleop, both, 0.3).twist.angular_z, 0.0);
  // Without the enable button, turn buttons do nothing (beyond the one zero of the release).
  Pad no_enable;
  no_enable.press(4);
  EXPECT_TRUE(joy(teleop, no_enable, 0.4).twist.isZero());
  EXPECT_FALSE(joy(teleop, no_enable, 0.5).publish);

  TeleopConfig c;
  c.turn_left_button = -1;  // none
  c.turn_speed = 0.4;
  Teleop custom(c);
  Pad p2;
  p2.press(0).press(4).press(5);
  EXPECT_DOUBLE_EQ(joy(custom, p2, 0.0).twist.angular_z, -0.4);
}

TEST(Teleop, ReleaseSendsExactlyOneZero) {
  Teleop teleop{TeleopConfig{}};
  Pad held;
  held.press(0).axis(1, 1.0f);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(joy(teleop, held, 0.05 * i).publish);
  Pad released;
  released.axis(1, 1.0f);  // the stick still deflected
  const TeleopOutput zero = joy(teleop, released, 0.3);
  ASSERT_TRUE(zero.publish);
  EXPECT_TRUE(zero.twist.isZero());
  EXPECT_EQ(teleop.state(), TeleopState::Released);
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(joy(teleop, released, 0.35 + 0.05 * i).publish);
  // A timer tick never adds a zero after a release.
  EXPECT_FALSE(teleop.onTimer(10.0).publish);
  // Pressing again drives again, and a release owes its zero even after a zero command.
  EXPECT_DOUBLE_EQ(joy(teleop, held, 11.0).twist.linear_x, 0.3);
  Pad still;
  still.press(0);
  EXPECT_TRUE(joy(teleop, still, 11.1).twist.isZero());
  const TeleopOutput again = joy(teleop, Pad{}, 11.2);
  EXPECT_TRUE(again.publish);
  EXPECT_TRUE(again.twist.isZero());
}

TEST(Teleop, SilentJoystickTimesOutWithOneZero) {
  Teleop teleop{TeleopConfig{}};
  Pad held;
  held.press(0).axis(1, 1.0f);
  ASSERT_TRUE(joy(teleop, held, 100.0).publish);
  EXPECT_FALSE(teleop.onTimer(100.3).publish);
  EXPECT_FALSE(teleop.onTimer(100.49).publish);
  const TeleopOutput zero = teleop.onTimer(100.5);  // joy_timeout 0.5 s after the last message
  ASSERT_TRUE(zero.publish);
  EXPECT_TRUE(zero.twist.isZero());
  EXPECT_EQ(teleop.state(), TeleopState::TimedOut);
  EXPECT_FALSE(teleop.onTimer(100.55).publish);
  EXPECT_FALSE(teleop.onTimer(200.0).publish);
  // A message without the button after the timeout adds nothing: the zero was sent.
  EXPECT_FALSE(joy(teleop, Pad{}, 200.1).publish);
  EXPECT_EQ(teleop.state(), TeleopState::Released);
  // A fresh message with the button held drives again.
  EXPECT_DOUBLE_EQ(joy(teleop, held, 200.2).twist.linear_x, 0.3);
  EXPECT_EQ(teleop.state(), TeleopState::Active);
  // A clock that jumped back (a restarted simulation) counts as silence.
  EXPECT_TRUE(teleop.onTimer(3.0).publish);
  EXPECT_EQ(teleop.state(), TeleopState::TimedOut);
}

TEST(Teleop, NoTimeoutWhileReleasedOrBeforeAnyMessage) {
  Teleop teleop{TeleopConfig{}};
  EXPECT_FALSE(teleop.onTimer(50.0).publish);
  EXPECT_EQ(teleop.state(), TeleopState::Waiting);
  EXPECT_FALSE(joy(teleop, Pad{}, 51.0).publish);
  EXPECT_FALSE(teleop.onTimer(60.0).publish);
  EXPECT_EQ(teleop.state(), TeleopState::Released);
}

TEST(Teleop, BadInputIsRefusedAndTreatedAsReleased) {
  Teleop teleop{TeleopConfig{}};
  Pad held;
  held.press(0).axis(1, 1.0f);
  ASSERT_TRUE(joy(teleop, held, 0.0).publish);

  // NaN on a mapped axis while driving: one zero, with the reason.
  Pad nan = held;
  nan.axis(1, std::numeric_limits<float>::quiet_NaN());
  TeleopOutput out = joy(teleop, nan, 0.1);
  EXPECT_TRUE(out.publish);
  EXPECT_TRUE(out.twist.isZero());
  EXPECT_NE(out.refused.find("axis 1"), std::string::npos) << out.refused;
  EXPECT_EQ(teleop.state(), TeleopState::Released);
  // Infinity on any axis, even an unmapped one: refused, no second zero.
  Pad inf = held;
  inf.axis(6, std::numeric_limits<float>::infinity());
  out = joy(teleop, inf, 0.2);
  EXPECT_FALSE(out.publish);
  EXPECT_NE(out.refused.find("axis 6"), std::string::npos) << out.refused;

  // Too few axes for axis_angular/yaw (axis 3).
  ASSERT_TRUE(joy(teleop, held, 0.3).publish);
  out = teleop.onJoy({0.0f, 1.0f, 0.0f}, held.buttons, 0.4);
  EXPECT_TRUE(out.publish);
  EXPECT_TRUE(out.twist.isZero());
  EXPECT_NE(out.refused.find("axis_angular/yaw"), std::string::npos) << out.refused;
  // Too few buttons for turn_right_button (5).
  out = teleop.onJoy(held.axes, {1, 0, 0, 0, 0}, 0.5);
  EXPECT_FALSE(out.publish);
  EXPECT_NE(out.refused.find("turn_right_button"), std::string::npos) << out.refused;
  // An empty message (a joy node that has seen no event yet).
  out = teleop.onJoy({}, {}, 0.6);
  EXPECT_FALSE(out.refused.empty());
  EXPECT_EQ(teleop.refusedCount(), 5u);
  // Good input is used again afterwards.
  out = joy(teleop, held, 0.7);
  EXPECT_TRUE(out.refused.empty());
  EXPECT_DOUBLE_EQ(out.twist.linear_x, 0.3);
}

TEST(Teleop, ButtonsOnlyNeededWhenConfigured) {
  TeleopConfig c;
  c.turn_left_button = c.turn_right_button = -1;
  Teleop teleop(c);
  // 4 axes and 1 button are enough without turn buttons.
  const TeleopOutput out = teleop.onJoy({0.0f, 1.0f, 0.0f, 0.0f}, {1}, 0.0);
  EXPECT_TRUE(out.refused.empty()) << out.refused;
  EXPECT_DOUBLE_EQ(out.twist.linear_x, 0.3);
}

TEST(Teleop, ValidationNamesTheParameter) {
  auto error = [](auto change) {
    TeleopConfig c;
    change(c);
    return validateTeleopConfig(c);
  };
  EXPECT_NE(error([](TeleopConfig& c) { c.enable_button = -2; }).find("'enable_button' is -2"), std::string::npos);
  EXPECT_NE(error([](TeleopConfig& c) { c.enable_turbo_button = 256; }).find("enable_turbo_button"), std::string::npos);
  EXPECT_NE(error([](TeleopConfig& c) { c.turn_left_button = -5; }).find("turn_left_button"), std::string::npos);
  EXPECT_NE(error([](TeleopConfig& c) { c.enable_button = -1; }).find("require_enable_button"), std::string::npos);
  EXPECT_NE(error([](TeleopConfig& c) { c.axis_linear["w"] = 2; }).find("'w'"), std::string::npos);
  EXPECT_NE(error([](TeleopConfig& c) { c.axis_linear["x"] = -3; }).find("axis_linear/x"), std::string::npos);
  EXPECT_NE(error([](TeleopConfig& c) { c.axis_angular["pitch"] = 4; }).find("scale_angular"), std::string::npos);
  EXPECT_NE(error([](TeleopConfig& c) { c.scale_linear["x"] = NAN; }).find("scale_linear/x"), std::string::npos);
  EXPECT_NE(error([](TeleopConfig& c) { c.scale_linear_turbo["z"] = 1.0; }).find("scale_linear_turbo"), std::string::npos);
  EXPECT_NE(error([](TeleopConfig& c) { c.scale_angular_turbo["yaw"] = INFINITY; }).find("scale_angular_turbo/yaw"), std::string::npos);
  EXPECT_NE(error([](TeleopConfig& c) { c.turn_speed = -1.0; }).find("turn_speed"), std::string::npos);
  EXPECT_NE(error([](TeleopConfig& c) { c.joy_timeout = 0.0; }).find("joy_timeout"), std::string::npos);
  EXPECT_NE(error([](TeleopConfig& c) { c.joy_timeout = NAN; }).find("(0, 60]"), std::string::npos);
  EXPECT_THROW(Teleop([] { TeleopConfig c; c.turn_speed = NAN; return c; }()), std::invalid_argument);
}
