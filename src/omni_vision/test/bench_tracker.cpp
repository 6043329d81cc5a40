// Tracker speed on the same frames, beside two named baselines:
// - Baseline_OpenCvPipeline: the straightforward OpenCV way, for both colours: cvtColor to
//   HSV, inRange, a 3×3 morphological open, connectedComponentsWithStats;
// - Baseline_CopyFrame: one copy of the frame, the memory floor;
// - Baseline_SaturationWeighted*: the tracker with its earlier centroid (saturation-weighted,
//   no silhouette fit, no perspective correction). The tracker's runs also report
//   ratio_to_saturation_weighted: their time over that centroid's on the same frame, timed
//   in the same run.
// Frames: a textured floor with noise, the robot's two balls, at 320×240, 640×480 and
// 1280×720 (the seed camera's field of view, scaled). Report the ratios within one run.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <random>

#include <opencv2/imgproc.hpp>

#include "omni_vision/marker_tracker.hpp"

namespace {
using namespace omni_vision;

struct Scene {
  CameraModel camera;
  cv::Mat frame;
};

Scene makeScene(int width, int height) {
  CameraIntrinsics in;
  in.width = width;
  in.height = height;
  // The seed camera's horizontal field of view at every size.
  const double f = 343.0 * width / 320.0;
  in.K = cv::Matx33d(f, 0, width / 2.0, 0, f, height / 2.0, 0, 0, 1);
  CameraModel cam(in, worldFromOptical(1.83, 45.47 * M_PI / 180.0));
  cv::Mat img(height, width, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(img, cv::RNG::NORMAL, cv::Scalar(120, 125, 130), cv::Scalar(6, 6, 6));  // carpet-like noise
  auto ball = [&](const Eigen::Vector3d& w, const cv::Scalar& c) {
    const cv::Point2d p = cam.worldToPixel(w);
    cv::circle(img, cv::Point(std::lround(p.x * 16), std::lround(p.y * 16)),
               std::lround(cam.sphereRadiusPx(w, 0.02) * 16), c, cv::FILLED, cv::LINE_AA, 4);
  };
  ball({0.3, 2.1, 0.2}, cv::Scalar(255, 51, 0));
  ball({0.3 + 0.12 * std::cos(0.4), 2.1 + 0.12 * std::sin(0.4), 0.2}, cv::Scalar(25, 204, 0));
  return {cam, img};
}

const int kSizes[3][2] = {{320, 240}, {640, 480}, {1280, 720}};

void BM_Baseline_CopyFrame(benchmark::State& state) {
  const Scene s = makeScene(kSizes[state.range(0)][0], kSizes[state.range(0)][1]);
  cv::Mat copy(s.frame.size(), s.frame.type());
  for (auto _ : state) {
    s.frame.copyTo(copy);
    benchmark::DoNotOptimize(copy.data);
  }
}

void BM_Baseline_OpenCvPipeline(benchmark::State& state) {
  const Scene s = makeScene(kSizes[state.range(0)][0], kSizes[state.range(0)][1]);
  cv::Mat hsv, mask, labels, stats, centroids;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  for (auto _ : state) {
    cv::cvtColor(s.frame, hsv, cv::COLOR_BGR2HSV);
    // OpenCV's 8-bit hue is degrees / 2.
    for (const auto& range : {std::pair<cv::Scalar, cv::Scalar>{{102, 100, 40}, {125, 255, 255}},
                              {{50, 100, 40}, {75, 255, 255}}}) {
      cv::inRange(hsv, range.first, range.second, mask);
      cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
      benchmark::DoNotOptimize(cv::connectedComponentsWithStats(mask, labels, stats, centroids));
    }
  }
}

TrackerConfig configFor(bool roi, CentroidMethod centroid) {
  TrackerConfig config;
  config.use_roi = roi;
  config.centroid = centroid;
  return config;
}

// Seconds per frame of `tracker` on `frame`, over `frames` frames.
double secondsPerFrame(MarkerTracker& tracker, const cv::Mat& frame, std::int64_t frames) {
  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t i = 0; i < frames; ++i) benchmark::DoNotOptimize(tracker.process(frame).x);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / frames;
}

void runTracker(benchmark::State& state, bool roi, CentroidMethod centroid) {
  const Scene s = makeScene(kSizes[state.range(0)][0], kSizes[state.range(0)][1]);
  MarkerTracker tracker(s.camera, MarkerLayout{}, configFor(roi, centroid));
  const Detection first = tracker.process(s.frame);
  if (!first.valid) state.SkipWithError("no detection");
  if (roi && !tracker.process(s.frame).used_roi) state.SkipWithError("ROI not used");
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) benchmark::DoNotOptimize(tracker.process(s.frame).x);
  if (centroid == CentroidMethod::SaturationWeighted || state.iterations() == 0) return;
  const double own =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / state.iterations();
  MarkerTracker baseline(s.camera, MarkerLayout{}, configFor(roi, CentroidMethod::SaturationWeighted));
  baseline.process(s.frame);
  state.counters["ratio_to_saturation_weighted"] = own / secondsPerFrame(baseline, s.frame, state.iterations());
}

void BM_Baseline_SaturationWeightedFullFrame(benchmark::State& state) {
  runTracker(state, false, CentroidMethod::SaturationWeighted);
}
void BM_Baseline_SaturationWeightedRegionOfInterest(benchmark::State& state) {
  runTracker(state, true, CentroidMethod::SaturationWeighted);
}
void BM_TrackerFullFrame(benchmark::State& state) { runTracker(state, false, CentroidMethod::Silhouette); }
void BM_TrackerRegionOfInterest(benchmark::State& state) { runTracker(state, true, CentroidMethod::Silhouette); }
}  // namespace

BENCHMARK(BM_Baseline_CopyFrame)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Baseline_OpenCvPipeline)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Baseline_SaturationWeightedFullFrame)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Baseline_SaturationWeightedRegionOfInterest)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TrackerFullFrame)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TrackerRegionOfInterest)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
