#include "omni_vision/extrinsic_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

#include "omni_vision/yaml_file.hpp"

namespace omni_vision {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::string fmt(double v, int decimals = 6) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string pointText(const cv::Point2d& p) { return "(" + fmt(p.x, 4) + ", " + fmt(p.y, 4) + ")"; }

bool finite(const cv::Point2d& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// Distance of p from the line through a and b (which must differ).
double lineDistance(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& p) {
  const cv::Point2d d = b - a;
  return std::abs(d.x * (p.y - a.y) - d.y * (p.x - a.x)) / std::hypot(d.x, d.y);
}

// A homography (and so a planar pose) needs the points in general position: no two may coincide,
// and no line may hold all points but one. `what` names the set in the messages.
void checkGeneralPosition(const std::vector<cv::Point2d>& pts, const std::string& what,
                          const std::string& unit) {
  double extent = 0.0;
  for (const auto& a : pts)
    for (const auto& b : pts) extent = std::max(extent, std::hypot(a.x - b.x, a.y - b.y));
  if (!(extent > 0.0)) throw std::invalid_argument("all " + what + " are the same point");
  const double coincide_tol = 1e-9 * extent;
  const double line_tol = 1e-6 * extent;
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (std::hypot(pts[i].x - pts[j].x, pts[i].y - pts[j].y) <= coincide_tol)
        throw std::invalid_argument(what + " " + std::to_string(i) + " and " + std::to_string(j) +
                                    " coincide at " + pointText(pts[i]) + " " + unit +
                                    "; every point must be distinct");
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      std::size_t off_line = 0;
      for (std::size_t k = 0; k < n && off_line < 2; ++k)
        if (lineDistance(pts[i], pts[j], pts[k]) > line_tol) ++off_line;
      if (off_line < 2)
        throw std::invalid_argument(
            what + " are degenerate: the line through " + std::to_string(i) + " " +
            pointText(pts[i]) + " and " + std::to_string(j) + " " + pointText(pts[j]) + " " + unit +
            " holds all of them but " + std::to_string(off_line) +
            "; spread the points over the floor so that at least two lie off any line through "
            "the others");
    }
}

void checkIntrinsics(const cv::Matx33d& K, const std::vector<double>& D) {
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(K.val[i])) throw std::invalid_argument("camera matrix K has a non-finite entry");
  if (!(K(0, 0) > 0.0) || !(K(1, 1) > 0.0))
    throw std::invalid_argument("camera matrix K has focal lengths fx = " + fmt(K(0, 0)) +
                                ", fy = " + fmt(K(1, 1)) + "; both must be > 0 (is the camera "
                                "calibrated?)");
  if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || std::abs(K(2, 2) - 1.0) > 1e-12)
    throw std::invalid_argument(
        "camera matrix K must be upper triangular with K(2,2) = 1: [fx s cx; 0 fy cy; 0 0 1]");
  const std::size_t n = D.size();
  if (!(n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14))
    throw std::invalid_argument("distortion has " + std::to_string(n) +
                                " coefficients; allowed: 0, 4, 5, 8, 12 or 14 (OpenCV order)");
  for (double d : D)
    if (!std::isfinite(d)) throw std::invalid_argument("distortion has a non-finite coefficient");
}

struct Candidate {
  cv::Mat rvec, tvec;
  double rms = std::numeric_limits<double>::infinity();
  double max_err = 0.0;
  bool valid = false;
  std::string why_invalid;
};

void evaluate(Candidate& c, const std::vector<cv::Point3d>& object,
              const std::vector<cv::Point2d>& pixels, const cv::Matx33d& K, const cv::Mat& D) {
  cv::Matx33d R;
  cv::Rodrigues(c.rvec, R);
  const cv::Vec3d t(c.tvec.at<double>(0), c.tvec.at<double>(1), c.tvec.at<double>(2));
  const cv::Vec3d position = -(R.t() * t);
  c.valid = true;
  if (!(position[2] > 0.0)) {
    c.valid = false;
    c.why_invalid = "the camera comes out at z = " + fmt(position[2], 3) +
                    " m, below the floor, as if the world points were mirrored";
  }
  for (const auto& X : object) {
    const cv::Vec3d in_camera = R * cv::Vec3d(X.x, X.y, X.z) + t;
    if (!(in_camera[2] > 0.0)) {
      c.valid = false;
      if (c.why_invalid.empty()) c.why_invalid = "floor point " + pointText({X.x, X.y}) + " m is behind the camera";
    }
  }
  std::vector<cv::Point2d> projected;
  cv::projectPoints(object, c.rvec, c.tvec, K, D, projected);
  double sum = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const double e = std::hypot(projected[i].x - pixels[i].x, projected[i].y - pixels[i].y);
    sum += e * e;
    worst = std::max(worst, e);
  }
  c.rms = std::sqrt(sum / static_cast<double>(pixels.size()));
  c.max_err = worst;
  if (!std::isfinite(c.rms)) {
    c.valid = false;
    c.rms = std::numeric_limits<double>::infinity();
    c.why_invalid = "the reprojection error is not finite";
  }
}

