#include "omni_vision/colour_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

namespace omni_vision {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The kind of a refusal, for counting them over frames ("two candidate pairs ...": "two
// candidate pairs").
std::string kindOf(const std::string& reason) { return reason.substr(0, reason.find(':')); }

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

// The mean hue of each ball among `sightings` (where, hue) over `frames` frames: sightings
// within `radius` px of a ball's first are that ball, and a ball seen in fewer than half the
// frames is noise (in a dim, noisy image specks of any hue come and go).
std::vector<double> otherBalls(const std::vector<std::pair<cv::Point2d, double>>& sightings, double radius,
                               std::size_t frames) {
  std::vector<cv::Point2d> where;
  std::vector<Eigen::Vector2d> hue_sum;
  std::vector<std::size_t> seen;
  for (const auto& [p, hue] : sightings) {
    std::size_t i = 0;
    while (i < where.size() && cv::norm(where[i] - p) > radius) ++i;
    if (i == where.size()) {
      where.push_back(p);
      hue_sum.emplace_back(0.0, 0.0);
      seen.push_back(0);
    }
    hue_sum[i] += Eigen::Vector2d(std::cos(hue * M_PI / 180.0), std::sin(hue * M_PI / 180.0));
    ++seen[i];
  }
  std::vector<double> hues;
  for (std::size_t i = 0; i < hue_sum.size(); ++i) {
    if (2 * seen[i] < frames) continue;
    const double deg = std::atan2(hue_sum[i].y(), hue_sum[i].x()) * 180.0 / M_PI;
    hues.push_back(deg < 0.0 ? deg + 360.0 : deg);
  }
  return hues;
}

std::string describeRange(const HsvRange& r) {
  return format("hue %.1f ... %.1f deg, sat %.0f ... %.0f", r.hue_min, r.hue_max, r.sat_min, r.sat_max) +
         format(", val %.0f ... %.0f", r.val_min, r.val_max);
}

}  // namespace

double ColourCheck::rateLowerBound() const {
  if (frames == 0) return 0.0;
  const double n = static_cast<double>(frames), p = rate(), z = 1.96;
  const double centre = p + z * z / (2 * n);
  const double spread = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n));
  return (centre - spread) / (1 + z * z / n);
}

ColourCalibration::ColourCalibration(const CameraModel& camera, const MarkerLayout& layout, const MarkerHues& nominal,
                                     const TrackerConfig& base, const CalibrationOptions& options)
    : camera_(camera), layout_(layout), nominal_(nominal), base_(base), options_(options) {
  if (const std::string e = validate(base, layout); !e.empty()) throw std::invalid_argument(e);
  if (const std::string e = validate(options.blobs); !e.empty()) throw std::invalid_argument(e);
  if (!(options.core_radius > 0.0 && options.core_radius <= 1.0))
    throw std::invalid_argument("core_radius must be in (0, 1]");
  base_tracker_ = std::make_unique<MarkerTracker>(camera_, layout_, base_);
  fit_.reason = "no frames yet";
}

ColourCalibration::~ColourCalibration() = default;
ColourCalibration::ColourCalibration(ColourCalibration&&) noexcept = default;
ColourCalibration& ColourCalibration::operator=(ColourCalibration&&) noexcept = default;

PairSearch ColourCalibration::addFrame(const cv::Mat& bgr) {
  const std::vector<ColourBlob> blobs = findColourBlobs(bgr, camera_, layout_, options_.blobs);
  Frame f;
  f.search = findMarkerPair(blobs, layout_, nominal_, options_.pairs);
  f.blobs = static_cast<int>(blobs.size());
  if (f.search.found) {
    const ColourBlob& c = blobs[static_cast<std::size_t>(f.search.centre)];
    const ColourBlob& h = blobs[static_cast<std::size_t>(f.search.heading)];
    f.centre_px = c.centroid;
    f.heading_px = h.centroid;
    f.spacing = f.search.spacing;
    const auto core = [&](const ColourBlob& b) {
      const double r = std::sqrt(b.expected_area / M_PI);
      return blobCore(bgr, b, std::max(1.0, options_.core_radius * r), options_.blobs);
    };
    f.centre_core = core(c);
    f.heading_core = core(h);
    for (std::size_t i = 0; i < blobs.size(); ++i)
      if (blobs[i].ballLike() && static_cast<int>(i) != f.search.centre && static_cast<int>(i) != f.search.heading)
        f.others.emplace_back(blobs[i].centroid, blobs[i].hue);
  }
  // The floor: every pixel away from the blobs (and their mixed edges).
  cv::Mat away(bgr.size(), CV_8U, cv::Scalar(1));
  for (const ColourBlob& b : blobs) {
    const cv::Rect grown = cv::Rect(b.box.x - 2, b.box.y - 2, b.box.width + 4, b.box.height + 4) &
                           cv::Rect(0, 0, bgr.cols, bgr.rows);
    away(grown).setTo(0);
  }
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    const std::uint8_t* keep = away.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      if (!keep[x]) continue;
      double h, s, v;
      bgrToHsv(row[x][0], row[x][1], row[x][2], h, s, v);
      floor_.add({static_cast<float>(h), static_cast<float>(s), static_cast<float>(v)});
    }
  }
  floor_.addFrame();
  frames_.push_back(std::move(f));
  return frames_.back().search;
}

