#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "omni_sim/floor_texture.hpp"
#include "omni_sim/image_noise.hpp"

namespace {

using omni_sim::ImageNoise;

cv::Mat grey(int width, int height) { return cv::Mat(height, width, CV_8UC3, cv::Scalar::all(128)); }

TEST(ImageNoise, HasTheRequestedSigmaAndNoMean) {
  const int w = 160, h = 120;
  ImageNoise noise(static_cast<std::size_t>(w) * h * 3, 4.0, 7);
  cv::Mat image = grey(w, h);
  noise.add(image, 1);
  cv::Scalar mean, stddev;
  cv::meanStdDev(image.reshape(1), mean, stddev);
  // 57 600 values: the mean within 0.1 grey levels, sigma within 3 % (rounding adds 1/12 in variance).
  EXPECT_NEAR(mean[0], 128.0, 0.1);
  EXPECT_NEAR(stddev[0], std::sqrt(16.0 + 1.0 / 12.0), 0.12);
}

TEST(ImageNoise, TheSameForTheSameSeedAndFrameAndNewEachFrame) {
  const int w = 64, h = 48;
  const std::size_t n = static_cast<std::size_t>(w) * h * 3;
  ImageNoise a(n, 2.0, 3), b(n, 2.0, 3), other_seed(n, 2.0, 4);
  cv::Mat f1 = grey(w, h), f1_again = grey(w, h), f2 = grey(w, h), seed4 = grey(w, h);
  a.add(f1, 10);
  b.add(f1_again, 10);
  a.add(f2, 11);
  other_seed.add(seed4, 10);
  EXPECT_EQ(cv::norm(f1, f1_again, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(f1, f2, cv::NORM_L1), n * 0.5);
  EXPECT_GT(cv::norm(f1, seed4, cv::NORM_L1), n * 0.5);
}

TEST(ImageNoise, SaturatesInsteadOfWrapping) {
  const int w = 32, h = 32;
  ImageNoise noise(static_cast<std::size_t>(w) * h * 3, 25.0, 1);
  cv::Mat white(h, w, CV_8UC3, cv::Scalar::all(255)), black(h, w, CV_8UC3, cv::Scalar::all(0));
  noise.add(white, 1);
  noise.add(black, 1);
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(white.reshape(1), &lo, &hi);
  EXPECT_GT(lo, 100.0);  // a wrap past 255 would give values near 0
  cv::minMaxLoc(black.reshape(1), &lo, &hi);
  EXPECT_LT(hi, 155.0);
}

TEST(ImageNoise, RefusesASigmaThatIsNotPositive) {
  EXPECT_THROW(ImageNoise(300, 0.0, 1), std::invalid_argument);
  EXPECT_THROW(ImageNoise(300, std::nan(""), 1), std::invalid_argument);
}

TEST(FloorTexture, TheCarpetIsAnAlbedoAndTheSameForTheSameSeed) {
  for (double x = -1.0; x <= 1.0; x += 0.137)
    for (double y = 0.5; y <= 3.0; y += 0.113) {
      const Eigen::Vector3d a = omni_sim::carpetAlbedo(1, x, y);
      EXPECT_TRUE((a.array() >= 0.0).all() && (a.array() <= 1.0).all());
      EXPECT_EQ(a, omni_sim::carpetAlbedo(1, x, y));
    }
  EXPECT_NE(omni_sim::carpetAlbedo(1, 0.3, 1.7), omni_sim::carpetAlbedo(2, 0.3, 1.7));
  for (double x = -2.0; x <= 2.0; x += 0.31) {
    const double v = omni_sim::valueNoise(5, x, 0.7 * x);
    EXPECT_GE(v, -1.0);
    EXPECT_LE(v, 1.0);
  }
}

}  // namespace
