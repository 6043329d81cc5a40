#include "omni_vision/marker_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "omni_description/box_corner.hpp"
#include "omni_vision/ball_silhouette.hpp"

namespace omni_vision {
namespace {

constexpr int kBlue = 1, kGreen = 2;
constexpr int kMaxForeignPixels = 3;  // of the ball's colour near a ball, not its own: it is not measured

bool hueIn(double hue, double lo, double hi) {
  return lo <= hi ? (hue >= lo && hue <= hi) : (hue >= lo || hue <= hi);
}

// 8-connected components of a window's mask; label 0 is the background, so areas[0] and
// boxes[0] are unused.
struct Components {
  cv::Mat labels;  // CV_32S, the window's size
  std::vector<int> areas{0};
  std::vector<cv::Rect> boxes{cv::Rect()};
};

// Labelling of a small window by flood fill. OpenCV's connectedComponents would dispatch to
// its thread pool, whose wake-up costs more than the whole window.
Components labelComponents(const cv::Mat& mask) {
  Components c;
  c.labels = cv::Mat(mask.size(), CV_32S, cv::Scalar(0));
  cv::Mat& labels = c.labels;
  int next = 0;
  std::vector<cv::Point> stack;
  for (int y0 = 0; y0 < mask.rows; ++y0)
    for (int x0 = 0; x0 < mask.cols; ++x0) {
      if (!mask.at<std::uint8_t>(y0, x0) || labels.at<int>(y0, x0)) continue;
      const int label = ++next;
      int area = 0, x_min = x0, x_max = x0, y_min = y0, y_max = y0;
      stack.assign(1, cv::Point(x0, y0));
      labels.at<int>(y0, x0) = label;
      while (!stack.empty()) {
        const cv::Point p = stack.back();
        stack.pop_back();
        ++area;
        x_min = std::min(x_min, p.x);
        x_max = std::max(x_max, p.x);
        y_min = std::min(y_min, p.y);
        y_max = std::max(y_max, p.y);
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = p.x + dx, y = p.y + dy;
            if (x < 0 || y < 0 || x >= mask.cols || y >= mask.rows) continue;
            if (!mask.at<std::uint8_t>(y, x) || labels.at<int>(y, x)) continue;
            labels.at<int>(y, x) = label;
            stack.emplace_back(x, y);
          }
      }
      c.areas.push_back(area);
      c.boxes.emplace_back(x_min, y_min, x_max - x_min + 1, y_max - y_min + 1);
    }
  return c;
}

// `range` grown by `margin` degrees of hue each way, at half its saturation and value minimums:
// colours near the ball's, whose edge next to the ball blends into the ball's range.
HsvRange nearRange(const HsvRange& range, double margin) {
  HsvRange r = range;
  const double width = range.hue_min <= range.hue_max ? range.hue_max - range.hue_min : 360.0 - range.hue_min + range.hue_max;
  if (width + 2.0 * margin >= 360.0) {
    r.hue_min = 0.0;
    r.hue_max = 360.0;
  } else {
    r.hue_min = std::fmod(range.hue_min - margin + 360.0, 360.0);
    r.hue_max = std::fmod(range.hue_max + margin, 360.0);
  }
  r.sat_min = range.sat_min / 2;
  r.val_min = range.val_min / 2;
  return r;
}

// Over `patch` (image coordinates; `labels` covers `window`): marks the ball's own pixels in
// `member`, and returns the count of those of something else of its colour or one near it:
// another component of `ball`, or (with `near`) a pixel of `near` outside `ball`'s hues more
// than kOwnEdge px from the ball's own (nearer, it is where the two blend).
int markBallAndNeighbours(const cv::Mat& bgr, const cv::Rect& window, const cv::Mat& labels, int label,
                          const cv::Rect& patch, const HsvRange& ball, const std::optional<HsvRange>& near,
                          cv::Mat& member) {
  constexpr int kOwnEdge = 2;
  member = cv::Mat(patch.size(), CV_8U, cv::Scalar(0));
  auto labelAt = [&](const cv::Point& image_px) {
    const cv::Point w = image_px - window.tl();
    return w.x >= 0 && w.y >= 0 && w.x < window.width && w.y < window.height ? labels.at<int>(w) : 0;
  };
  int count = 0;
  for (int y = 0; y < patch.height; ++y)
    for (int x = 0; x < patch.width; ++x) {
      const cv::Point at(patch.x + x, patch.y + y);
      const int l = labelAt(at);
      if (l == label) {
        member.at<std::uint8_t>(y, x) = 255;
        continue;
      }
      if (l != 0) {
        ++count;
        continue;
      }
      if (!near) continue;  // no margin: the ball's own colour only
      // Of a near hue, not the ball's own: a mix of the ball and the floor (its blurred or
      // blended edge) keeps the ball's hue, however far blur spreads it.
      const cv::Vec3b& p = bgr.at<cv::Vec3b>(at);
      double h, sat, val;
      bgrToHsv(p[0], p[1], p[2], h, sat, val);
      if (!near->contains(h, sat, val) || hueIn(h, ball.hue_min, ball.hue_max)) continue;
      bool own = false;
      for (int dy = -kOwnEdge; dy <= kOwnEdge && !own; ++dy)
        for (int dx = -kOwnEdge; dx <= kOwnEdge && !own; ++dx) own = labelAt(at + cv::Point(dx, dy)) == label;
      if (!own) ++count;
    }
  return count;
}

// The label at `at`, or the nearest one within a few pixels; 0 when none. Not simply the
// largest component, so that a marker next to a bigger ball of its colour is still measured.
int componentNear(const cv::Mat& labels, const cv::Point& at) {
  int best = 0;
  for (int r = 0; r <= 4 && best == 0; ++r)
    for (int dy = -r; dy <= r && best == 0; ++dy)
      for (int dx = -r; dx <= r && best == 0; ++dx) {
        const cv::Point q(at.x + dx, at.y + dy);
        if (q.x >= 0 && q.y >= 0 && q.x < labels.cols && q.y < labels.rows) best = labels.at<int>(q);
      }
  return best;
}

// Coverage-weighted centroid over component `label` (bounding box `box`, window coordinates)
// and a one-pixel ring around it: a pixel that the ball half covers counts half, judged by its
// saturation against the ball's core. Saturation, unlike brightness or chroma, does not change
// over a shaded ball, so the lit side does not pull the centroid. This removes the half-pixel
// quantisation of a plain binary centroid. False when the blob's mean hue is outside `range`.
bool weightedCentroid(const cv::Mat& bgr, const cv::Rect& window, const cv::Mat& labels, int label,
                      const cv::Rect& box, const HsvRange& range, Blob& blob) {
  double ref = 0.0;
  double hue_x = 0.0, hue_y = 0.0;  // circular mean hue of the blob
  for (int y = box.y; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (labels.at<int>(y, x) != label) continue;
      const cv::Vec3b& p = bgr.at<cv::Vec3b>(window.y + y, window.x + x);
      double h, s, v;
      bgrToHsv(p[0], p[1], p[2], h, s, v);
      ref = std::max(ref, s);
    }
  if (ref <= 0.0) return false;
  const double widen = 20.0;
  const HsvRange hue_only{range.hue_min - widen < 0 ? range.hue_min - widen + 360 : range.hue_min - widen,
                          range.hue_max + widen > 360 ? range.hue_max + widen - 360 : range.hue_max + widen,
                          0, 255, 0, 255};
  double sw = 0.0, sx = 0.0, sy = 0.0;
  const cv::Rect ring = (box + cv::Size(2, 2) - cv::Point(1, 1)) & cv::Rect(0, 0, window.width, window.height);
  for (int y = ring.y; y < ring.y + ring.height; ++y)
    for (int x = ring.x; x < ring.x + ring.width; ++x) {
      const int l = labels.at<int>(y, x);
      if (l != label && l != 0) continue;
      const cv::Vec3b& p = bgr.at<cv::Vec3b>(window.y + y, window.x + x);
      double h, s, v;
      bgrToHsv(p[0], p[1], p[2], h, s, v);
      if (l != label && !hue_only.contains(h, s, v)) continue;
      // Saturated pixels of nearby hues vote for the blob's hue, in or out of the range: a
      // ball of a nearby colour has its mean outside the range even if noise lets some of
      // its pixels in, and a marker merged with such a ball is no longer one colour. (The
      // floor, of other hues and lower saturation, has no vote.)
      if (s >= range.sat_min && v >= range.val_min) {
        hue_x += s * std::cos(h * M_PI / 180.0);
        hue_y += s * std::sin(h * M_PI / 180.0);
      }
      const double w = std::min(1.0, s / ref);
      sw += w;
      sx += w * (window.x + x);
      sy += w * (window.y + y);
    }
  double mean_hue = std::atan2(hue_y, hue_x) * 180.0 / M_PI;
  if (mean_hue < 0.0) mean_hue += 360.0;
  if (!hueIn(mean_hue, range.hue_min, range.hue_max)) return false;
  if (sw <= 0.0) return false;
  blob.centroid = cv::Point2d(sx / sw, sy / sw);
  blob.area = sw;
  blob.box = box + window.tl();
  return true;
}

}  // namespace