const ColourFit& ColourCalibration::fit() {
  ColourFit fit;
  fit.config = base_;
  fit.frames = frames_.size();
  fitted_tracker_.reset();
  check_ = ColourCheck{};
  if (frames_.empty()) {
    fit.reason = "no frames";
    return fit_ = fit;
  }
  std::vector<double> cx, cy, hx, hy, blobs, balls;
  std::map<std::string, std::pair<std::size_t, std::string>> refusals;  // kind -> count, first reason
  for (const Frame& f : frames_) {
    blobs.push_back(f.blobs);
    balls.push_back(f.search.ball_like);
    if (!f.search.found) {
      auto& r = refusals[kindOf(f.search.reason)];
      if (r.first++ == 0) r.second = f.search.reason;
      continue;
    }
    cx.push_back(f.centre_px.x);
    cy.push_back(f.centre_px.y);
    hx.push_back(f.heading_px.x);
    hy.push_back(f.heading_px.y);
  }
  fit.blobs = static_cast<int>(median(blobs));
  fit.ball_like = static_cast<int>(median(balls));
  fit.centre_px = cv::Point2d(median(cx), median(cy));
  fit.heading_px = cv::Point2d(median(hx), median(hy));
  // The frames that saw the same two balls.
  std::vector<HsvPixel> centre_core, heading_core;
  std::vector<double> spacings;
  std::vector<std::pair<cv::Point2d, double>> others;
  for (const Frame& f : frames_) {
    if (!f.search.found || cv::norm(f.centre_px - fit.centre_px) > options_.same_place_px ||
        cv::norm(f.heading_px - fit.heading_px) > options_.same_place_px)
      continue;
    ++fit.frames_with_pair;
    centre_core.insert(centre_core.end(), f.centre_core.begin(), f.centre_core.end());
    heading_core.insert(heading_core.end(), f.heading_core.begin(), f.heading_core.end());
    others.insert(others.end(), f.others.begin(), f.others.end());
    spacings.push_back(f.spacing);
  }
  fit.spacing = median(spacings);
  const std::vector<double> other_hues = otherBalls(others, options_.same_place_px, fit.frames_with_pair);
  fit.other_balls = static_cast<int>(other_hues.size());
  const std::size_t n = frames_.size();
  if (fit.frames_with_pair < options_.min_found_fraction * n) {
    std::ostringstream s;
    if (!refusals.empty()) {
      const auto worst = std::max_element(refusals.begin(), refusals.end(), [](const auto& a, const auto& b) {
        return a.second.first < b.second.first;
      });
      s << worst->second.second << " (in " << worst->second.first << " of " << n << " frames)";
    } else {
      s << "the pair moved between frames (in " << n - fit.frames_with_pair << " of " << n
        << " frames elsewhere): the robot must stand still";
    }
    fit.reason = s.str();
    return fit_ = fit;
  }
  if (centre_core.empty() || heading_core.empty()) {
    fit.reason = "no pixel of a ball's own colour (the balls are too small in the image)";
    return fit_ = fit;
  }
  fit.centre_stats = ballColourStats(centre_core);
  fit.heading_stats = ballColourStats(heading_core);
  // Each other ball once, at its mean hue over the frames, and each marker for the other.
  std::vector<double> centre_others = other_hues, heading_others = other_hues;
  centre_others.push_back(fit.heading_stats.hue_mean);
  heading_others.push_back(fit.centre_stats.hue_mean);
  fit.centre = fitHsvRange(fit.centre_stats, centre_others, floor_, options_.margins);
  fit.heading = fitHsvRange(fit.heading_stats, heading_others, floor_, options_.margins);
  if (!fit.centre.ok || !fit.heading.ok) {
    fit.reason = !fit.centre.ok ? "centre ball (blue keys): " + fit.centre.reason
                                : "heading ball (green keys): " + fit.heading.reason;
    return fit_ = fit;
  }
  fit.config.blue = fit.centre.range;
  fit.config.green = fit.heading.range;
  if (const std::string e = validate(fit.config, layout_); !e.empty()) {
    fit.reason = "the fitted configuration is refused: " + e;
    return fit_ = fit;
  }
  fit.ok = true;
  fitted_tracker_ = std::make_unique<MarkerTracker>(camera_, layout_, fit.config);
  return fit_ = fit;
}

bool ColourCalibration::atBalls(const Detection& d) const {
  return d.valid && cv::norm(d.centre.centroid - fit_.centre_px) <= options_.same_place_px &&
         cv::norm(d.heading.centroid - fit_.heading_px) <= options_.same_place_px;
}

