// The calibrate_extrinsics tool end to end: synthetic camera_info and points files in, the
// extrinsics YAML out.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "omni_vision/extrinsic_calibration.hpp"

#ifndef CALIBRATE_EXTRINSICS_PATH
#error "CALIBRATE_EXTRINSICS_PATH must name the calibrate_extrinsics executable"
#endif

namespace omni_vision {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct CliResult {
  int code = -1;
  std::string output;
};

CliResult run(const std::string& args) {
  const std::string cmd = std::string(CALIBRATE_EXTRINSICS_PATH) + " " + args + " 2>&1";
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string dir() { return testing::TempDir(); }

void write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

// The seed camera's camera_info YAML, as camera_calibration writes it, with k1 = -0.1.
std::string cameraYaml() {
  return "image_width: 320\n"
         "image_height: 240\n"
         "camera_name: camera\n"
         "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [343, 0, 160, 0, 343, 120, 0, 0, 1]\n"
         "distortion_model: plumb_bob\n"
         "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [-0.1, 0, 0, 0, 0]\n"
         "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
         "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [343, 0, 160, 0, 0, 343, 120, 0, 0, 0, 1, 0]\n";
}

// Floor points seen by a camera at (0.03, 0, 1.83), tilt 45.47, yaw 1.5, roll -0.8 (deg).
std::string pointsYaml(std::size_t count) {
  const double yaw = 1.5 * kDeg, roll = -0.8 * kDeg;
  const cv::Matx33d Rz_yaw(std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1);
  const cv::Matx33d Rz_roll(std::cos(roll), -std::sin(roll), 0, std::sin(roll), std::cos(roll), 0, 0, 0, 1);
  const cv::Matx33d world_R_optical = Rz_yaw * idealWorldROptical(45.47 * kDeg) * Rz_roll;
  const cv::Matx33d R = world_R_optical.t();
  const cv::Vec3d t = -(R * cv::Vec3d(0.03, 0.0, 1.83));
  cv::Vec3d rvec;
  cv::Rodrigues(R, rvec);
  std::vector<cv::Point3d> object;
  for (double y : {1.2, 1.8, 2.4, 3.0})
    for (double x : {-0.6, -0.2, 0.2, 0.6}) object.emplace_back(x, y, 0.0);
  object.resize(count);
  std::vector<cv::Point2d> px;
  cv::projectPoints(object, rvec, t, cv::Matx33d(343, 0, 160, 0, 343, 120, 0, 0, 1),
                    std::vector<double>{-0.1, 0, 0, 0, 0}, px);
  std::ostringstream s;
  s.precision(12);
  s << "# tape marks on the floor\npoints:\n";
  for (std::size_t i = 0; i < object.size(); ++i)
    s << "  - {world: [" << object[i].x << ", " << object[i].y << "], pixel: [" << px[i].x << ", "
      << px[i].y << "]}\n";
  return s.str();
}

TEST(CalibrateExtrinsicsCli, WritesTheExtrinsicsYaml) {
  const std::string cam = dir() + "cli_camera.yaml", pts = dir() + "cli_points.yaml",
                    out = dir() + "cli_extrinsics.yaml";
  write(cam, cameraYaml());
  write(pts, pointsYaml(16));
  std::remove(out.c_str());
  const CliResult r = run("--camera-info file://" + cam + " --points " + pts + " --output " + out);
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("height (z)          1.8300 m"), std::string::npos);
  EXPECT_NE(r.output.find("yaw about world z   1.500 deg"), std::string::npos);
  EXPECT_NE(r.output.find("note: the stack models the camera"), std::string::npos);

  cv::FileStorage fs = openYaml(out);
  EXPECT_NEAR(static_cast<double>(fs["camera_height"]), 1.83, 1e-6);
  EXPECT_NEAR(static_cast<double>(fs["camera_tilt_deg"]), 45.47, 1e-6);
  EXPECT_NEAR(static_cast<double>(fs["camera_yaw_deg"]), 1.5, 1e-6);
  EXPECT_NEAR(static_cast<double>(fs["camera_roll_deg"]), -0.8, 1e-6);
  EXPECT_NEAR(static_cast<double>(fs["camera_x"]), 0.03, 1e-6);
  EXPECT_NEAR(static_cast<double>(fs["camera_y"]), 0.0, 1e-6);
  EXPECT_LT(static_cast<double>(fs["reprojection_rms_px"]), 1e-4);
  // Plain YAML that rosparam can load: no OpenCV header.
  std::ifstream in(out);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first.rfind("#", 0), 0u) << first;
  for (const auto& f : {cam, pts, out}) std::remove(f.c_str());
}

TEST(CalibrateExtrinsicsCli, ReportsErrors) {
  const std::string cam = dir() + "cli_camera.yaml", pts = dir() + "cli_points3.yaml",
                    out = dir() + "cli_extrinsics_bad.yaml";
  write(cam, cameraYaml());
  write(pts, pointsYaml(3));
  std::remove(out.c_str());

  CliResult r = run("--camera-info " + cam + " --points " + pts + " --output " + out);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("at least 4"), std::string::npos) << r.output;
  EXPECT_FALSE(std::ifstream(out).good());

  r = run("--camera-info " + cam + " --output " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--points is required"), std::string::npos) << r.output;

  r = run("--bogus");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("unknown argument '--bogus'"), std::string::npos) << r.output;

  r = run("--camera-info " + dir() + "no_such_camera.yaml --points " + pts + " --output " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("cannot read the camera_info YAML"), std::string::npos) << r.output;

  r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("usage: calibrate_extrinsics"), std::string::npos);
  for (const auto& f : {cam, pts}) std::remove(f.c_str());
}

}  // namespace
}  // namespace omni_vision