bool HsvRange::contains(double hue, double sat, double val) const {
  return hueIn(hue, hue_min, hue_max) && sat >= sat_min && sat <= sat_max && val >= val_min &&
         val <= val_max;
}

std::string validate(const HsvRange& r, const std::string& name) {
  std::ostringstream s;
  auto bad = [&](const std::string& what, double v, const char* allowed) {
    s << "parameter '" << name << "_" << what << "' is " << v << "; allowed: " << allowed;
    return s.str();
  };
  if (!(r.hue_min >= 0.0 && r.hue_min <= 360.0)) return bad("hue_min", r.hue_min, "0 ... 360");
  if (!(r.hue_max >= 0.0 && r.hue_max <= 360.0)) return bad("hue_max", r.hue_max, "0 ... 360");
  if (r.sat_min < 0 || r.sat_min > 255) return bad("sat_min", r.sat_min, "0 ... 255");
  if (r.sat_max < r.sat_min || r.sat_max > 255) return bad("sat_max", r.sat_max, "sat_min ... 255");
  if (r.val_min < 0 || r.val_min > 255) return bad("val_min", r.val_min, "0 ... 255");
  if (r.val_max < r.val_min || r.val_max > 255) return bad("val_max", r.val_max, "val_min ... 255");
  return {};
}

