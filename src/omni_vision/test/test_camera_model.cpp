#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <opencv2/calib3d.hpp>

#include "omni_vision/camera_model.hpp"

using namespace omni_vision;

namespace {
constexpr double kHeight = 1.83;
const double kTilt = 45.47 * M_PI / 180.0;

CameraIntrinsics seed(std::vector<double> d = {}) {
  CameraIntrinsics in;
  in.width = 320;
  in.height = 240;
  in.K = cv::Matx33d(343, 0, 160, 0, 343, 120, 0, 0, 1);
  in.D = std::move(d);
  return in;
}
}  // namespace

TEST(CameraModel, PoseConvention) {
  const Eigen::Isometry3d t = worldFromOptical(kHeight, kTilt);
  // Optical axis: (0, sin, -cos); image right is world +x; focal point at (0, 0, h).
  EXPECT_LT((t.linear().col(2) - Eigen::Vector3d(0, std::sin(kTilt), -std::cos(kTilt))).norm(), 1e-12);
  EXPECT_LT((t.linear().col(0) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_NEAR(t.linear().determinant(), 1.0, 1e-12);
  EXPECT_LT((t.translation() - Eigen::Vector3d(0, 0, kHeight)).norm(), 1e-12);
  // camera_link: x along the optical axis, z up-ish.
  const Eigen::Isometry3d link = t * opticalFromLink();
  EXPECT_LT((link.linear().col(0) - t.linear().col(2)).norm(), 1e-12);
  EXPECT_GT(link.linear().col(2).z(), 0.0);
}

TEST(CameraModel, RoundTripAgainstProjectPointsWithDistortion) {
  for (const auto& d : {std::vector<double>{}, std::vector<double>{-0.12, 0.03, 0.001, -0.0005, 0.0}}) {
    const CameraModel cam(seed(d), worldFromOptical(kHeight, kTilt));
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> ux(-0.7, 0.7), uy(1.0, 3.0), uz(0.0, 0.25);
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d w(ux(rng), uy(rng), uz(rng));
      // Independent projection: cv::projectPoints with the world -> optical extrinsics.
      const Eigen::Isometry3d o = worldFromOptical(kHeight, kTilt).inverse();
      cv::Mat rvec;
      cv::Rodrigues(cv::Matx33d(o(0, 0), o(0, 1), o(0, 2), o(1, 0), o(1, 1), o(1, 2), o(2, 0), o(2, 1), o(2, 2)), rvec);
      const cv::Vec3d tvec(o.translation().x(), o.translation().y(), o.translation().z());
      std::vector<cv::Point2d> px;
      cv::projectPoints(std::vector<cv::Point3d>{{w.x(), w.y(), w.z()}}, rvec, tvec, cv::Mat(seed().K),
                        d.empty() ? cv::Mat() : cv::Mat(d), px);
      EXPECT_LT(cv::norm(cam.worldToPixel(w) - px[0]), 1e-6);
      Eigen::Vector3d back;
      ASSERT_TRUE(cam.pixelToPlane(px[0], w.z(), back));
      EXPECT_LT((back - w).norm(), 1e-6) << "distortion " << d.size();
    }
  }
}

TEST(CameraModel, SeedNotesFiguresForThePaperFormula) {
  // SEED_NOTES: a floor point at (0.40, 2.00) comes out of eq. 6 at x = 0.295, not 0.400.
  const CameraModel cam(seed(), worldFromOptical(kHeight, kTilt));
  const cv::Point2d px = cam.worldToPixel({0.40, 2.00, 0.0});
  const Eigen::Vector2d paper = paperPixelToWorld(px, 343, 160, 120, kHeight, kTilt);
  EXPECT_NEAR(paper.y(), 2.00, 1e-6);
  EXPECT_NEAR(paper.x(), 0.295, 0.002);
  // A marker 0.20 m up at (0.40, 2.00): eq. 5 meets the floor, y = 2.245.
  const cv::Point2d up = cam.worldToPixel({0.40, 2.00, 0.20});
  EXPECT_NEAR(paperPixelToWorld(up, 343, 160, 120, kHeight, kTilt).y(), 2.245, 0.002);
  // The exact model has neither error.
  Eigen::Vector3d w;
  ASSERT_TRUE(cam.pixelToPlane(up, 0.20, w));
  EXPECT_NEAR(w.x(), 0.40, 1e-9);
  EXPECT_NEAR(w.y(), 2.00, 1e-9);
}

TEST(CameraModel, RaysAboveTheHorizonMissThePlaneAndBadIntrinsicsThrow) {
  const CameraModel cam(seed(), worldFromOptical(kHeight, 80.0 * M_PI / 180.0));
  Eigen::Vector3d w;
  EXPECT_FALSE(cam.pixelToPlane({160, 0}, 0.0, w));  // 80° + half the view: above the horizon
  EXPECT_FALSE(cam.pixelToPlane({160, 120}, 5.0, w));  // a plane above the camera
  CameraIntrinsics bad = seed();
  bad.K(0, 0) = 0.0;
  EXPECT_THROW(CameraModel(bad, Eigen::Isometry3d::Identity()), std::invalid_argument);
  bad = seed();
  bad.width = 0;
  EXPECT_THROW(CameraModel(bad, Eigen::Isometry3d::Identity()), std::invalid_argument);
}

TEST(CameraModel, JacobianMatchesFiniteMotion) {
  const CameraModel cam(seed(), worldFromOptical(kHeight, kTilt));
  const cv::Point2d px(200, 80);
  const Eigen::Matrix2d j = cam.planeJacobian(px, 0.2);
  Eigen::Vector3d a, b;
  ASSERT_TRUE(cam.pixelToPlane(px, 0.2, a));
  ASSERT_TRUE(cam.pixelToPlane(px + cv::Point2d(0.1, 0.0), 0.2, b));
  EXPECT_LT(((b - a).head<2>() - 0.1 * j.col(0)).norm(), 1e-6);
}

// Figures for the README: what a calibration error costs, over the workspace, for a marker
// 0.20 m up, with exact pixels; and what the paper's eq. 3-7 costs on the same pixels.
TEST(CameraModel, CostOfCalibrationErrorsAndOfThePaperFormula) {
  const CameraModel truth(seed(), worldFromOptical(kHeight, kTilt));
  const CameraModel high(seed(), worldFromOptical(kHeight + 0.01, kTilt));
  const CameraModel tilted(seed(), worldFromOptical(kHeight, kTilt + M_PI / 180.0));
  double sq[3] = {0, 0, 0}, worst[3] = {0, 0, 0};
  int n = 0;
  for (double x = -0.7; x <= 0.7 + 1e-9; x += 0.1)
    for (double y = 1.0; y <= 3.0 + 1e-9; y += 0.1) {
      const Eigen::Vector3d w(x, y, 0.20);
      const cv::Point2d px = truth.worldToPixel(w);
      Eigen::Vector3d a, b;
      ASSERT_TRUE(high.pixelToPlane(px, 0.20, a));
      ASSERT_TRUE(tilted.pixelToPlane(px, 0.20, b));
      const Eigen::Vector2d paper = paperPixelToWorld(px, 343, 160, 120, kHeight, kTilt);
      const double e[3] = {(a - w).head<2>().norm(), (b - w).head<2>().norm(), (paper - w.head<2>()).norm()};
      for (int k = 0; k < 3; ++k) {
        sq[k] += e[k] * e[k];
        worst[k] = std::max(worst[k], e[k]);
      }
      ++n;
    }
  const char* names[3] = {"1 cm camera height error", "1 deg tilt error", "the paper's eq. 3-7"};
  double rms[3];
  for (int k = 0; k < 3; ++k) {
    rms[k] = std::sqrt(sq[k] / n);
    std::printf("%-26s position error over the workspace: RMS %.1f mm, max %.1f mm\n", names[k],
                rms[k] * 1e3, worst[k] * 1e3);
    RecordProperty(std::string("rms_mm_") + std::to_string(k), std::to_string(rms[k] * 1e3));
  }
  // Height error scales the ray's reach: about (y/(h - 0.2)) × 1 cm. Tilt moves the far end most.
  EXPECT_GT(rms[0], 0.005);
  EXPECT_LT(rms[0], 0.02);
  EXPECT_GT(rms[1], 0.03);
  EXPECT_LT(rms[1], 0.15);
  // The paper: hundreds of millimetres.
  EXPECT_GT(rms[2], 0.1);
}

namespace {
double twiceArea(const std::vector<Eigen::Vector2d>& poly) {
  double a = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a;
}
// Even-odd point-in-polygon, independent of the code under test.
bool inside(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y() > p.y()) != (poly[j].y() > p.y()) &&
        p.x() < (poly[j].x() - poly[i].x()) * (p.y() - poly[i].y()) / (poly[j].y() - poly[i].y()) + poly[i].x())
      in = !in;
  return in;
}
}  // namespace