bool finiteVec(const cv::Mat& m) {
  return m.total() == 3 && cv::checkRange(m);
}

// Planar PnP from several starts (IPPE's two solutions, the homography-based iterative solver,
// SQPnP), each refined by Levenberg-Marquardt. IPPE alone is not enough: on exact data it can
// return NaN (OpenCV 4.6).
std::vector<Candidate> solvePlanar(const std::vector<cv::Point3d>& object,
                                   const std::vector<cv::Point2d>& pixels, const cv::Matx33d& K,
                                   const cv::Mat& D) {
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    cv::solvePnPGeneric(object, pixels, K, D, rvecs, tvecs, false, cv::SOLVEPNP_IPPE);
  } catch (const cv::Exception&) {
    rvecs.clear();
    tvecs.clear();
  }
  for (int method : {cv::SOLVEPNP_ITERATIVE, cv::SOLVEPNP_SQPNP}) {
    cv::Mat r, t;
    try {
      if (cv::solvePnP(object, pixels, K, D, r, t, false, method)) {
        rvecs.push_back(r);
        tvecs.push_back(t);
      }
    } catch (const cv::Exception&) {
    }
  }
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200,
                                  std::numeric_limits<double>::epsilon());
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < rvecs.size(); ++i) {
    Candidate c;
    rvecs[i].convertTo(c.rvec, CV_64F);
    tvecs[i].convertTo(c.tvec, CV_64F);
    if (!finiteVec(c.rvec) || !finiteVec(c.tvec)) continue;
    c.rvec = c.rvec.reshape(1, 3);
    c.tvec = c.tvec.reshape(1, 3);
    try {
      cv::solvePnPRefineLM(object, pixels, K, D, c.rvec, c.tvec, criteria);
    } catch (const cv::Exception&) {
      continue;
    }
    if (!finiteVec(c.rvec) || !finiteVec(c.tvec)) continue;
    evaluate(c, object, pixels, K, D);
    candidates.push_back(c);
  }
  return candidates;
}

// The candidate with the smallest reprojection error, or null when none has a finite one.
const Candidate* bestOf(const std::vector<Candidate>& candidates) {
  const Candidate* best = nullptr;
  for (const auto& c : candidates)
    if (std::isfinite(c.rms) && (!best || c.rms < best->rms)) best = &c;
  return best;
}

cv::Matx33d rotZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return cv::Matx33d(c, -s, 0, s, c, 0, 0, 0, 1);
}

}  // namespace

cv::Matx33d idealWorldROptical(double tilt) {
  const double c = std::cos(tilt), s = std::sin(tilt);
  // Columns x_opt, y_opt, z_opt in world.
  return cv::Matx33d(1, 0, 0,
                     0, -c, s,
                     0, -s, -c);
}

