#include <gtest/gtest.h>

#include <cstring>

#include "omni_control/joystick.hpp"

using namespace omni_control;

namespace {
std::vector<std::uint8_t> record(std::uint32_t t, std::int16_t value, std::uint8_t type, std::uint8_t number) {
  std::vector<std::uint8_t> r(8);
  const std::uint16_t v = static_cast<std::uint16_t>(value);
  r[0] = t & 0xff; r[1] = (t >> 8) & 0xff; r[2] = (t >> 16) & 0xff; r[3] = (t >> 24) & 0xff;
  r[4] = v & 0xff; r[5] = (v >> 8) & 0xff; r[6] = type; r[7] = number;
  return r;
}
}  // namespace

TEST(JsEventParser, DecodesRecordsAcrossShortReads) {
  std::vector<std::uint8_t> stream;
  for (const auto& r : {record(1000, -32767, JsEvent::kAxis, 1), record(1010, 1, JsEvent::kButton, 3),
                        record(1020, 12345, JsEvent::kAxis | JsEvent::kInit, 0)})
    stream.insert(stream.end(), r.begin(), r.end());
  JsEventParser parser;
  std::vector<JsEvent> all;
  // Feed 3 bytes at a time: records straddle the reads.
  for (std::size_t i = 0; i < stream.size(); i += 3) {
    const auto got = parser.feed(stream.data() + i, std::min<std::size_t>(3, stream.size() - i));
    all.insert(all.end(), got.begin(), got.end());
  }
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].time_ms, 1000u);
  EXPECT_EQ(all[0].value, -32767);
  EXPECT_EQ(all[0].type, JsEvent::kAxis);
  EXPECT_EQ(all[0].number, 1);
  EXPECT_EQ(all[1].type, JsEvent::kButton);
  EXPECT_EQ(all[1].number, 3);
  EXPECT_EQ(all[2].type, JsEvent::kAxis | JsEvent::kInit);
  EXPECT_EQ(all[2].value, 12345);
  EXPECT_EQ(parser.pending(), 0u);
  // A half record waits for the rest.
  const auto half = record(5, 7, JsEvent::kButton, 0);
  EXPECT_TRUE(parser.feed(half.data(), 5).empty());
  EXPECT_EQ(parser.pending(), 5u);
  EXPECT_EQ(parser.feed(half.data() + 5, 3).size(), 1u);
}

TEST(JoyState, JoyNodeAxisConventionAndDeadzone) {
  JoyState joy(0.1);
  // Full deflection reads ±1 with the sign flipped: kernel "up" (negative) is +1.
  EXPECT_NEAR(joy.scaleAxis(-32767), 1.0, 1e-9);
  EXPECT_NEAR(joy.scaleAxis(32767), -1.0, 1e-9);
  EXPECT_NEAR(joy.scaleAxis(-32768), 1.0, 1e-9);  // clamped
  // Inside the deadzone: 0; just past it: small, continuous.
  EXPECT_EQ(joy.scaleAxis(3000), 0.0);
  EXPECT_NEAR(joy.scaleAxis(-3277 - 2949), 2949.0 / (32767.0 - 3276.7), 1e-3);
  EXPECT_THROW(JoyState(1.0), std::invalid_argument);
  EXPECT_THROW(JoyState(-0.1), std::invalid_argument);
  EXPECT_NE(validateDeadzone(2.0).find("deadzone"), std::string::npos);
}

TEST(JoyState, ButtonsAreZeroOrOneAndArraysGrow) {
  JoyState joy;
  EXPECT_TRUE(joy.apply({0, 1, JsEvent::kButton | JsEvent::kInit, 4}));
  ASSERT_EQ(joy.buttons().size(), 5u);
  EXPECT_EQ(joy.buttons()[4], 1);
  EXPECT_FALSE(joy.apply({0, 1, JsEvent::kButton, 4}));  // no change
  EXPECT_TRUE(joy.apply({0, 0, JsEvent::kButton, 4}));
  EXPECT_EQ(joy.buttons()[4], 0);
  EXPECT_TRUE(joy.apply({0, -32767, JsEvent::kAxis, 2}));
  ASSERT_EQ(joy.axes().size(), 3u);
  EXPECT_NEAR(joy.axes()[2], 1.0f, 1e-6);
  EXPECT_FALSE(joy.apply({0, 5, 0x10, 0}));  // an unknown type is ignored
}
