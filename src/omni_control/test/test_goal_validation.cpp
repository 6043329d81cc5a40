#include <gtest/gtest.h>

#include <cmath>

#include "omni_control/command_mux.hpp"
#include "omni_control/goal_validation.hpp"

using namespace omni_control;

TEST(GoalValidation, DefaultWorkspaceAcceptsInsideRefusesOutside) {
  const Workspace ws = Workspace::rectangle(-0.7, 0.7, 1.0, 3.0);
  EXPECT_EQ(checkGoal({0.4, 2.0, 0.0}, ws), "");
  EXPECT_EQ(checkGoal({0.7, 3.0, 1.0}, ws), "");  // the corner belongs to it
  const std::string far = checkGoal({1.0, 2.0, 0.0}, ws);
  EXPECT_NE(far.find("outside the workspace, 0.300 m beyond"), std::string::npos) << far;
  EXPECT_NE(checkGoal({0.0, 0.5, 0.0}, ws).find("outside"), std::string::npos);
  EXPECT_NE(checkGoal({NAN, 2.0, 0.0}, ws).find("non-finite"), std::string::npos);
  EXPECT_NE(checkGoal({0.0, 2.0, INFINITY}, ws).find("non-finite"), std::string::npos);
  EXPECT_NE(checkGoal({0.0, 2.0, 0.0}, Workspace{}).find("no workspace"), std::string::npos);
}

TEST(GoalValidation, MarginKeepsTheRobotAwayFromTheEdge) {
  const Workspace ws = Workspace::rectangle(-0.7, 0.7, 1.0, 3.0, 0.1);
  EXPECT_EQ(checkGoal({0.59, 2.0, 0.0}, ws), "");
  const std::string near = checkGoal({0.65, 2.0, 0.0}, ws);
  EXPECT_NE(near.find("0.050 m from the workspace's edge; the margin is 0.100 m"), std::string::npos) << near;
  EXPECT_NEAR(ws.signedDistance({0.0, 2.0}), 0.7, 1e-12);
  EXPECT_NEAR(ws.signedDistance({0.0, 0.0}), -1.0, 1e-12);
}

