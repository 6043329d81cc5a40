// Saturated blobs: one blob a ball, of its hue, where the camera puts it; balls of two colours
// side by side stay two; shapes and sizes that are no marker ball are told.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "colour_scene.hpp"
#include "omni_vision/colour_blobs.hpp"

using namespace omni_vision;
using namespace colour_scene;

namespace {

const ColourBlob* nearest(const std::vector<ColourBlob>& blobs, const cv::Point2d& p) {
  const ColourBlob* best = nullptr;
  for (const ColourBlob& b : blobs)
    if (!best || cv::norm(b.centroid - p) < cv::norm(best->centroid - p)) best = &b;
  return best;
}

}  // namespace

TEST(ColourBlobs, EachBallIsOneBlobOfItsHue) {
  const CameraModel cam = seedCamera();
  for (double noise : {0.0, 3.0}) {
    const auto balls = robot(0.2, 2.0, 0.5, Eigen::Vector3d(0.0, 0.7, 1.0), Eigen::Vector3d(0.45, 0.9, 0.0));
    const std::vector<ColourBlob> blobs = findColourBlobs(frame(cam, balls, noise), cam, layout());
    ASSERT_EQ(blobs.size(), 2u) << "noise " << noise;
    const double hues[] = {198.0, 90.0};  // of the two colours
    for (int i = 0; i < 2; ++i) {
      const cv::Point2d p = cam.worldToPixel(balls[i].centre);
      const ColourBlob* b = nearest(blobs, p);
      EXPECT_LT(cv::norm(b->centroid - p), 0.6) << "ball " << i << " noise " << noise;
      EXPECT_NEAR(b->hue, hues[i], 1.5);
      EXPECT_TRUE(b->ballLike()) << "area " << b->area << " expected " << b->expected_area;
      EXPECT_LT((b->on_centre_plane - balls[i].centre).head<2>().norm(), 0.005);
    }
  }
}

TEST(ColourBlobs, TouchingBallsOfTwoHuesStayTwo) {
  const CameraModel cam = seedCamera();
  std::vector<Ball> balls{{Eigen::Vector3d(0.0, 1.5, 0.2), kBlue}, {Eigen::Vector3d(0.038, 1.5, 0.2), kGreen}};
  const std::vector<ColourBlob> blobs = findColourBlobs(frame(cam, balls), cam, layout());
  // Largest first: the two balls (pixels that mix both may make a speck of their own).
  ASSERT_GE(blobs.size(), 2u);
  EXPECT_GT(std::abs(hueDifference(blobs[0].hue, blobs[1].hue)), 90.0);
  EXPECT_TRUE(blobs[0].ballLike());
  EXPECT_TRUE(blobs[1].ballLike());
}

TEST(ColourBlobs, ShapesAndSizesThatAreNoBall) {
  const CameraModel cam = seedCamera();
  cv::Mat img = frame(cam, {{Eigen::Vector3d(0.3, 2.0, 0.2), kBlue, 0.045}});
  cv::rectangle(img, cv::Rect(20, 150, 40, 3), cv::Scalar(0, 0, 255), cv::FILLED);  // a red streak
  const std::vector<ColourBlob> blobs = findColourBlobs(img, cam, layout());
  ASSERT_EQ(blobs.size(), 2u);
  for (const ColourBlob& b : blobs) {
    EXPECT_FALSE(b.ballLike());
    if (b.box.height == 3) EXPECT_FALSE(b.round);
    else EXPECT_FALSE(b.ball_sized);  // a ball 2.25 times the marker's size: 5 times its area
  }
  // The floor is not saturated; nothing there.
  EXPECT_TRUE(findColourBlobs(frame(cam, {}, 3.0), cam, layout()).empty());
}

TEST(ColourBlobs, TheCoreLeavesTheMixedEdgeOut) {
  const CameraModel cam = seedCamera();
  const cv::Mat img = frame(cam, robot(0.0, 1.3, 0.0, kBlue, kGreen));
  const std::vector<ColourBlob> blobs = findColourBlobs(img, cam, layout());
  ASSERT_EQ(blobs.size(), 2u);
  for (const ColourBlob& b : blobs) {
    const double r = std::sqrt(b.expected_area / M_PI);
    const std::vector<HsvPixel> core = blobCore(img, b, 0.7 * r);
    EXPECT_GT(core.size(), 4u);
    EXPECT_LT(static_cast<int>(core.size()), b.area);
    for (const HsvPixel& p : core) EXPECT_GT(p.sat, 240.0f);  // the pure colour, no floor in it
  }
}

TEST(ColourBlobs, BadInputsAreRefused) {
  const CameraModel cam = seedCamera();
  EXPECT_THROW(findColourBlobs(cv::Mat(10, 10, CV_8UC3), cam, layout()), std::invalid_argument);
  BlobOptions o;
  o.hue_step = 0.0;
  EXPECT_NE(validate(o).find("hue_step"), std::string::npos);
  EXPECT_THROW(findColourBlobs(frame(cam, {}), cam, layout(), o), std::invalid_argument);
  o = BlobOptions{};
  o.sat_min = 0;
  EXPECT_NE(validate(o).find("sat_min is 0"), std::string::npos);
  EXPECT_EQ(validate(BlobOptions{}), "");
  EXPECT_DOUBLE_EQ(hueDifference(350.0, 10.0), 20.0);
  EXPECT_DOUBLE_EQ(hueDifference(10.0, 350.0), -20.0);
}