ExtrinsicEstimate estimateExtrinsics(const std::vector<cv::Point2d>& world_xy,
                                     const std::vector<cv::Point2d>& pixels, const cv::Matx33d& K,
                                     const std::vector<double>& D) {
  if (world_xy.size() != pixels.size())
    throw std::invalid_argument("got " + std::to_string(world_xy.size()) + " world points but " +
                                std::to_string(pixels.size()) + " pixels; each point needs both");
  if (world_xy.size() < 4)
    throw std::invalid_argument("got " + std::to_string(world_xy.size()) +
                                " points; the floor pose needs at least 4 (better 6 or more, spread "
                                "over the image)");
  for (std::size_t i = 0; i < world_xy.size(); ++i) {
    if (!finite(world_xy[i]))
      throw std::invalid_argument("world point " + std::to_string(i) + " is not finite");
    if (!finite(pixels[i]))
      throw std::invalid_argument("pixel " + std::to_string(i) + " is not finite");
  }
  checkIntrinsics(K, D);
  checkGeneralPosition(world_xy, "world points", "m");
  checkGeneralPosition(pixels, "pixels", "px");

  std::vector<cv::Point3d> object;
  object.reserve(world_xy.size());
  for (const auto& p : world_xy) object.emplace_back(p.x, p.y, 0.0);
  const cv::Mat Dm = D.empty() ? cv::Mat() : cv::Mat(D, true).reshape(1, 1);

  std::vector<Candidate> candidates = solvePlanar(object, pixels, K, Dm);
  const Candidate* best = bestOf(candidates);
  if (!best)
    throw std::invalid_argument("solvePnP found no pose for these points (are they a plane seen by "
                                "the camera, and do the pixels match the points?)");
  // World axes of the wrong handedness (x measured to the left, say) fit exactly only with the
  // camera turned over below the floor, a pose that planar PnP does not return; what it returns
  // then fits badly. Mirroring x back shows it.
  if (!best->valid || best->rms > 1.0) {
    std::vector<cv::Point3d> mirrored = object;
    for (auto& X : mirrored) X.x = -X.x;
    std::vector<Candidate> mirror_candidates = solvePlanar(mirrored, pixels, K, Dm);
    const Candidate* mirror = bestOf(mirror_candidates);
    if (mirror && mirror->valid && mirror->rms < 0.5 * best->rms)
      throw std::invalid_argument(
          "the world points look mirrored: with world x negated they fit with " +
          fmt(mirror->rms, 3) + " px RMS instead of " + fmt(best->rms, 3) +
          " px; world x must point to the right and y away from the camera, as the camera sees "
          "them (z up)");
  }
  if (!best->valid)
    throw std::invalid_argument(
        "no physical pose fits these points: in the best fit " + best->why_invalid +
        "; check that world x is to the right and y away from the camera (as the camera sees "
        "them, z up) and that every pixel belongs to its world point");

  ExtrinsicEstimate e;
  e.num_points = world_xy.size();
  e.rvec = cv::Vec3d(best->rvec.at<double>(0), best->rvec.at<double>(1), best->rvec.at<double>(2));
  e.tvec = cv::Vec3d(best->tvec.at<double>(0), best->tvec.at<double>(1), best->tvec.at<double>(2));
  cv::Matx33d optical_R_world;
  cv::Rodrigues(e.rvec, optical_R_world);
  e.world_R_optical = optical_R_world.t();
  e.position = -(e.world_R_optical * e.tvec);
  e.camera_height = e.position[2];
  e.reprojection_rms_px = best->rms;
  e.reprojection_max_px = best->max_err;

  const cv::Vec3d z_opt(e.world_R_optical(0, 2), e.world_R_optical(1, 2), e.world_R_optical(2, 2));
  const double tilt = std::acos(std::clamp(-z_opt[2], -1.0, 1.0));
  const double horizontal = std::hypot(z_opt[0], z_opt[1]);
  const double yaw = horizontal > 1e-12 ? std::atan2(-z_opt[0], z_opt[1]) : 0.0;
  const cv::Matx33d ideal = idealWorldROptical(tilt);
  const cv::Matx33d roll_R = ideal.t() * rotZ(-yaw) * e.world_R_optical;
  const double roll = std::atan2(roll_R(1, 0), roll_R(0, 0));
  const cv::Matx33d residual = ideal.t() * e.world_R_optical;
  const double trace = residual(0, 0) + residual(1, 1) + residual(2, 2);
  e.tilt_deg = tilt * kRadToDeg;
  e.yaw_deg = yaw * kRadToDeg;
  e.roll_deg = roll * kRadToDeg;
  e.residual_rotation_deg = std::acos(std::clamp((trace - 1.0) / 2.0, -1.0, 1.0)) * kRadToDeg;
  return e;
}