std::string validate(const TrackerConfig& c) {
  for (const std::string& e : {validate(c.blue, "blue"), validate(c.green, "green")})
    if (!e.empty()) return e;
  std::ostringstream s;
  if (c.min_area < 1) s << "parameter 'min_area' is " << c.min_area << "; allowed: >= 1";
  else if (!(c.size_tolerance >= 1.0 && std::isfinite(c.size_tolerance))) s << "parameter 'size_tolerance' is " << c.size_tolerance << "; allowed: >= 1";
  else if (!(c.min_fill >= 0.0 && c.min_fill <= 1.0)) s << "parameter 'min_fill' is " << c.min_fill << "; allowed: 0 ... 1";
  else if (!(c.pair_tolerance > 0.0)) s << "parameter 'pair_tolerance' is " << c.pair_tolerance << "; allowed: > 0";
  else if (!(c.centroid_sigma > 0.0 && std::isfinite(c.centroid_sigma)))
    s << "parameter 'centroid_sigma' is " << c.centroid_sigma << "; allowed: a finite number > 0";
  else if (!(c.neighbour_hue_margin >= 0.0 && c.neighbour_hue_margin <= 90.0))
    s << "parameter 'neighbour_hue_margin' is " << c.neighbour_hue_margin << "; allowed: 0 ... 90 (deg)";
  return s.str();
}

double markerSpacing(const MarkerLayout& layout) { return (layout.heading - layout.centre).head<2>().norm(); }

std::string validate(const TrackerConfig& c, const MarkerLayout& layout) {
  if (std::string e = validate(c); !e.empty()) return e;
  const double spacing = markerSpacing(layout);
  if (c.pair_tolerance < spacing) return {};
  std::ostringstream s;
  s << "parameter 'pair_tolerance' is " << c.pair_tolerance << "; allowed: > 0 and < the balls' spacing "
    << spacing << " m (robot_description)";
  return s.str();
}

std::string checkFinite(const Detection& d) {
  if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.yaw)) return "non-finite pose";
  if (!d.covariance.allFinite()) return "non-finite covariance";
  return {};
}

void bgrToHsv(std::uint8_t b, std::uint8_t g, std::uint8_t r, double& hue, double& sat, double& val) {
  const int mx = std::max({b, g, r}), mn = std::min({b, g, r});
  val = mx;
  const double delta = mx - mn;
  sat = mx > 0 ? 255.0 * delta / mx : 0.0;
  if (delta <= 0.0) {
    hue = 0.0;
    return;
  }
  if (mx == r) hue = 60.0 * (g - b) / delta;
  else if (mx == g) hue = 120.0 + 60.0 * (b - r) / delta;
  else hue = 240.0 + 60.0 * (r - g) / delta;
  if (hue < 0.0) hue += 360.0;
}

