// Render time of the simulated camera at 320×240 and 640×480 (robot, distractors, noise),
// beside the named baseline: one cv::Mat copyTo of a frame of the same size. Compare the
// rows of the same size in the same run.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "omni_sim/sim_camera_renderer.hpp"
#include "sim_camera_scene.hpp"

namespace {

using namespace omni_sim;

using omni_sim::test::omniRobot;
using omni_sim::test::seedCamera;

void BM_Baseline_CopyFrame(benchmark::State& state) {
  const int scale = static_cast<int>(state.range(0));
  cv::Mat src(240 * scale, 320 * scale, CV_8UC3, cv::Scalar(90, 120, 150)), dst;
  for (auto _ : state) {
    src.copyTo(dst);
    benchmark::DoNotOptimize(dst.data);
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::to_string(src.cols) + "x" + std::to_string(src.rows));
}

void renderLoop(benchmark::State& state, const SimRenderSettings& settings) {
  const int scale = static_cast<int>(state.range(0));
  SimCameraRenderer renderer(seedCamera(scale), SimCameraPose{}, omniRobot(), settings);
  cv::Mat frame;
  std::uint64_t k = 0;
  double x = -0.3;
  for (auto _ : state) {
    // The robot moves a little every frame, across the middle of the workspace.
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(x, 2.0, 0.0);
    pose.linear() = Eigen::AngleAxisd(0.01 * static_cast<double>(k), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    renderer.render(pose, k++, frame);
    benchmark::DoNotOptimize(frame.data);
    x = x > 0.3 ? -0.3 : x + 0.001;
  }
  state.SetLabel(std::to_string(frame.cols) + "x" + std::to_string(frame.rows));
}

void BM_Render(benchmark::State& state) {
  SimRenderSettings s;
  s.distractors = true;
  renderLoop(state, s);
}

void BM_Render_Blur1(benchmark::State& state) {
  SimRenderSettings s;
  s.distractors = true;
  s.blur = 1.0;
  s.noise = 4.0;
  renderLoop(state, s);
}

}  // namespace

BENCHMARK(BM_Baseline_CopyFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Render)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Render_Blur1)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
