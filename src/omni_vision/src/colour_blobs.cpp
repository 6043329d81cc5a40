#include "omni_vision/colour_blobs.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace omni_vision {

double hueDifference(double a, double b) {
  double d = std::fmod(b - a, 360.0);
  if (d <= -180.0) d += 360.0;
  if (d > 180.0) d -= 360.0;
  return d;
}

std::string validate(const BlobOptions& o) {
  std::ostringstream s;
  if (o.sat_min < 1 || o.sat_min > 255) s << "blob sat_min is " << o.sat_min << "; allowed: 1 ... 255";
  else if (o.val_min < 0 || o.val_min > 255) s << "blob val_min is " << o.val_min << "; allowed: 0 ... 255";
  else if (!(o.hue_step > 0.0 && o.hue_step < 180.0)) s << "blob hue_step is " << o.hue_step << "; allowed: (0, 180) deg";
  else if (o.min_area < 1) s << "blob min_area is " << o.min_area << "; allowed: >= 1";
  else if (!(o.size_tolerance >= 1.0 && std::isfinite(o.size_tolerance)))
    s << "blob size_tolerance is " << o.size_tolerance << "; allowed: >= 1";
  else if (!(o.min_fill >= 0.0 && o.min_fill <= 1.0)) s << "blob min_fill is " << o.min_fill << "; allowed: 0 ... 1";
  else if (!(o.max_aspect >= 1.0 && std::isfinite(o.max_aspect))) s << "blob max_aspect is " << o.max_aspect << "; allowed: >= 1";
  return s.str();
}

namespace {

bool saturated(const HsvPixel& p, const BlobOptions& o) { return p.sat >= o.sat_min && p.val >= o.val_min; }

cv::Mat toHsv(const cv::Mat& bgr) {
  cv::Mat hsv(bgr.size(), CV_32FC3);
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(y);
    cv::Vec3f* out = hsv.ptr<cv::Vec3f>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      double h, s, v;
      bgrToHsv(in[x][0], in[x][1], in[x][2], h, s, v);
      out[x] = cv::Vec3f(static_cast<float>(h), static_cast<float>(s), static_cast<float>(v));
    }
  }
  return hsv;
}

HsvPixel at(const cv::Mat& hsv, int x, int y) {
  const cv::Vec3f& p = hsv.at<cv::Vec3f>(y, x);
  return {p[0], p[1], p[2]};
}

}  // namespace