MarkerTracker::MarkerTracker(const CameraModel& camera, const MarkerLayout& layout,
                             const TrackerConfig& config)
    : camera_(camera), layout_(layout) {
  if (!(layout_.radius > 0.0)) throw std::invalid_argument("marker radius must be > 0");
  if ((layout_.heading - layout_.centre).head<2>().norm() < 1e-3)
    throw std::invalid_argument("the heading marker must not sit above the centre marker");
  // Per image row, the smallest and largest image of a ball there: the coarse scan must not
  // step over the smallest, the search windows must hold the largest. Rows whose rays miss
  // the markers' plane (above the horizon) are never scanned.
  const auto& in = camera_.intrinsics();
  row_step_.assign(static_cast<std::size_t>(in.height), 0);
  row_radius_.assign(static_cast<std::size_t>(in.height), 0.0f);
  bool any = false;
  for (int v = 0; v < in.height; ++v) {
    double min_r = 1e9, max_r = 0.0;
    for (int i = 0; i <= 4; ++i) {
      const double r = expectedRadius({(in.width - 1) * i / 4.0, static_cast<double>(v)}, layout_.centre.z());
      if (r <= 0.0) continue;
      min_r = std::min(min_r, r);
      max_r = std::max(max_r, r);
    }
    if (max_r <= 0.0) continue;
    // A disc of radius r always holds a point of a square grid whose step is below r·√2.
    row_step_[static_cast<std::size_t>(v)] = std::clamp(static_cast<int>(std::floor(min_r * 1.2)), 1, 8);
    row_radius_[static_cast<std::size_t>(v)] = static_cast<float>(max_r);
    any = true;
  }
  if (!any) throw std::invalid_argument("the markers' plane is not in view of the camera");
  setConfig(config);
}

void MarkerTracker::setConfig(const TrackerConfig& config) {
  if (const std::string e = validate(config, layout_); !e.empty()) throw std::invalid_argument(e);
  config_ = config;
  buildLookupTable();
  have_last_ = false;
}

void MarkerTracker::buildLookupTable() {
  // 32 levels per channel; a bin is a candidate when any of its corners passes a range
  // widened by the bin's size, so that the coarse scan never misses what the exact test keeps.
  lut_.assign(32 * 32 * 32, 0);
  for (int b = 0; b < 32; ++b)
    for (int g = 0; g < 32; ++g)
      for (int r = 0; r < 32; ++r) {
        std::uint8_t bits = 0;
        const Eigen::Vector3i lo(b * 8, g * 8, r * 8), hi = lo + Eigen::Vector3i::Constant(7);  // <= 255
        for (int corner = 0; corner < 8; ++corner) {
          const Eigen::Vector3i bgr = omni_description::boxCorner(lo, hi, corner);
          double h, s, v;
          bgrToHsv(static_cast<std::uint8_t>(bgr[0]), static_cast<std::uint8_t>(bgr[1]),
                   static_cast<std::uint8_t>(bgr[2]), h, s, v);
          if (config_.blue.contains(h, s, v)) bits |= kBlue;
          if (config_.green.contains(h, s, v)) bits |= kGreen;
        }
        lut_[static_cast<std::size_t>((b << 10) | (g << 5) | r)] = bits;
      }
}

void MarkerTracker::scan(const cv::Mat& bgr, const cv::Rect& area, std::vector<cv::Point>& blue,
                         std::vector<cv::Point>& green) const {
  int y = area.y;
  while (y < area.y + area.height) {
    const int step = row_step_[static_cast<std::size_t>(y)];
    if (step == 0) {
      ++y;
      continue;
    }
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = area.x + step / 2; x < area.x + area.width; x += step) {
      const cv::Vec3b& p = row[x];
      const std::uint8_t bits = lut_[static_cast<std::size_t>(((p[0] >> 3) << 10) | ((p[1] >> 3) << 5) | (p[2] >> 3))];
      if (!bits) continue;
      if (bits & kBlue) blue.emplace_back(x, y);
      if (bits & kGreen) green.emplace_back(x, y);
    }
    y += step;
  }
}