TEST(FloorFootprint, SeedCameraAtMarkerHeightIsATrapezoidAroundTheWorkspace) {
  const CameraModel cam(seed(), worldFromOptical(kHeight, kTilt));
  const double z = 0.2;
  const auto fp = floorFootprint(cam, z);
  ASSERT_EQ(fp.size(), 4u);  // straight edges: the corners only
  EXPECT_GT(twiceArea(fp), 0.0);  // counter-clockwise
  // Each vertex is the ray of an image corner (pixel centres 0 and w-1, h-1) on the plane.
  const cv::Point2d corners[4] = {{0, 0}, {319, 0}, {319, 239}, {0, 239}};
  for (const cv::Point2d& c : corners) {
    Eigen::Vector3d w;
    ASSERT_TRUE(cam.pixelToPlane(c, z, w));
    double best = 1e9;
    for (const auto& v : fp) best = std::min(best, (v - w.head<2>()).norm());
    EXPECT_LT(best, 1e-9) << c;
  }
  // The near edge (the bottom row, pixel centre 239) at (h - z) tan(tilt - atan(119 / f)).
  const double near_y = (kHeight - z) * std::tan(kTilt - std::atan(119.0 / 343.0));
  double min_y = 1e9;
  for (const auto& v : fp) min_y = std::min(min_y, v.y());
  EXPECT_NEAR(min_y, near_y, 1e-9);
  // The INTERFACES workspace lies inside it (the default camera sees it whole), with a 10 px inset too.
  const auto inset = floorFootprint(cam, z, 10.0);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(-0.7, 1.0), Eigen::Vector2d(0.7, 1.0), Eigen::Vector2d(0.7, 3.0),
                                   Eigen::Vector2d(-0.7, 3.0)}) {
    EXPECT_TRUE(inside(fp, p)) << p.transpose();
    EXPECT_TRUE(inside(inset, p)) << p.transpose();
  }
  EXPECT_FALSE(inside(fp, {0.0, 0.5}));
  EXPECT_LT(twiceArea(inset), twiceArea(fp));
}

