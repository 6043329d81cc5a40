#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "obstacle_scene.hpp"
#include "omni_vision/floor_model.hpp"

using namespace omni_vision;

TEST(FloorModel, LearnsMeanAndNoisePerPixel) {
  const CameraModel camera = scene::seedCamera();
  const cv::Mat floor = scene::carpet({320, 240}, 1);
  cv::RNG rng(2);
  FloorLearner learner(40);
  cv::Mat ignore = cv::Mat::zeros(floor.size(), CV_8UC1);
  ignore(cv::Rect(10, 10, 20, 20)) = 255;  // always covered: not learned
  for (int i = 0; i < 40; ++i) {
    const bool done = learner.add(scene::render(floor, camera, {}, nullptr, {1.0, 2.0}, rng), ignore);
    EXPECT_EQ(done, i == 39);
  }
  const FloorModel model = learner.model(12.5);
  EXPECT_EQ(model.frames, 40);
  EXPECT_EQ(model.stamp, 12.5);
  cv::Mat error;
  cv::absdiff(model.mean, floor, error);
  EXPECT_LT(cv::mean(error, model.valid)[0], 0.6);
  // sigma: the root of three channels' variances of noise 2 (rounding adds 1/12 each).
  EXPECT_NEAR(cv::mean(model.sigma, model.valid)[0], std::sqrt(3 * (4.0 + 1.0 / 12)), 0.25);
  EXPECT_EQ(cv::countNonZero(model.valid), 320 * 240 - 400);
  EXPECT_EQ(model.valid.at<uchar>(20, 20), 0);
}

TEST(FloorModel, PartlyCoveredPixelsAreLearnedFromTheFramesThatSawThem) {
  FloorLearner learner(10, 0.3);
  cv::Mat frame(4, 4, CV_8UC3, cv::Scalar(100, 110, 120));
  cv::Mat ignore = cv::Mat::zeros(4, 4, CV_8UC1);
  for (int i = 0; i < 10; ++i) {
    ignore.at<uchar>(0, 0) = i < 8 ? 255 : 0;  // seen in 2 of 10 frames: below the coverage
    ignore.at<uchar>(1, 1) = i < 5 ? 255 : 0;  // seen in 5 of 10
    learner.add(frame, ignore);
  }
  const FloorModel m = learner.model();
  EXPECT_EQ(m.valid.at<uchar>(0, 0), 0);
  EXPECT_EQ(m.valid.at<uchar>(1, 1), 255);
  EXPECT_EQ(m.mean.at<cv::Vec3b>(1, 1), cv::Vec3b(100, 110, 120));
}

TEST(FloorModel, SavesAndLoads) {
  FloorLearner learner(3);
  cv::RNG rng(3);
  for (int i = 0; i < 3; ++i) {
    cv::Mat f(24, 32, CV_8UC3);
    rng.fill(f, cv::RNG::UNIFORM, 0, 256);
    learner.add(f);
  }
  const FloorModel m = learner.model(3.25);
  for (const std::string path : {"/tmp/obst_test_floor.yml", "/tmp/obst_test_floor.yml.gz"}) {
    m.save(path);
    const FloorModel back = FloorModel::load(path);
    EXPECT_EQ(cv::norm(back.mean, m.mean, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(back.sigma, m.sigma, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(back.valid, m.valid, cv::NORM_INF), 0.0);
    EXPECT_EQ(back.frames, 3);
    EXPECT_EQ(back.stamp, 3.25);
    std::remove(path.c_str());
  }
}

TEST(FloorModel, RefusesWhatIsNotAModel) {
  EXPECT_THROW(FloorModel::load("/tmp/obst_test_no_such_file.yml"), std::runtime_error);
  {
    std::ofstream("/tmp/obst_test_not_a_model.yml") << "%YAML:1.0\nformat: \"something else\"\n";
  }
  EXPECT_THROW(FloorModel::load("/tmp/obst_test_not_a_model.yml"), std::runtime_error);
  std::remove("/tmp/obst_test_not_a_model.yml");
  EXPECT_THROW(FloorModel().save("/tmp/obst_test_empty.yml"), std::runtime_error);
  EXPECT_THROW(FloorLearner(1), std::invalid_argument);
  EXPECT_THROW(FloorLearner(10, 0.0), std::invalid_argument);
  FloorLearner learner(5);
  EXPECT_THROW(learner.model(), std::logic_error);
  learner.add(cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(1)));
  EXPECT_THROW(learner.add(cv::Mat(5, 4, CV_8UC3)), std::invalid_argument);
  EXPECT_THROW(learner.add(cv::Mat(4, 4, CV_8UC1)), std::invalid_argument);
  EXPECT_THROW(learner.add(cv::Mat(4, 4, CV_8UC3), cv::Mat(3, 3, CV_8UC1)), std::invalid_argument);
}