Eigen::Matrix2d MarkerTracker::planeCovariance(const Blob& blob, double plane_z) const {
  const Eigen::Matrix2d j = camera_.planeJacobian(blob.centroid, plane_z);
  return config_.centroid_sigma * config_.centroid_sigma * j * j.transpose();
}

double MarkerTracker::expectedRadius(const cv::Point2d& pixel, double plane_z) const {
  Eigen::Vector3d w;
  if (!camera_.pixelToPlane(pixel, plane_z, w)) return 0.0;
  return camera_.sphereRadiusPx(w, layout_.radius);
}

cv::Mat MarkerTracker::threshold(const cv::Mat& bgr, const cv::Rect& window, const HsvRange& range,
                                 int colour) const {
  // The lookup table first rules out most pixels; the rest get the exact HSV test.
  cv::Mat mask(window.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < window.height; ++y) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(window.y + y) + window.x;
    std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < window.width; ++x) {
      const cv::Vec3b& p = row[x];
      if (!(lut_[static_cast<std::size_t>(((p[0] >> 3) << 10) | ((p[1] >> 3) << 5) | (p[2] >> 3))] & colour))
        continue;
      double h, s, v;
      bgrToHsv(p[0], p[1], p[2], h, s, v);
      m[x] = range.contains(h, s, v) ? 255 : 0;
    }
  }
  return mask;
}

bool MarkerTracker::ballShaped(int area, const cv::Rect& box) const {
  if (area < config_.min_area) return false;
  const double fill = static_cast<double>(area) / box.area();
  if (fill < config_.min_fill) return false;
  const double aspect = static_cast<double>(std::max(box.width, box.height)) / std::min(box.width, box.height);
  return aspect <= 2.0;  // a ball is round
}

bool MarkerTracker::measure(const cv::Mat& bgr, const cv::Rect& window, const cv::Point& seed,
                            const HsvRange& range, int colour, double plane_z, Blob& blob) const {
  blob.silhouette = false;
  const Components components = labelComponents(threshold(bgr, window, range, colour));
  const int label = componentNear(components.labels, seed - window.tl());
  if (label == 0) return false;
  const cv::Rect box = components.boxes[static_cast<std::size_t>(label)];
  if (!ballShaped(components.areas[static_cast<std::size_t>(label)], box)) return false;
  // A ball cut by the window, or whose edge may reach past the image's border, is not whole.
  const cv::Rect edge = cv::Rect(box.x - kSilhouetteEdgeReach, box.y - kSilhouetteEdgeReach,
                                 box.width + 2 * kSilhouetteEdgeReach, box.height + 2 * kSilhouetteEdgeReach) +
                        window.tl();
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  const bool cut = box.x == 0 || box.y == 0 || box.br().x == window.width || box.br().y == window.height;
  if (cut || (edge & image) != edge) return false;
  const int reach = kSilhouetteReach;
  const cv::Rect patch =
      (cv::Rect(box.x - reach, box.y - reach, box.width + 2 * reach, box.height + 2 * reach) + window.tl()) & image;
  cv::Mat member;
  // Another object of the ball's colour, or of one near it, within the reach of the edge fit:
  // the ball's edge on that side is not against the background (or blends into its range), and
  // neither centroid is good to the fraction of a pixel the heading needs (at the seed camera a
  // fifth of a pixel is a degree). A few stray pixels (noise) do not count.
  const std::optional<HsvRange> near_range =
      config_.neighbour_hue_margin > 0.0 ? std::optional<HsvRange>(nearRange(range, config_.neighbour_hue_margin))
                                         : std::nullopt;
  if (markBallAndNeighbours(bgr, window, components.labels, label, patch, range, near_range, member) >=
      kMaxForeignPixels)
    return false;
  // The hue vote and, for the earlier method, its centroid.
  if (!weightedCentroid(bgr, window, components.labels, label, box, range, blob)) return false;
  if (config_.centroid == CentroidMethod::SaturationWeighted) return true;
  Eigen::Vector3d near;
  if (!camera_.pixelToPlane(blob.centroid, plane_z, near)) return false;
  // Where the fit finds no ball model (too few pixels, a flat clipped disc, a blurred image)
  // the weighted centroid stands, placed as before: a fit never costs a detection. The area
  // stays the weighted one, for the size check.
  SilhouetteCentroid s;
  blob.silhouette = fitSilhouette(bgr, member, patch.tl(), silhouetteShape(camera_, near, layout_.radius), blob.centroid, s);
  if (blob.silhouette) blob.centroid = s.centre;
  return true;
}