std::string extrinsicsYaml(const ExtrinsicEstimate& e, const std::string& comment) {
  std::ostringstream s;
  if (!comment.empty()) {
    std::istringstream lines(comment);
    std::string line;
    while (std::getline(lines, line)) s << "# " << line << "\n";
  }
  s << "# Read by the stack: the camera is modelled at (0, 0, camera_height),\n"
       "# rotated about world x only, camera_tilt_deg from the downward vertical.\n";
  s << "camera_height: " << fmt(e.camera_height, 9) << "\n";
  s << "camera_tilt_deg: " << fmt(e.tilt_deg, 9) << "\n";
  s << "# Information: how far the measured pose is from that model, and the fit quality.\n";
  s << "camera_yaw_deg: " << fmt(e.yaw_deg, 9) << "\n";
  s << "camera_roll_deg: " << fmt(e.roll_deg, 9) << "\n";
  s << "camera_x: " << fmt(e.cameraX(), 9) << "\n";
  s << "camera_y: " << fmt(e.cameraY(), 9) << "\n";
  s << "reprojection_rms_px: " << fmt(e.reprojection_rms_px, 6) << "\n";
  return s.str();
}

void writeExtrinsicsYaml(const std::string& path, const ExtrinsicEstimate& e,
                         const std::string& comment) {
  writeTextFile(path, extrinsicsYaml(e, comment));
}

std::string describeExtrinsics(const ExtrinsicEstimate& e) {
  std::ostringstream s;
  s << "camera pose from " << e.num_points << " floor points:\n"
    << "  height (z)          " << fmt(e.camera_height, 4) << " m\n"
    << "  tilt                " << fmt(e.tilt_deg, 3) << " deg from the downward vertical\n"
    << "  yaw about world z   " << fmt(e.yaw_deg, 3) << " deg (ideal 0)\n"
    << "  roll about the axis " << fmt(e.roll_deg, 3) << " deg (ideal 0)\n"
    << "  offset x, y         " << fmt(e.cameraX(), 4) << ", " << fmt(e.cameraY(), 4)
    << " m from the world origin (ideal 0, 0)\n"
    << "  residual rotation   " << fmt(e.residual_rotation_deg, 3)
    << " deg away from a rotation about world x only\n"
    << "  reprojection error  " << fmt(e.reprojection_rms_px, 3) << " px RMS, "
    << fmt(e.reprojection_max_px, 3) << " px max\n";
  return s.str();
}

cv::FileStorage openYaml(const std::string& path) { return openYamlText(readTextFile(path), path); }

namespace {

cv::Point2d readPair(const cv::FileNode& node, const std::string& where, bool allow_zero_z) {
  const std::string expected = allow_zero_z ? "[x, y] (or [x, y, 0])" : "[u, v]";
  if (node.empty() || !node.isSeq())
    throw std::runtime_error(where + " is missing or not a list; expected " + expected);
  const std::size_t n = node.size();
  if (!(n == 2 || (allow_zero_z && n == 3)))
    throw std::runtime_error(where + " has " + std::to_string(n) + " values; expected " + expected);
  double v[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const cv::FileNode item = node[static_cast<int>(i)];
    if (!item.isReal() && !item.isInt())
      throw std::runtime_error(where + " value " + std::to_string(i) + " is not a number");
    v[i] = static_cast<double>(item);
  }
  if (n == 3 && v[2] != 0.0)
    throw std::runtime_error(where + " has z = " + fmt(v[2]) +
                             "; the points must lie on the floor (z = 0)");
  return {v[0], v[1]};
}

}  // namespace

std::vector<FloorPoint> readFloorPoints(const std::string& path) {
  cv::FileStorage fs = openYaml(path);
  const cv::FileNode list = fs["points"];
  if (list.empty() || !list.isSeq())
    throw std::runtime_error("'" + path + "' has no list 'points' (points: [{world: [x, y], pixel: [u, v]}, ...])");
  std::vector<FloorPoint> points;
  for (int i = 0; i < static_cast<int>(list.size()); ++i) {
    const cv::FileNode entry = list[i];
    const std::string where = "'" + path + "' points[" + std::to_string(i) + "]";
    if (!entry.isMap()) throw std::runtime_error(where + " is not a map {world: [x, y], pixel: [u, v]}");
    FloorPoint p;
    p.world = readPair(entry["world"], where + " world", true);
    p.pixel = readPair(entry["pixel"], where + " pixel", false);
    points.push_back(p);
  }
  return points;
}

}  // namespace omni_vision
