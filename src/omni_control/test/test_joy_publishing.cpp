#include <gtest/gtest.h>

#include <cmath>

#include "omni_control/joy_publishing.hpp"

using namespace omni_control;

namespace {
const JsEvent kAxisMove{0, -32767, JsEvent::kAxis, 1};
const JsEvent kButtonPress{0, 1, JsEvent::kButton, 0};
const JsEvent kInitButton{0, 1, JsEvent::kButton | JsEvent::kInit, 0};
}  // namespace

TEST(JoyPublishTiming, ButtonEventsGoOutAtOnceAxisEventsAreCoalesced) {
  JoyPublishTiming timing(0.001, 0.0);
  timing.reset(10.0);
  EXPECT_FALSE(timing.due(100.0));  // no autorepeat, nothing pending: never
  EXPECT_TRUE(std::isinf(timing.nextDue()));
  EXPECT_TRUE(timing.onEvent(kButtonPress, 10.0));

  // Axis events within the window make one message at its end; the window opens with the
  // first event and is not pushed back by later ones.
  EXPECT_FALSE(timing.onEvent(kAxisMove, 11.0000));
  EXPECT_FALSE(timing.onEvent(kAxisMove, 11.0006));
  EXPECT_TRUE(timing.pending());
  EXPECT_DOUBLE_EQ(timing.nextDue(), 11.001);
  EXPECT_FALSE(timing.due(11.0009));
  EXPECT_TRUE(timing.due(11.001001));  // (not at the edge: rounding)
  timing.published(11.0010);
  EXPECT_FALSE(timing.pending());
  EXPECT_FALSE(timing.due(11.5));
}

TEST(JoyPublishTiming, InitialStateBurstIsCoalescedUnknownTypesIgnored) {
  JoyPublishTiming timing(0.02, 0.0);
  timing.reset(0.0);
  // The kernel's initial-state events, buttons included, wait for the rest of the burst.
  EXPECT_FALSE(timing.onEvent(kInitButton, 1.0));
  EXPECT_FALSE(timing.onEvent({0, 0, JsEvent::kAxis | JsEvent::kInit, 3}, 1.005));
  EXPECT_FALSE(timing.due(1.019));
  EXPECT_TRUE(timing.due(1.020001));
  timing.published(1.02);
  EXPECT_FALSE(timing.onEvent({0, 5, 0x10, 0}, 2.0));
  EXPECT_FALSE(timing.pending());
}

TEST(JoyPublishTiming, AutorepeatRepublishesAfterSilence) {
  JoyPublishTiming timing(0.001, 20.0);
  timing.reset(5.0);  // counts from the connection
  EXPECT_FALSE(timing.due(5.049));
  EXPECT_TRUE(timing.due(5.050001));
  timing.published(5.05);
  EXPECT_DOUBLE_EQ(timing.nextDue(), 5.10);
  // Any publication restarts the period, as a fresh message is as good as a repeat.
  EXPECT_TRUE(timing.onEvent(kButtonPress, 5.07));
  timing.published(5.07);
  EXPECT_FALSE(timing.due(5.119));
  EXPECT_TRUE(timing.due(5.120001));
  // A pending coalesce window comes first.
  EXPECT_FALSE(timing.onEvent(kAxisMove, 5.08));
  EXPECT_DOUBLE_EQ(timing.nextDue(), 5.081);
  // A clock that jumped back (a restarted simulation) does not hold publications back.
  timing.published(5.081);
  EXPECT_TRUE(timing.due(1.0));
}

TEST(JoyPublishTiming, ZeroCoalesceIntervalPublishesAxisEventsAtOnce) {
  JoyPublishTiming timing(0.0, 0.0);
  timing.reset(0.0);
  EXPECT_FALSE(timing.onEvent(kAxisMove, 3.0));
  EXPECT_TRUE(timing.due(3.0));
}

TEST(JoyPublishTiming, Validation) {
  EXPECT_TRUE(validateJoyTiming(0.001, 20.0).empty());
  EXPECT_TRUE(validateJoyTiming(0.0, 1000.0).empty());
  EXPECT_NE(validateJoyTiming(-0.1, 0.0).find("coalesce_interval"), std::string::npos);
  EXPECT_NE(validateJoyTiming(0.001, -1.0).find("autorepeat_rate"), std::string::npos);
  EXPECT_NE(validateJoyTiming(0.001, NAN).find("autorepeat_rate"), std::string::npos);
  // 2000 Hz repeats with a 1 ms coalesce window are meaningless (joy warns about it).
  EXPECT_NE(validateJoyTiming(0.001, 2000.0).find("1/coalesce_interval"), std::string::npos);
  EXPECT_THROW(JoyPublishTiming(0.1, 20.0), std::invalid_argument);
}

TEST(ApplyAsJoyNode, InitialAxisValuesAreNotTrusted) {
  JoyState state(0.05);
  // As joy with default_trig_val=false: an initial axis event adds the axis at 0.
  applyAsJoyNode(state, {0, -32767, JsEvent::kAxis | JsEvent::kInit, 2});
  ASSERT_EQ(state.axes().size(), 3u);
  EXPECT_EQ(state.axes()[2], 0.0f);
  // Moving it sets it; a later initial event (a kernel resync) leaves it alone.
  EXPECT_TRUE(applyAsJoyNode(state, {0, -32767, JsEvent::kAxis, 2}));
  EXPECT_FLOAT_EQ(state.axes()[2], 1.0f);
  EXPECT_FALSE(applyAsJoyNode(state, {0, 0, JsEvent::kAxis | JsEvent::kInit, 2}));
  EXPECT_FLOAT_EQ(state.axes()[2], 1.0f);
  // Initial button values are trusted, as joy does.
  applyAsJoyNode(state, {0, 1, JsEvent::kButton | JsEvent::kInit, 3});
  ASSERT_EQ(state.buttons().size(), 4u);
  EXPECT_EQ(state.buttons()[3], 1);
}
