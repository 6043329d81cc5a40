// calibrate_extrinsics: the camera pose in world from measured floor points.
//
//   calibrate_extrinsics --camera-info CAMERA.yaml --points POINTS.yaml --output EXTRINSICS.yaml
//   calibrate_extrinsics --verify [...]   (on the running system: extrinsic_verify_ros.hpp)
//
// CAMERA.yaml is a standard ROS camera_info YAML (as camera_calibration writes it); POINTS.yaml
// lists floor points with their measured world (x, y) and picked pixel (u, v):
//   points:
//     - {world: [0.0, 1.2], pixel: [161.0, 201.5]}
//     - ...
// It prints the estimate and writes the extrinsics YAML that vision.launch / robot.launch read.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <camera_calibration_parsers/parse.h>
#include <opencv2/calib3d.hpp>
#include <sensor_msgs/CameraInfo.h>

#include "omni_vision/extrinsic_calibration.hpp"
#include "omni_vision/extrinsic_verify_ros.hpp"

namespace {

const char* kUsage =
    "usage: calibrate_extrinsics --camera-info CAMERA.yaml --points POINTS.yaml --output EXTRINSICS.yaml\n"
    "       calibrate_extrinsics --verify [--side M] [--speed M_PER_S] [--centre X,Y] [--tolerance-deg DEG]\n"
    "\n"
    "Estimates the pose of the fixed camera from N >= 4 floor points whose world coordinates\n"
    "(x right, y away from the camera, origin below the focal point, metres) were measured and\n"
    "whose pixels were picked in a frame of the camera.\n"
    "  --camera-info  the camera's intrinsics: a ROS camera_info YAML (path or file:// URL)\n"
    "  --points       points: [{world: [x, y], pixel: [u, v]}, ...]\n"
    "  --output       the extrinsics YAML to write (camera_height, camera_tilt_deg, ...)\n";

struct Options {
  std::string camera_info, points, output;
};

// False (with `error`) for bad arguments; `help` is set for -h / --help.
bool parseArgs(int argc, char** argv, Options& o, bool& help, std::string& error) {
  help = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      help = true;
      return true;
    }
    std::string* target = nullptr;
    std::string name = arg, value;
    const auto eq = arg.find('=');
    if (eq != std::string::npos) {
      name = arg.substr(0, eq);
      value = arg.substr(eq + 1);
    }
    if (name == "--camera-info") target = &o.camera_info;
    else if (name == "--points") target = &o.points;
    else if (name == "--output") target = &o.output;
    else {
      error = "unknown argument '" + arg + "'";
      return false;
    }
    if (eq == std::string::npos) {
      if (i + 1 >= argc) {
        error = name + " needs a value";
        return false;
      }
      value = argv[++i];
    }
    *target = value;
  }
  if (o.camera_info.empty()) error = "--camera-info is required";
  else if (o.points.empty()) error = "--points is required";
  else if (o.output.empty()) error = "--output is required";
  return error.empty();
}

std::string stripFileUrl(const std::string& s) {
  const std::string prefix = "file://";
  return s.rfind(prefix, 0) == 0 ? s.substr(prefix.size()) : s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "--verify") == 0) return omni_vision::runExtrinsicsVerify(argc - 2, argv + 2);
  Options opt;
  bool help = false;
  std::string error;
  if (!parseArgs(argc, argv, opt, help, error)) {
    std::cerr << "calibrate_extrinsics: " << error << "\n\n" << kUsage;
    return 2;
  }
  if (help) {
    std::cout << kUsage;
    return 0;
  }

  try {
    const std::string camera_path = stripFileUrl(opt.camera_info);
    sensor_msgs::CameraInfo info;
    std::string camera_name;
    if (!camera_calibration_parsers::readCalibration(camera_path, camera_name, info))
      throw std::runtime_error("cannot read the camera_info YAML '" + camera_path + "'");
    if (info.distortion_model == "equidistant")
      throw std::runtime_error("'" + camera_path +
                               "' uses the equidistant (fisheye) model, which this tool does not "
                               "support; allowed: plumb_bob or rational_polynomial");
    cv::Matx33d K;
    for (int i = 0; i < 9; ++i) K.val[i] = info.K[i];
    const std::vector<double> D(info.D.begin(), info.D.end());

    const std::vector<omni_vision::FloorPoint> points = omni_vision::readFloorPoints(opt.points);
    std::vector<cv::Point2d> world, pixels;
    for (const auto& p : points) {
      world.push_back(p.world);
      pixels.push_back(p.pixel);
      if (info.width > 0 && info.height > 0 &&
          (p.pixel.x < 0 || p.pixel.y < 0 || p.pixel.x >= info.width || p.pixel.y >= info.height))
        std::cerr << "warning: pixel (" << p.pixel.x << ", " << p.pixel.y << ") lies outside the "
                  << info.width << "x" << info.height << " image of '" << camera_path << "'\n";
    }

    const omni_vision::ExtrinsicEstimate e = omni_vision::estimateExtrinsics(world, pixels, K, D);

    // Per-point residuals, to find a mistyped or misclicked point.
    std::vector<cv::Point3d> object;
    for (const auto& w : world) object.emplace_back(w.x, w.y, 0.0);
    std::vector<cv::Point2d> projected;
    cv::projectPoints(object, e.rvec, e.tvec, K, D.empty() ? cv::Mat() : cv::Mat(D), projected);
    std::printf("camera '%s', %ux%u, fx %.2f fy %.2f cx %.2f cy %.2f, %zu distortion coefficients\n",
                camera_name.c_str(), info.width, info.height, K(0, 0), K(1, 1), K(0, 2), K(1, 2),
                D.size());
    std::printf("  #   world x   world y    pixel u   pixel v   error px\n");
    for (std::size_t i = 0; i < world.size(); ++i)
      std::printf("%3zu %9.4f %9.4f %10.2f %9.2f %10.3f\n", i, world[i].x, world[i].y, pixels[i].x,
                  pixels[i].y, std::hypot(projected[i].x - pixels[i].x, projected[i].y - pixels[i].y));
    std::printf("%s", omni_vision::describeExtrinsics(e).c_str());

    if (std::abs(e.yaw_deg) > 1.0 || std::abs(e.roll_deg) > 1.0 ||
        std::hypot(e.cameraX(), e.cameraY()) > 0.03)
      std::printf(
          "note: the stack models the camera at (0, 0, height) rotated about world x only; this\n"
          "      residual (yaw %.2f deg, roll %.2f deg, offset %.3f m) shifts tracked positions.\n"
          "      Re-align the mount, or move the world origin below the focal point, and calibrate again.\n",
          e.yaw_deg, e.roll_deg, std::hypot(e.cameraX(), e.cameraY()));
    if (e.reprojection_rms_px > 2.0)
      std::printf("note: the reprojection error is large; check the points with the largest errors.\n");

    omni_vision::writeExtrinsicsYaml(
        opt.output, e,
        "Camera extrinsics from calibrate_extrinsics: " + std::to_string(e.num_points) +
            " floor points of '" + opt.points + "',\nintrinsics '" + camera_path + "'.");
    std::printf("wrote %s\n", opt.output.c_str());
    std::printf("use it: roslaunch launch/vision.launch camera_height:=%.4f camera_tilt_deg:=%.3f\n",
                e.camera_height, e.tilt_deg);
  } catch (const std::exception& ex) {
    std::cerr << "calibrate_extrinsics: " << ex.what() << "\n";
    return 1;
  }
  return 0;
}
