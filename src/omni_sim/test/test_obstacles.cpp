// Obstacles in the Bullet world: validation, placement, contact with the robot and its count.
#include <gtest/gtest.h>

#include <cmath>

#include "omni_sim/obstacle.hpp"
#include "omni_sim/omni_physics.hpp"
#include "sim_test_model.hpp"

using namespace omni_sim;
using omni_sim::test::defaultModel;
using omni_sim::test::paperJointSpeeds;

namespace {

std::unique_ptr<OmniPhysics> makePhysics() {
  return std::make_unique<OmniPhysics>(defaultModel(), floorByName("carpet"), PhysicsParams{}, MotorParams{},
                                       DriverParams{});
}

Obstacle box(const std::string& name, double x, double y, double size = 0.2, double height = 0.3) {
  Obstacle o;
  o.name = name;
  o.x = x;
  o.y = y;
  o.size_x = o.size_y = size;
  o.height = height;
  return o;
}

// Drives the body twist for `seconds`, ramping it at 0.8 m/s² as the base controller would.
void drive(OmniPhysics& sim, double vx, double vy, double seconds) {
  const double dt = sim.stepSize();
  double ramp = 0.0;
  for (double t = 0; t < seconds - 1e-9; t += dt) {
    ramp = std::min(1.0, ramp + 0.8 * dt / std::max(1e-9, std::hypot(vx, vy)));
    sim.setWheelTargets(paperJointSpeeds(ramp * vx, ramp * vy, 0.0));
    sim.step();
  }
}

}  // namespace

TEST(Obstacle, PoseFootprintAndValidation) {
  Obstacle o = box("crate", 1.0, 2.0, 0.2);
  o.size_y = 0.1;
  o.yaw = M_PI / 2;  // its x side now runs along world y
  EXPECT_TRUE(validate(o).empty());
  EXPECT_TRUE(o.covers({1.04, 2.09}, 0.0));
  EXPECT_FALSE(o.covers({1.06, 2.0}, 0.0));
  o.vx = 0.1;
  o.since = 1.0;
  EXPECT_NEAR(o.centreAt(3.0).x(), 1.2, 1e-12);
  EXPECT_EQ(o.cornersAt(3.0).size(), 4u);

  Obstacle c = o;
  c.shape = Obstacle::Shape::Cylinder;
  EXPECT_TRUE(c.covers(c.centreAt(0.0) + Eigen::Vector2d(0.0, 0.099), 0.0));
  EXPECT_FALSE(c.covers(c.centreAt(0.0) + Eigen::Vector2d(0.072, 0.072), 0.0));

  EXPECT_EQ(obstacleShapeByName("cylinder"), Obstacle::Shape::Cylinder);
  EXPECT_THROW(obstacleShapeByName("sphere"), std::invalid_argument);
  Obstacle bad = o;
  bad.vx = 0.15;
  bad.vy = 0.15;
  EXPECT_NE(validate(bad).find("speed"), std::string::npos);
  bad = o;
  bad.height = 0.0;
  EXPECT_NE(validate(bad).find("height"), std::string::npos);
  bad = o;
  bad.rgb.x() = 1.5;
  EXPECT_NE(validate(bad).find("colour"), std::string::npos);
  bad = o;
  bad.size_x = std::nan("");
  EXPECT_NE(validate(bad).find("size_x"), std::string::npos);
  bad.name.clear();
  EXPECT_NE(validate(bad).find("name"), std::string::npos);
}