bool MarkerTracker::candidateAt(const cv::Mat& bgr, const cv::Point& pixel, const HsvRange& range,
                                int colour, double plane_z, Candidate& out) const {
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  const int row = std::clamp(pixel.y, 0, bgr.rows - 1);
  const double r = std::max<double>(row_radius_[static_cast<std::size_t>(row)], 1.0);
  const int reach = static_cast<int>(std::ceil(2.0 * r)) + 3;
  const cv::Rect window = cv::Rect(pixel.x - reach, pixel.y - reach, 2 * reach + 1, 2 * reach + 1) & image;
  if (window.area() == 0 || !measure(bgr, window, pixel, range, colour, plane_z, out.blob)) return false;
  const bool placed = out.blob.silhouette
                          ? sphereCentreOnPlane(camera_, out.blob.centroid, layout_.radius, plane_z, out.world)
                          : camera_.pixelToPlane(out.blob.centroid, plane_z, out.world);
  if (!placed) return false;
  // Noise removal by size: a ball at this place has a known image size.
  const double expected_r = camera_.sphereRadiusPx(out.world, layout_.radius);
  const double expected = std::max(1.0, M_PI * expected_r * expected_r);
  return out.blob.area >= expected / config_.size_tolerance && out.blob.area <= expected * config_.size_tolerance;
}

void MarkerTracker::collect(const cv::Mat& bgr, const std::vector<cv::Point>& seeds,
                            const HsvRange& range, int colour, double plane_z,
                            std::vector<Candidate>& out) const {
  std::vector<cv::Rect> done;
  for (const cv::Point& seed : seeds) {
    bool covered = false;
    for (const cv::Rect& r : done)
      if (r.contains(seed)) {
        covered = true;
        break;
      }
    if (covered) continue;
    Candidate c;
    const bool ok = candidateAt(bgr, seed, range, colour, plane_z, c);
    const int step = std::max(1, row_step_[static_cast<std::size_t>(seed.y)]);
    if (c.blob.box.area() > 0)
      done.push_back(c.blob.box + cv::Size(2 * step + 2, 2 * step + 2) - cv::Point(step + 1, step + 1));
    else
      done.push_back(cv::Rect(seed.x - step, seed.y - step, 2 * step + 1, 2 * step + 1));
    if (!ok) continue;
    bool duplicate = false;
    for (const Candidate& other : out)
      if (cv::norm(other.blob.centroid - c.blob.centroid) < 1.0) duplicate = true;
    if (!duplicate) out.push_back(c);
  }
}

Detection MarkerTracker::choosePair(const std::vector<Candidate>& blue,
                                    const std::vector<Candidate>& green) const {
  Detection d;
  if (blue.empty() || green.empty()) {
    d.reason = blue.empty() ? "no blue ball" : "no green ball";
    return d;
  }
  const Eigen::Vector2d offset = (layout_.heading - layout_.centre).head<2>();
  const double spacing = offset.norm();
  int found = 0;
  const Candidate *best_b = nullptr, *best_g = nullptr;
  for (const Candidate& b : blue)
    for (const Candidate& g : green) {
      const double dist = (g.world - b.world).head<2>().norm();
      if (std::abs(dist - spacing) > config_.pair_tolerance) continue;
      ++found;
      best_b = &b;
      best_g = &g;
    }
  if (found == 0) {
    d.reason = "no blue/green pair at the robot's spacing";
    return d;
  }
  if (found > 1) {
    d.reason = "ambiguous: several pairs fit";
    return d;
  }
  const Eigen::Vector2d bw = best_b->world.head<2>(), gw = best_g->world.head<2>();
  const Eigen::Vector2d along = gw - bw;
  d.yaw = std::atan2(along.y(), along.x()) - std::atan2(offset.y(), offset.x());
  d.yaw = std::remainder(d.yaw, 2.0 * M_PI);
  const Eigen::Rotation2Dd rot(d.yaw);
  const Eigen::Vector2d base = bw - rot * layout_.centre.head<2>();
  d.x = base.x();
  d.y = base.y();

  // Covariance from the centroid noise through the exact camera model.
  const Eigen::Matrix2d sb = planeCovariance(best_b->blob, layout_.centre.z());
  const Eigen::Matrix2d sg = planeCovariance(best_g->blob, layout_.heading.z());
  const double length = along.norm();
  const Eigen::Vector2d normal(-along.y() / length, along.x() / length);
  d.covariance.topLeftCorner<2, 2>() = sb;
  d.covariance(2, 2) = normal.dot((sb + sg) * normal) / (length * length);
  const Eigen::Vector2d cross = -sb * normal / length;
  d.covariance.block<2, 1>(0, 2) = cross;
  d.covariance.block<1, 2>(2, 0) = cross.transpose();
  d.centre = best_b->blob;
  d.heading = best_g->blob;
  // A degenerate camera geometry (a ray along the plane) gives no number: no pose then.
  d.reason = checkFinite(d);
  d.valid = d.reason.empty();
  return d;
}