TEST(FloorFootprint, DistortedEdgesAreFollowedOnTheImageBorder) {
  const CameraModel cam(seed({-0.12, 0.03, 0.0, 0.0, 0.0}), worldFromOptical(kHeight, kTilt));
  const auto fp = floorFootprint(cam, 0.0, 0.0, 10.0, 4.0);
  EXPECT_GT(fp.size(), 20u);
  EXPECT_GT(twiceArea(fp), 0.0);
  for (const auto& v : fp) {
    const cv::Point2d px = cam.worldToPixel({v.x(), v.y(), 0.0});
    const double border = std::min({std::abs(px.x), std::abs(px.x - 319), std::abs(px.y), std::abs(px.y - 239)});
    EXPECT_LT(border, 1e-4) << px;  // undistortPoints iterates to about this
  }
}

TEST(FloorFootprint, HorizonInViewStopsAtTheRange) {
  // Tilted 80 deg: the top of the image sees the sky; its rays end 5 m out.
  const CameraModel cam(seed(), worldFromOptical(kHeight, 80.0 * M_PI / 180.0));
  const auto fp = floorFootprint(cam, 0.0, 0.0, 5.0);
  double max_r = 0.0;
  for (const auto& v : fp) max_r = std::max(max_r, v.norm());
  EXPECT_NEAR(max_r, 5.0, 1e-9);
  EXPECT_GT(twiceArea(fp), 0.0);
  EXPECT_THROW(floorFootprint(cam, 2.0), std::invalid_argument);          // plane above the camera
  EXPECT_THROW(floorFootprint(cam, 0.0, 120.0), std::invalid_argument);   // inset eats the image
  EXPECT_THROW(floorFootprint(cam, 0.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(floorFootprint(cam, 0.0, 0.0, 5.0, NAN), std::invalid_argument);
}