std::vector<ColourBlob> findColourBlobs(const cv::Mat& bgr, const CameraModel& camera, const MarkerLayout& layout,
                                        const BlobOptions& options) {
  if (const std::string e = validate(options); !e.empty()) throw std::invalid_argument(e);
  const CameraIntrinsics& in = camera.intrinsics();
  if (bgr.empty() || bgr.type() != CV_8UC3 || bgr.cols != in.width || bgr.rows != in.height)
    throw std::invalid_argument("the image is not BGR8 at the camera's size");
  const cv::Mat hsv = toHsv(bgr);
  cv::Mat labels(bgr.size(), CV_32S, cv::Scalar(0));
  std::vector<ColourBlob> blobs;
  std::vector<cv::Point> stack, members;
  int next = 0;
  for (int y0 = 0; y0 < hsv.rows; ++y0)
    for (int x0 = 0; x0 < hsv.cols; ++x0) {
      if (labels.at<int>(y0, x0) || !saturated(at(hsv, x0, y0), options)) continue;
      const int label = ++next;
      labels.at<int>(y0, x0) = label;
      stack.assign(1, cv::Point(x0, y0));
      members.clear();
      while (!stack.empty()) {
        const cv::Point p = stack.back();
        stack.pop_back();
        members.push_back(p);
        const HsvPixel here = at(hsv, p.x, p.y);
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = p.x + dx, y = p.y + dy;
            if (x < 0 || y < 0 || x >= hsv.cols || y >= hsv.rows || labels.at<int>(y, x)) continue;
            const HsvPixel q = at(hsv, x, y);
            if (!saturated(q, options) || std::abs(hueDifference(here.hue, q.hue)) >= options.hue_step) continue;
            labels.at<int>(y, x) = label;
            stack.emplace_back(x, y);
          }
      }
      if (static_cast<int>(members.size()) < options.min_area) continue;
      ColourBlob b;
      b.area = static_cast<int>(members.size());
      double sx = 0.0, sy = 0.0, hx = 0.0, hy = 0.0, ss = 0.0, sv = 0.0;
      int x_min = x0, x_max = x0, y_min = y0, y_max = y0;
      for (const cv::Point& p : members) {
        const HsvPixel q = at(hsv, p.x, p.y);
        sx += p.x;
        sy += p.y;
        hx += q.sat * std::cos(q.hue * M_PI / 180.0);
        hy += q.sat * std::sin(q.hue * M_PI / 180.0);
        ss += q.sat;
        sv += q.val;
        x_min = std::min(x_min, p.x);
        x_max = std::max(x_max, p.x);
        y_min = std::min(y_min, p.y);
        y_max = std::max(y_max, p.y);
      }
      const double n = b.area;
      b.centroid = cv::Point2d(sx / n, sy / n);
      b.box = cv::Rect(x_min, y_min, x_max - x_min + 1, y_max - y_min + 1);
      b.hue = std::atan2(hy, hx) * 180.0 / M_PI;
      if (b.hue < 0.0) b.hue += 360.0;
      // Circular standard deviation from the mean resultant length.
      const double resultant = std::min(1.0, std::hypot(hx, hy) / ss);
      b.hue_spread = std::sqrt(std::max(0.0, -2.0 * std::log(std::max(resultant, 1e-12)))) * 180.0 / M_PI;
      b.sat = ss / n;
      b.val = sv / n;
      const double fill = n / b.box.area();
      const double aspect = static_cast<double>(std::max(b.box.width, b.box.height)) / std::min(b.box.width, b.box.height);
      b.round = fill >= options.min_fill && aspect <= options.max_aspect;
      const bool on_centre = camera.pixelToPlane(b.centroid, layout.centre.z(), b.on_centre_plane);
      const bool on_heading = camera.pixelToPlane(b.centroid, layout.heading.z(), b.on_heading_plane);
      if (on_centre && on_heading) {
        const double r = camera.sphereRadiusPx(b.on_centre_plane, layout.radius);
        b.expected_area = std::max(1.0, M_PI * r * r);
        b.ball_sized = n >= b.expected_area / options.size_tolerance && n <= b.expected_area * options.size_tolerance;
      }
      blobs.push_back(b);
    }
  std::sort(blobs.begin(), blobs.end(), [](const ColourBlob& a, const ColourBlob& b) { return a.area > b.area; });
  return blobs;
}

std::vector<HsvPixel> blobCore(const cv::Mat& bgr, const ColourBlob& blob, double radius, const BlobOptions& options) {
  std::vector<HsvPixel> out;
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  const int reach = static_cast<int>(std::ceil(radius));
  const cv::Point c(static_cast<int>(std::lround(blob.centroid.x)), static_cast<int>(std::lround(blob.centroid.y)));
  const cv::Rect window = cv::Rect(c.x - reach, c.y - reach, 2 * reach + 1, 2 * reach + 1) & image;
  for (int y = window.y; y < window.y + window.height; ++y)
    for (int x = window.x; x < window.x + window.width; ++x) {
      if (std::hypot(x - blob.centroid.x, y - blob.centroid.y) > radius) continue;
      const cv::Vec3b& p = bgr.at<cv::Vec3b>(y, x);
      double h, s, v;
      bgrToHsv(p[0], p[1], p[2], h, s, v);
      const HsvPixel q{static_cast<float>(h), static_cast<float>(s), static_cast<float>(v)};
      if (saturated(q, options) && std::abs(hueDifference(blob.hue, h)) < options.hue_step) out.push_back(q);
    }
  return out;
}

}  // namespace omni_vision