Detection MarkerTracker::search(const cv::Mat& bgr, const std::vector<cv::Rect>& areas) {
  std::vector<cv::Point> blue_seeds, green_seeds;
  for (const cv::Rect& a : areas) scan(bgr, a, blue_seeds, green_seeds);
  std::vector<Candidate> blue, green;
  collect(bgr, blue_seeds, config_.blue, kBlue, layout_.centre.z(), blue);
  collect(bgr, green_seeds, config_.green, kGreen, layout_.heading.z(), green);
  return choosePair(blue, green);
}

Detection MarkerTracker::process(const cv::Mat& bgr) {
  const auto& in = camera_.intrinsics();
  if (bgr.empty() || bgr.type() != CV_8UC3 || bgr.cols != in.width || bgr.rows != in.height) {
    Detection d;
    d.reason = "image is not BGR8 at the camera's size";
    have_last_ = false;
    return d;
  }
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  if (config_.use_roi && have_last_) {
    // Near the last detection: each ball is measured in a window around where it was,
    // which holds a motion of about a ball diameter between frames.
    Candidate b, g;
    const cv::Point bp(std::lround(last_.centre.centroid.x), std::lround(last_.centre.centroid.y));
    const cv::Point gp(std::lround(last_.heading.centroid.x), std::lround(last_.heading.centroid.y));
    const bool centre_seen = candidateAt(bgr, bp, config_.blue, kBlue, layout_.centre.z(), b);
    if (centre_seen && candidateAt(bgr, gp, config_.green, kGreen, layout_.heading.z(), g)) {
      Detection d = choosePair({b}, {g});
      if (d.valid) {
        d.used_roi = true;
        last_ = d;
        position_only_frames_ = 0;
        return d;
      }
    }
    Detection d = search(bgr, {image});
    if (d.valid) {
      last_ = d;
      position_only_frames_ = 0;
      return d;
    }
    // The centre ball where it was, the heading ball lost: its position alone, with no heading.
    // Off base_link's axis the position would need the heading, which is what is missing.
    if (centre_seen && layout_.centre.head<2>().norm() < 1e-3 && position_only_frames_ < kMaxPositionOnlyFrames) {
      ++position_only_frames_;
      d.position_only = true;
      d.used_roi = true;
      d.x = b.world.x() - layout_.centre.x();
      d.y = b.world.y() - layout_.centre.y();
      d.yaw = last_.yaw;
      d.covariance.setZero();
      d.covariance.topLeftCorner<2, 2>() = planeCovariance(b.blob, layout_.centre.z());
      d.centre = b.blob;
      if (!checkFinite(d).empty()) d.position_only = false;
      last_.centre = b.blob;  // the region of interest follows the centre ball
      have_last_ = d.position_only;
      return d;
    }
    have_last_ = false;
    return d;
  }
  Detection d = search(bgr, {image});
  have_last_ = d.valid;
  if (d.valid) {
    last_ = d;
    position_only_frames_ = 0;
  }
  return d;
}

cv::Mat MarkerTracker::masks(const cv::Mat& bgr) const {
  cv::Mat out(bgr.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b& p = bgr.at<cv::Vec3b>(y, x);
      double h, s, v;
      bgrToHsv(p[0], p[1], p[2], h, s, v);
      if (config_.blue.contains(h, s, v)) out.at<std::uint8_t>(y, x) = 255;
      else if (config_.green.contains(h, s, v)) out.at<std::uint8_t>(y, x) = 128;
    }
  return out;
}

}  // namespace omni_vision
