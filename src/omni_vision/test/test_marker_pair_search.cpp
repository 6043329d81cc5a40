// The marker pair among blobs: found and ordered by the nominal hues; no pair, one ball, two
// pairs and two balls of one hue are refused with the reason.
#include <gtest/gtest.h>

#include "colour_scene.hpp"
#include "omni_vision/marker_pair_search.hpp"

using namespace omni_vision;
using namespace colour_scene;

namespace {

PairSearch search(const std::vector<Ball>& balls, const MarkerHues& nominal = {}, double noise = 0.0) {
  const CameraModel cam = seedCamera();
  return findMarkerPair(findColourBlobs(frame(cam, balls, noise), cam, layout()), layout(), nominal);
}

}  // namespace

TEST(MarkerPairSearch, FindsThePairAndWhichIsTheCentre) {
  const CameraModel cam = seedCamera();
  const Eigen::Vector3d cyan(0.0, 0.7, 1.0), lime(0.45, 0.9, 0.0);
  auto balls = robot(-0.3, 2.4, 2.0, cyan, lime);
  // A distractor of each colour on the floor, far from the robot.
  balls.push_back({Eigen::Vector3d(0.4, 1.5, 0.02), cyan});
  balls.push_back({Eigen::Vector3d(0.5, 2.8, 0.02), lime});
  const std::vector<ColourBlob> blobs = findColourBlobs(frame(cam, balls, 2.0), cam, layout());
  const PairSearch p = findMarkerPair(blobs, layout(), MarkerHues{});
  ASSERT_TRUE(p.found) << p.reason;
  EXPECT_EQ(p.ball_like, 4);
  EXPECT_LT(cv::norm(blobs[p.centre].centroid - cam.worldToPixel(balls[0].centre)), 0.6);
  EXPECT_LT(cv::norm(blobs[p.heading].centroid - cam.worldToPixel(balls[1].centre)), 0.6);
  EXPECT_NEAR(p.spacing, 0.12, 0.005);
  // Nominal colours the other way round: so is the answer.
  const PairSearch swapped = findMarkerPair(blobs, layout(), MarkerHues{127.5, 228.0});
  ASSERT_TRUE(swapped.found);
  EXPECT_EQ(swapped.centre, p.heading);
  EXPECT_EQ(swapped.heading, p.centre);
}

TEST(MarkerPairSearch, RefusesWithTheReason) {
  EXPECT_EQ(search({}).reason, "no saturated round blob of a ball's size in view");
  EXPECT_EQ(search({{Eigen::Vector3d(0.0, 2.0, 0.2), kBlue}}).reason.rfind("only one saturated round blob", 0), 0u);
  // Two balls 0.3 m apart.
  const PairSearch far = search({{Eigen::Vector3d(0.0, 2.0, 0.2), kBlue}, {Eigen::Vector3d(0.3, 2.0, 0.2), kGreen}});
  EXPECT_FALSE(far.found);
  EXPECT_EQ(far.reason.rfind("no pair at the right spacing", 0), 0u) << far.reason;
  const std::size_t is = far.reason.rfind(" is ");
  ASSERT_NE(is, std::string::npos);
  EXPECT_NEAR(std::stod(far.reason.substr(is + 4)), 0.3, 0.005) << far.reason;
  // Two robots' balls.
  auto two = robot(-0.4, 2.0, 0.0, kBlue, kGreen);
  for (const Ball& b : robot(0.4, 1.6, 1.0, kBlue, kGreen)) two.push_back(b);
  const PairSearch ambiguous = search(two, {}, 2.0);
  EXPECT_FALSE(ambiguous.found);
  EXPECT_EQ(ambiguous.reason.rfind("two candidate pairs", 0), 0u) << ambiguous.reason;
  EXPECT_EQ(ambiguous.pairs.size(), 2u);
  // One green ball at the spacing from the blue on either side.
  auto three = robot(0.0, 2.0, 0.0, kBlue, kGreen);
  three.push_back({Eigen::Vector3d(-0.12, 2.0, 0.2), kGreen});
  EXPECT_EQ(search(three).reason.rfind("two candidate pairs", 0), 0u);
  // Both balls of one hue: the tracker could not tell them apart.
  const PairSearch same = search(robot(0.0, 2.0, 0.0, kBlue, Eigen::Vector3d(0.0, 0.25, 1.0)));
  EXPECT_FALSE(same.found);
  EXPECT_NE(same.reason.find("hues closer than"), std::string::npos) << same.reason;
}

TEST(MarkerPairSearch, HueOfRgbIsTheTrackersHue) {
  EXPECT_NEAR(hueOfRgb(kBlue), 228.0, 0.1);
  // As 8-bit pixels: 0.1 of 255 is 26.
  EXPECT_NEAR(hueOfRgb(kGreen), 127.65, 0.01);
  EXPECT_NEAR(hueOfRgb(Eigen::Vector3d(1.0, 0.0, 0.1)), 353.88, 0.01);
}