void ColourCalibration::check(const cv::Mat& bgr) {
  if (!fitted_tracker_) throw std::logic_error("check before a successful fit");
  // Each frame searched whole: what the tracker finds with no earlier pose to start from.
  fitted_tracker_->reset();
  base_tracker_->reset();
  const Detection d = fitted_tracker_->process(bgr);
  const Detection before = base_tracker_->process(bgr);
  ++check_.frames;
  if (atBalls(d)) ++check_.detected;
  else if (d.valid) ++check_.wrong;
  else check_.last_miss = d.reason;
  if (atBalls(before)) ++check_.base_detected;
}

std::string ColourCalibration::describeFit() const {
  const ColourFit& f = fit_;
  std::ostringstream s;
  s << format("%.0f frames: %.0f saturated blobs a frame, %.0f of them round and of a ball's size; ", f.frames,
              f.blobs, f.ball_like)
    << format("the marker pair in %.0f of them\n", f.frames_with_pair);
  if (f.frames_with_pair == 0) return s.str();
  s << format("  other balls in view: %.0f\n", f.other_balls);
  const auto ball = [&](const char* name, const cv::Point2d& px, const BallColourStats& st) {
    s << "  " << name
      << format(" at pixel (%.1f, %.1f):", px.x, px.y)
      << format(" hue %.1f +- %.1f deg, saturation %.0f (0.5 %%: %.0f),", st.hue_mean, st.hue_sigma, st.sat_median,
                st.sat_low)
      << format(" value %.0f (0.5 %%: %.0f), %.0f pixels\n", st.val_median, st.val_low,
                static_cast<double>(st.samples));
  };
  ball("centre ball (blue keys)", f.centre_px, f.centre_stats);
  ball("heading ball (green keys)", f.heading_px, f.heading_stats);
  s << format("  spacing %.4f m (the URDF's %.4f m, +- %.3f)\n", f.spacing, markerSpacing(layout_),
              options_.pairs.pair_tolerance);
  if (!f.ok) return s.str();
  const auto range = [&](const char* name, const RangeFit& r) {
    s << "  " << name << ": " << describeRange(r.range);
    if (r.hue_gap < 360.0) s << format("; %.0f deg of hue to the nearest other ball's", r.hue_gap);
    if (r.same_hue_balls > 0) s << format("; %.0f other ball(s) of this hue", r.same_hue_balls);
    s << format("; the floor's saturation there reaches %.0f\n", r.floor_sat);
  };
  s << "fitted ranges:\n";
  range("blue ", f.centre);
  range("green", f.heading);
  return s.str();
}

std::string ColourCalibration::describeCheck() const {
  const ColourCheck& c = check_;
  std::ostringstream s;
  s << format("check on %.0f fresh frames, each searched whole: detected in %.0f (%.1f %%, at least %.1f %% at 95 %% "
              "confidence), ",
              c.frames, c.detected, 100.0 * c.rate(), 100.0 * c.rateLowerBound())
    << format("a pose from anything else in %.0f; the ranges before detected %.1f %%\n", c.wrong, 100.0 * c.baseRate());
  if (c.detected < c.frames && !c.last_miss.empty()) s << "  last miss: " << c.last_miss << "\n";
  return s.str();
}

std::string ColourCalibration::confidence() const {
  if (!fit_.ok) return "refused: " + fit_.reason;
  if (!passed()) {
    std::ostringstream s;
    s << "failed: " << (check_.wrong ? "the tracker took something else for the robot"
                                     : format("the tracker detected in %.1f %% of the frames, below %.0f %%",
                                              100.0 * check_.rate(), 100.0 * options_.required_detection));
    return s.str();
  }
  std::vector<std::string> doubts;
  for (const auto& [name, r] : {std::pair<const char*, const RangeFit*>{"blue", &fit_.centre}, {"green", &fit_.heading}}) {
    if (r->hue_gap < 10.0)
      doubts.push_back(std::string(name) + format(": another ball's hue is %.1f deg beyond the range", r->hue_gap));
    if (r->same_hue_balls > 0)
      doubts.push_back(std::string(name) + format(": %.0f other ball(s) of its hue in view (the tracker tells them by "
                                                  "place and size)",
                                                  r->same_hue_balls));
    if (r->range.sat_min > r->sat_from_ball)
      doubts.push_back(std::string(name) + format(": the floor's saturation set sat_min %.0f, above the %.0f the ball "
                                                  "alone would give",
                                                  r->range.sat_min, r->sat_from_ball));
  }
  if (fit_.frames_with_pair < fit_.frames) doubts.push_back("not every frame showed the pair");
  if (doubts.empty()) return "sure: every check passed with margin";
  std::string s = "passed, with doubts:";
  for (const std::string& d : doubts) s += "\n  " + d;
  return s;
}

}  // namespace omni_vision