TEST(OmniPhysics, PlacesMovesAndRemovesObstaclesButNeverOverTheRobot) {
  auto sim = makePhysics();
  sim->reset(0.0, 1.2, 0.0);
  // The robot reaches 0.165 m from its centre (wheel tyres): a box whose near face is at
  // 0.15 m overlaps it, one at 0.20 m does not.
  const std::string refused = sim->placeObstacle(box("crate", 0.25, 1.2));
  EXPECT_NE(refused.find("overlap the robot"), std::string::npos) << refused;
  EXPECT_TRUE(sim->obstacles().empty());
  EXPECT_EQ(sim->placeObstacle(box("crate", 0.30, 1.2)), "");
  ASSERT_EQ(sim->obstacles().size(), 1u);
  // The same name moves and resizes it; onto the robot it is refused and stays put.
  EXPECT_EQ(sim->placeObstacle(box("crate", 0.0, 1.6, 0.3, 0.5)), "");
  ASSERT_EQ(sim->obstacles().size(), 1u);
  EXPECT_DOUBLE_EQ(sim->obstacles()[0].size_x, 0.3);
  EXPECT_NE(sim->placeObstacle(box("crate", 0.0, 1.3)), "");
  EXPECT_DOUBLE_EQ(sim->obstacles()[0].y, 1.6);
  Obstacle bad = box("", 1.0, 1.0);
  EXPECT_NE(sim->placeObstacle(bad), "");
  EXPECT_FALSE(sim->removeObstacle("nothing"));
  EXPECT_TRUE(sim->removeObstacle("crate"));
  EXPECT_TRUE(sim->obstacles().empty());
}

TEST(OmniPhysics, ABoxStopsTheRobotAndAPushCountsOnce) {
  for (double height : {0.3, 0.05}) {  // a crate, and one lower than the chassis (the tyres meet it)
    auto sim = makePhysics();
    sim->reset(0.0, 1.2, 0.0);
    ASSERT_EQ(sim->placeObstacle(box("crate", 0.5, 1.2, 0.2, height)), "");
    drive(*sim, 0.2, 0.0, 4.0);  // 0.7 m of travel asked, into the face at x = 0.4
    const double x = sim->groundTruth().pose.translation().x();
    // Stopped by the face: the tyres reach 0.165 m ahead of the centre.
    EXPECT_LE(x, 0.4 - 0.165 + 0.005) << "height " << height;
    EXPECT_GE(x, 0.4 - 0.165 - 0.02) << "height " << height;
    EXPECT_EQ(sim->collisionCount(), 1u) << "height " << height;
    // Backing off and pushing again is a second contact.
    drive(*sim, -0.2, 0.0, 1.0);
    drive(*sim, 0.2, 0.0, 2.0);
    EXPECT_EQ(sim->collisionCount(), 2u) << "height " << height;
  }
}

TEST(OmniPhysics, AMovingObstacleWalksThroughAndPushesTheRobot) {
  auto sim = makePhysics();
  sim->reset(0.0, 1.2, 0.0);
  Obstacle walker = box("walker", -0.73, 1.2, 0.3, 1.0);
  walker.shape = Obstacle::Shape::Cylinder;
  walker.vx = 0.2;
  ASSERT_EQ(sim->placeObstacle(walker), "");
  // The robot holds still. At 2 s the walker's edge is at -0.18 m, 0.015 m short of the tyre.
  drive(*sim, 0.0, 0.0, 2.0);
  EXPECT_EQ(sim->collisionCount(), 0u);
  EXPECT_NEAR(sim->obstacles()[0].centreAt(sim->time()).x(), -0.33, 1e-9);
  drive(*sim, 0.0, 0.0, 1.0);
  EXPECT_EQ(sim->collisionCount(), 1u);
  // Pushed ahead of the walker from 2.075 s on: 0.2 m/s for 0.925 s is 0.185 m.
  EXPECT_GT(sim->groundTruth().pose.translation().x(), 0.15);
}

TEST(OmniPhysics, RunsWithObstaclesRepeatBitForBit) {
  double x[2], y[2];
  for (int run = 0; run < 2; ++run) {
    auto sim = makePhysics();
    sim->reset(0.0, 1.2, 0.0);
    ASSERT_EQ(sim->placeObstacle(box("crate", 0.5, 1.25, 0.2, 0.3)), "");
    drive(*sim, 0.2, 0.0, 3.0);
    x[run] = sim->groundTruth().pose.translation().x();
    y[run] = sim->groundTruth().pose.translation().y();
  }
  EXPECT_EQ(x[0], x[1]);
  EXPECT_EQ(y[0], y[1]);
}
