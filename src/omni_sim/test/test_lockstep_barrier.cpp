#include <gtest/gtest.h>

#include "omni_sim/lockstep_barrier.hpp"

using namespace omni_sim;

TEST(LockstepBarrier, NoClientsHoldNothing) {
  LockstepBarrier b;
  EXPECT_FALSE(b.blocking(1.0));
  EXPECT_FALSE(b.wouldHold(1.0));
}

TEST(LockstepBarrier, AClientHoldsTimeAfterItsUntil) {
  LockstepBarrier b;
  b.sync("/follower", 0.02, 0, "/control_manager", 0.0);
  EXPECT_FALSE(b.blocking(0.018));
  EXPECT_FALSE(b.blocking(0.02));           // its own until passes
  EXPECT_FALSE(b.blocking(0.02 + 5e-7));    // within a stamp's rounding
  ASSERT_TRUE(b.blocking(0.022));
  EXPECT_EQ(*b.blocking(0.022), "/follower");
  EXPECT_TRUE(b.wouldHold(0.022));
  EXPECT_FALSE(b.wouldHold(0.02));
  b.sync("/follower", 0.04, 0, "/control_manager", 0.1);
  EXPECT_FALSE(b.blocking(0.022));
  EXPECT_EQ(b.find("/follower")->heard, 0.1);
}

TEST(LockstepBarrier, InputsInFlightHoldUntilReceived) {
  LockstepBarrier b;
  b.sync("/follower", 1.0, 2, "/control_manager", 0.0);
  ASSERT_TRUE(b.blocking(0.5));
  b.input("/control_manager");
  EXPECT_TRUE(b.blocking(0.5));
  b.input("/control_manager");
  EXPECT_FALSE(b.blocking(0.5));
  EXPECT_EQ(b.receivedFrom("/control_manager"), 2u);
  EXPECT_EQ(b.receivedFrom("/nobody"), 0u);
  // Inputs from another caller id do not count.
  b.sync("/follower", 1.0, 3, "/control_manager", 0.0);
  b.input("/teleop");
  EXPECT_TRUE(b.blocking(0.5));
}

TEST(LockstepBarrier, ClientsOfOneProcessAddTheirInputs) {
  LockstepBarrier b;
  b.sync("/follower", 1.0, 2, "/manager", 0.0);
  b.sync("/teleop", 1.0, 1, "/manager", 0.0);
  EXPECT_EQ(b.publishedBy("/manager"), 3u);
  b.input("/manager");
  b.input("/manager");
  EXPECT_TRUE(b.blocking(0.5));
  b.input("/manager");
  EXPECT_FALSE(b.blocking(0.5));
}

TEST(LockstepBarrier, EmptyPublisherIsTheClientItself) {
  LockstepBarrier b;
  b.sync("/camera", 1.0, 1, "", 0.0);
  EXPECT_EQ(b.find("/camera")->publisher, "/camera");
  b.input("/camera");
  EXPECT_FALSE(b.blocking(0.5));
}

TEST(LockstepBarrier, TheFirstBlockingClientByNameIsReported) {
  LockstepBarrier b;
  b.sync("/sim_camera", 0.01, 0, "/camera_manager", 0.0);
  b.sync("/follower", 0.01, 0, "/control_manager", 0.0);
  EXPECT_EQ(*b.blocking(0.1), "/follower");
  b.drop("/follower");
  EXPECT_EQ(*b.blocking(0.1), "/sim_camera");
  EXPECT_FALSE(b.has("/follower"));
}

TEST(LockstepBarrier, DroppingAPublisherDropsEachOfItsClients) {
  LockstepBarrier b;
  b.sync("/sim_camera", 0.01, 0, "/camera_manager", 0.0);
  b.sync("/tracker", 0.01, 0, "/camera_manager", 0.0);
  b.sync("/follower", 0.5, 0, "/control_manager", 0.0);
  const std::vector<std::string> dropped = b.dropPublisher("/camera_manager");
  EXPECT_EQ(dropped, (std::vector<std::string>{"/sim_camera", "/tracker"}));
  EXPECT_FALSE(b.blocking(0.1));
  EXPECT_EQ(*b.blocking(0.6), "/follower");
  EXPECT_TRUE(b.dropPublisher("/camera_manager").empty());
  // A client that comes back is waited for again.
  b.sync("/sim_camera", 0.2, 0, "/camera_manager", 1.0);
  EXPECT_EQ(*b.blocking(0.3), "/sim_camera");
}

TEST(LockstepBarrier, WaitsAddUpPerClient) {
  LockstepBarrier b;
  b.sync("/follower", 0.0, 0, "", 0.0);
  b.addWait("/follower", 0.25);
  b.addWait("/follower", 0.5);
  b.addWait("/gone", 1.0);  // dropped meanwhile: nothing to add to
  EXPECT_DOUBLE_EQ(b.find("/follower")->waited, 0.75);
  EXPECT_EQ(b.find("/gone"), nullptr);
}