TEST(GoalValidation, ConcavePolygon) {
  // An L shape: the notch is outside although inside the bounding box.
  const Workspace ws({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  EXPECT_TRUE(ws.contains({0.5, 1.5}));
  EXPECT_TRUE(ws.contains({1.5, 0.5}));
  EXPECT_FALSE(ws.contains({1.5, 1.5}));
  EXPECT_THROW(Workspace({{0, 0}, {1, 1}}), std::invalid_argument);
  EXPECT_THROW(Workspace({{0, 0}, {1, 1}, {2, 2}}), std::invalid_argument);  // no area
  EXPECT_THROW(Workspace({{0, 0}, {1, NAN}, {0, 1}}), std::invalid_argument);
  EXPECT_THROW(Workspace({{0, 0}, {1, 0}, {0, 1}}, -0.1), std::invalid_argument);
}

TEST(GoalValidation, QuaternionMustBeAUnitTurnAboutZ) {
  std::string why;
  auto pose = poseFromQuaternion(0.1, 2.0, 0.0, 0.0, 0.0, std::sin(0.4), std::cos(0.4), why);
  ASSERT_TRUE(pose);
  EXPECT_NEAR(pose->yaw, 0.8, 1e-12);
  EXPECT_FALSE(poseFromQuaternion(0.1, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, why));  // rviz's "unset" quaternion
  EXPECT_NE(why.find("length 0.0000"), std::string::npos) << why;
  EXPECT_FALSE(poseFromQuaternion(0.1, NAN, 0.0, 0.0, 0.0, 0.0, 1.0, why));
  EXPECT_NE(why.find("non-finite"), std::string::npos);
  EXPECT_FALSE(poseFromQuaternion(0.1, 2.0, 0.0, std::sin(0.2), 0.0, 0.0, std::cos(0.2), why));
  EXPECT_NE(why.find("tilted 22.9 deg"), std::string::npos) << why;
}

// ---- command mux ----

TEST(CommandMux, TeleopOutranksTheFollowerAndEachTimesOut) {
  CommandMux mux({{"follower", 10, 0.25}, {"teleop", 100, 0.5}});
  const std::size_t follower = *mux.indexOf("follower"), teleop = *mux.indexOf("teleop");
  EXPECT_FALSE(mux.update(0.0));  // idle: silent
  mux.command(follower, {0.1, 0.0, 0.0}, 0.0);
  EXPECT_NEAR(mux.update(0.0)->vx, 0.1, 0.0);
  mux.command(teleop, {0.0, 0.3, 0.0}, 0.01);
  mux.command(follower, {0.1, 0.0, 0.0}, 0.02);
  EXPECT_NEAR(mux.update(0.02)->vy, 0.3, 0.0);  // teleop wins though older
  EXPECT_FALSE(mux.update(0.04));               // and is passed on once, not repeated
  EXPECT_EQ(*mux.active(0.02), teleop);
  // Teleop silent for longer than its 0.5 s: the follower (still fresh) takes over.
  mux.command(follower, {0.1, 0.0, 0.0}, 0.5);
  EXPECT_EQ(*mux.active(0.5), teleop);
  EXPECT_EQ(*mux.active(0.52), follower);
  EXPECT_NEAR(mux.update(0.52)->vx, 0.1, 0.0);
  // Both quiet: exactly one zero, then nothing.
  const auto zero = mux.update(0.8);
  ASSERT_TRUE(zero);
  EXPECT_EQ(zero->vx, 0.0);
  EXPECT_EQ(zero->vy, 0.0);
  EXPECT_EQ(zero->wz, 0.0);
  EXPECT_FALSE(mux.update(0.82));
  EXPECT_FALSE(mux.update(5.0));
}

TEST(CommandMux, ReleaseAndBadCommands) {
  CommandMux mux({{"follower", 10, 0.25}, {"teleop", 100, 0.5}});
  EXPECT_FALSE(mux.command(0, {NAN, 0.0, 0.0}, 0.0));
  EXPECT_FALSE(mux.command(0, {0.0, 0.0, INFINITY}, 0.0));
  EXPECT_FALSE(mux.command(7, {0.1, 0.0, 0.0}, 0.0));
  EXPECT_FALSE(mux.update(0.0));  // nothing reached the output
  mux.command(0, {0.2, 0.0, 0.0}, 1.0);
  EXPECT_TRUE(mux.update(1.0));
  mux.release(0);
  const auto zero = mux.update(1.01);
  ASSERT_TRUE(zero);
  EXPECT_EQ(zero->vx, 0.0);
  EXPECT_FALSE(mux.update(1.02));
  // A stamp from the future (clock went back) does not count.
  mux.command(0, {0.2, 0.0, 0.0}, 9.0);
  EXPECT_FALSE(mux.active(2.0));
  EXPECT_THROW(CommandMux({{"a", 1, 0.5}, {"a", 2, 0.5}}), std::invalid_argument);
  EXPECT_THROW(CommandMux({{"", 1, 0.5}}), std::invalid_argument);
  EXPECT_THROW(CommandMux({{"a", 1, 0.0}}), std::invalid_argument);
}

namespace {
using Poly = std::vector<Eigen::Vector2d>;
Poly square(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }
bool hasVertex(const Poly& p, const Eigen::Vector2d& v) {
  for (const auto& q : p)
    if ((q - v).norm() < 1e-9) return true;
  return false;
}
}  // namespace

TEST(Polygons, AreaAndConvexity) {
  EXPECT_NEAR(twiceSignedArea(square(0, 0, 2, 1)), 4.0, 1e-12);
  Poly cw = square(0, 0, 2, 1);
  std::reverse(cw.begin(), cw.end());
  EXPECT_NEAR(twiceSignedArea(cw), -4.0, 1e-12);
  EXPECT_TRUE(isConvex(square(0, 0, 2, 1)));
  EXPECT_TRUE(isConvex(cw));
  EXPECT_TRUE(isConvex({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {0, 1}}));  // a collinear vertex
  EXPECT_FALSE(isConvex({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}));  // L shape
  EXPECT_FALSE(isConvex({{0, 0}, {1, 0}}));
  EXPECT_FALSE(isConvex({{0, 0}, {1, 0}, {1, NAN}}));
  // A pentagram turns the same way at every vertex but twice around: not convex.
  Poly star;
  for (int i = 0; i < 5; ++i) star.emplace_back(std::cos(i * 4 * M_PI / 5), std::sin(i * 4 * M_PI / 5));
  EXPECT_FALSE(isConvex(star));
}

TEST(Polygons, SutherlandHodgmanClipping) {
  // Overlapping squares: the overlap, counter-clockwise.
  const Poly a = square(0, 0, 2, 2), b = square(1, 1, 3, 3);
  const Poly ab = clipToConvex(a, b);
  ASSERT_EQ(ab.size(), 4u);
  EXPECT_NEAR(twiceSignedArea(ab), 2.0, 1e-12);
  for (const Eigen::Vector2d& v : square(1, 1, 2, 2)) EXPECT_TRUE(hasVertex(ab, v)) << v.transpose();
  // The clip's orientation does not matter.
  Poly b_cw = b;
  std::reverse(b_cw.begin(), b_cw.end());
  EXPECT_NEAR(twiceSignedArea(clipToConvex(a, b_cw)), 2.0, 1e-12);
  // Inside entirely: itself; around entirely: the subject; apart or only touching: empty.
  EXPECT_NEAR(twiceSignedArea(clipToConvex(square(0.5, 0.5, 1, 1), a)), 0.5, 1e-12);
  EXPECT_NEAR(twiceSignedArea(clipToConvex(a, square(-1, -1, 5, 5))), 8.0, 1e-12);
  EXPECT_TRUE(clipToConvex(a, square(3, 3, 4, 4)).empty());
  EXPECT_TRUE(clipToConvex(a, square(2, 0, 3, 2)).empty());
  // A concave subject (L) by a convex clip: the clip keeps the notch out.
  const Poly l = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_NEAR(twiceSignedArea(clipToConvex(l, square(0.5, 0.5, 2, 2))), 2.0 * 1.25, 1e-12);
  // The seed case: the workspace inside a trapezoid footprint is the workspace; a footprint
  // cutting its far corners takes them off.
  const Poly ws = square(-0.7, 1.0, 0.7, 3.0);
  const Poly trapezoid = {{-0.9, 0.8}, {0.9, 0.8}, {1.6, 3.5}, {-1.6, 3.5}};
  EXPECT_NEAR(twiceSignedArea(clipToConvex(ws, trapezoid)), twiceSignedArea(ws), 1e-12);
  const Poly narrow = {{-0.5, 0.5}, {0.5, 0.5}, {1.0, 3.5}, {-1.0, 3.5}};
  const Poly cut = clipToConvex(ws, narrow);
  EXPECT_EQ(cut.size(), 6u);
  EXPECT_TRUE(hasVertex(cut, {0.7, 3.0}));
  EXPECT_FALSE(hasVertex(cut, {0.7, 1.0}));
  EXPECT_TRUE(hasVertex(cut, {0.5 + 0.5 * 0.5 / 3.0, 1.0}));  // the edge x = 0.5 + (y - 0.5) / 6
}

TEST(GoalArea, WorkspaceAloneWithoutAFootprint) {
  const GoalArea area(Workspace::rectangle(-0.7, 0.7, 1.0, 3.0));
  EXPECT_FALSE(area.hasFootprint());
  EXPECT_NEAR(twiceSignedArea(area.allowed()), 2.8 * 2.0, 1e-12);
  EXPECT_EQ(area.check({0.69, 2.9, 0.0}), "");
  EXPECT_NE(area.check({0.8, 2.0, 0.0}).find("outside the workspace"), std::string::npos);
}

TEST(GoalArea, FootprintCutsTheWorkspaceAndRejectsWithAReason) {
  GoalArea area(Workspace::rectangle(-0.7, 0.7, 1.0, 3.0, 0.02));
  // The camera sees x in [-0.5, 0.5] only, over y in [0.8, 4].
  ASSERT_EQ(area.setFootprint(square(-0.5, 0.8, 0.5, 4.0)), "");
  EXPECT_TRUE(area.hasFootprint());
  EXPECT_NEAR(twiceSignedArea(area.allowed()), 2.0 * 1.0 * 2.0, 1e-12);
  EXPECT_EQ(area.check({0.3, 2.2, 0.0}), "");
  const std::string out = area.check({0.6, 2.0, 0.0});
  EXPECT_NE(out.find("outside the camera's view, 0.100 m beyond the edge of its floor footprint"), std::string::npos)
      << out;
  const std::string near = area.check({0.49, 2.0, 0.0});
  EXPECT_NE(near.find("0.010 m from the edge of the camera's floor footprint; the margin is 0.020 m"),
            std::string::npos) << near;
  // The workspace's own reasons come first.
  EXPECT_NE(area.check({2.0, 2.0, 0.0}).find("outside the workspace"), std::string::npos);
  // No overlap: nothing is allowed.
  ASSERT_EQ(area.setFootprint(square(1.0, 0.0, 2.0, 1.0)), "");
  EXPECT_TRUE(area.allowed().empty());
  EXPECT_NE(area.check({0.0, 2.0, 0.0}).find("does not overlap the workspace"), std::string::npos);
  // Refused footprints leave the area as it was.
  ASSERT_EQ(area.setFootprint(square(-0.5, 0.8, 0.5, 4.0)), "");
  EXPECT_NE(area.setFootprint({{0, 0}, {1, 1}}).find("refused"), std::string::npos);
  EXPECT_NE(area.setFootprint({{0, 0}, {1, NAN}, {0, 1}}).find("refused"), std::string::npos);
  EXPECT_EQ(area.check({0.3, 2.2, 0.0}), "");
  area.clearFootprint();
  EXPECT_EQ(area.check({0.6, 2.0, 0.0}), "");
}

TEST(GoalArea, ConcaveFootprintOrWorkspace) {
  const Poly l = {{-1, 0}, {1, 0}, {1, 2}, {0, 2}, {0, 1}, {-1, 1}};  // L-shaped footprint
  GoalArea area(Workspace::rectangle(-0.7, 0.7, 0.5, 1.5));
  ASSERT_EQ(area.setFootprint(l), "");  // clipped by the convex workspace instead
  EXPECT_NEAR(twiceSignedArea(area.allowed()), 2.0 * (0.7 * 0.5 + 0.7 * 1.0), 1e-12);
  EXPECT_NE(area.check({-0.3, 1.3, 0.0}).find("outside the camera's view"), std::string::npos);
  GoalArea concave(Workspace({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}));
  EXPECT_NE(concave.setFootprint(l).find("neither it nor the workspace is convex"), std::string::npos);
  EXPECT_EQ(concave.setFootprint(square(0.5, 0.5, 3, 3)), "");
  EXPECT_NEAR(twiceSignedArea(concave.allowed()), 2.0 * 1.25, 1e-12);
}
