#include <gtest/gtest.h>

#include "obstacle_scene.hpp"
#include "omni_vision/floor_segmenter.hpp"

using namespace omni_vision;

namespace {

struct Learned {
  CameraModel camera = scene::seedCamera();
  cv::Mat floor = scene::carpet({320, 240}, 11);
  cv::RNG rng{5};
  FloorModel model;

  explicit Learned(double noise = 2.0) {
    FloorLearner learner(30);
    while (!learner.add(scene::render(floor, camera, {}, nullptr, {1.0, noise}, rng))) {
    }
    model = learner.model();
  }
  cv::Mat frame(const std::vector<scene::Prism>& prisms, double light, double noise) {
    return scene::render(floor, camera, prisms, nullptr, {light, noise}, rng);
  }
};

int count(const cv::Mat& labels, PixelLabel label) {
  cv::Mat m;
  cv::compare(labels, static_cast<int>(label), m, cv::CMP_EQ);
  return cv::countNonZero(m);
}

}  // namespace

TEST(FloorSegmenter, CameraNoiseMakesNoObstacle) {
  for (const double noise : {1.0, 2.0, 3.0}) {
    Learned s(noise);
    FloorSegmenter seg(s.model, {});
    cv::Mat labels;
    for (int i = 0; i < 20; ++i) {
      seg.segment(s.frame({}, 1.0, noise), cv::Mat(), labels);
      EXPECT_EQ(count(labels, kObstaclePixel), 0) << "noise " << noise << " frame " << i;
    }
  }
}

TEST(FloorSegmenter, LightChangeOfThirtyPercentMakesNoObstacle) {
  Learned s(3.0);
  FloorSegmenter seg(s.model, {});
  cv::Mat labels;
  for (const double light : {0.7, 0.8, 1.2, 1.3}) {
    seg.segment(s.frame({}, light, 3.0), cv::Mat(), labels);
    EXPECT_NEAR(seg.gain(), light, 0.02 * light);
    EXPECT_EQ(count(labels, kObstaclePixel), 0) << "light " << light;
  }
}

TEST(FloorSegmenter, GainIsRobustToLargeObstacles) {
  Learned s;
  FloorSegmenter seg(s.model, {});
  // A white and a dark box covering about a third of the image.
  const std::vector<scene::Prism> boxes = {scene::box(-0.3, 1.6, 0.0, 0.5, 0.4, 0.3, cv::Scalar(240, 240, 240)),
                                           scene::box(0.4, 2.2, 0.3, 0.5, 0.5, 0.4, cv::Scalar(20, 20, 20))};
  cv::Mat labels;
  seg.segment(s.frame(boxes, 0.75, 2.0), cv::Mat(), labels);
  EXPECT_NEAR(seg.gain(), 0.75, 0.02);
}

TEST(FloorSegmenter, ObstaclesOfColoursNearTheFloorAreFound) {
  Learned s(3.0);
  FloorSegmenter seg(s.model, {});
  const cv::Scalar floor_mean = cv::mean(s.floor);
  // Greys lighter and darker, a colour of the floor's lightness, and the markers' blue and green.
  const std::vector<cv::Scalar> colours = {{160, 166, 172}, {75, 86, 98}, {95, 140, 150},
                                           {150, 95, 40},   {70, 150, 60}};
  for (const cv::Scalar& c : colours) {
    EXPECT_GE(scene::deltaE(c, floor_mean), 15.0) << c;
    const scene::Prism box = scene::box(0.1, 2.0, 0.4, 0.12, 0.12, 0.15, c);
    cv::Mat labels;
    seg.segment(s.frame({box}, 1.0, 3.0), cv::Mat(), labels);
    // Every pixel of the top face, seen 4 px inside its outline, is an obstacle.
    cv::Mat top = cv::Mat::zeros(labels.size(), CV_8UC1);
    std::vector<cv::Point> outline;
    for (const auto& v : box.base) {
      const cv::Point2d p = s.camera.worldToPixel({v.x(), v.y(), box.height});
      outline.emplace_back(std::lround(p.x), std::lround(p.y));
    }
    cv::fillConvexPoly(top, outline, cv::Scalar(255));
    cv::erode(top, top, cv::Mat(), cv::Point(-1, -1), 2);
    cv::Mat missed = (labels != kObstaclePixel) & top;
    EXPECT_EQ(cv::countNonZero(missed), 0) << "colour " << c << " of " << cv::countNonZero(top) << " px";
  }
}

TEST(FloorSegmenter, AParkedObjectStaysAnObstacle) {
  Learned s;
  FloorSegmenter seg(s.model, {});
  const scene::Prism box = scene::box(0.0, 2.0, 0.0, 0.2, 0.2, 0.2, cv::Scalar(90, 100, 110));
  cv::Mat labels;
  int first = 0, last = 0;
  for (int i = 0; i < 600; ++i) {
    seg.segment(s.frame({box}, 1.0, 2.0), cv::Mat(), labels);
    (i == 0 ? first : last) = count(labels, kObstaclePixel);
  }
  EXPECT_GT(first, 300);
  EXPECT_GE(last, first * 0.95);
}

TEST(FloorSegmenter, IgnoredAndUnlearnedPixelsAreNotSegmented) {
  Learned s;
  FloorModel model = s.model;
  model.valid(cv::Rect(0, 0, 10, 10)) = 0;
  FloorSegmenter seg(model, {});
  cv::Mat ignore = cv::Mat::zeros(s.floor.size(), CV_8UC1);
  ignore(cv::Rect(100, 100, 40, 40)) = 255;
  cv::Mat frame = s.frame({}, 1.0, 2.0);
  frame(cv::Rect(90, 90, 60, 60)) = cv::Scalar(0, 0, 255);  // red over and round the ignored square
  cv::Mat labels;
  seg.segment(frame, ignore, labels);
  EXPECT_EQ(count(labels, kUnlearnedPixel), 100);
  EXPECT_EQ(count(labels, kIgnoredPixel), 1600);
  EXPECT_EQ(count(labels, kObstaclePixel), 3600 - 1600);
}

TEST(FloorSegmenter, RefusesBadInput) {
  Learned s;
  EXPECT_THROW(FloorSegmenter(FloorModel{}, {}), std::invalid_argument);
  SegmenterConfig bad;
  bad.open_px = 2;
  EXPECT_THROW(FloorSegmenter(s.model, bad), std::invalid_argument);
  EXPECT_FALSE(validate(bad).empty());
  bad = SegmenterConfig{};
  bad.min_gain = 1.5;
  EXPECT_FALSE(validate(bad).empty());
  FloorSegmenter seg(s.model, {});
  cv::Mat labels;
  EXPECT_THROW(seg.segment(cv::Mat(240, 320, CV_8UC1), cv::Mat(), labels), std::invalid_argument);
  EXPECT_THROW(seg.segment(cv::Mat(480, 640, CV_8UC3), cv::Mat(), labels), std::invalid_argument);
  EXPECT_THROW(seg.segment(s.floor, cv::Mat(10, 10, CV_8UC1), labels), std::invalid_argument);
}
