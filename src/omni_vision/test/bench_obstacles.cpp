// Obstacle sensing speed per frame, beside a straightforward OpenCV baseline in the same run:
// - Baseline_OpenCvPipeline: absdiff against the floor image, a grey threshold, a 3×3 opening
//   and a 5×5 closing, and cv::warpPerspective of the mask onto the floor grid (the floor
//   homography at the map's resolution);
// - ObstacleSensor: the whole pipeline (gain estimate, gain-normalised colour distance against
//   per-pixel thresholds, the same morphology, the self-mask of the robot at its pose (its
//   URDF's parts), the map through the cells' floor-pixel table).
// Frames: the seed camera at 320×240 and 640×480 (the same field of view), a carpet, four
// obstacles and the robot, noise of 2 grey levels. Report the ratio within one run.
#include <fstream>
#include <sstream>

#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "obstacle_scene.hpp"
#include "omni_vision/obstacle_sensor.hpp"

namespace {
using namespace omni_vision;

const int kSizes[2][2] = {{320, 240}, {640, 480}};
const Eigen::Vector3d kRobot(0.2, 1.8, 0.5);

struct Scene {
  CameraModel camera;
  cv::Mat floor, frame;
  FloorModel model;
};

Scene makeScene(int index) {
  const int w = kSizes[index][0], h = kSizes[index][1];
  Scene s{scene::seedCamera(w, h), scene::carpet({w, h}, 3), {}, {}};
  cv::RNG rng(8);
  FloorLearner learner(20);
  while (!learner.add(scene::render(s.floor, s.camera, {}, nullptr, {1.0, 2.0}, rng))) {
  }
  s.model = learner.model();
  const std::vector<scene::Prism> prisms = {scene::box(-0.4, 1.5, 0.3, 0.2, 0.15, 0.3, cv::Scalar(60, 60, 200)),
                                            scene::box(0.5, 2.5, 0.0, 0.3, 0.3, 0.6, cv::Scalar(128, 128, 128)),
                                            scene::cylinder(-0.2, 2.8, 0.2, 0.4, cv::Scalar(40, 160, 220)),
                                            scene::cylinder(0.3, 1.3, 0.1, 0.1, cv::Scalar(150, 95, 40))};
  s.frame = scene::render(s.floor, s.camera, prisms, &kRobot, {0.9, 2.0}, rng);
  return s;
}

void BM_Baseline_OpenCvPipeline(benchmark::State& state) {
  const Scene s = makeScene(static_cast<int>(state.range(0)));
  const GridSpec grid = gridOverView(s.camera, 0.02, 6.0);
  // Grid cell (i, j) <- image pixel: the floor homography through four cell centres.
  std::vector<cv::Point2f> cells, pixels;
  for (const auto& [i, j] : {std::pair{0, 0}, {grid.width - 1, 0}, {grid.width - 1, grid.height - 1}, {0, grid.height - 1}}) {
    const Eigen::Vector2d xy = grid.centre(j * grid.width + i);
    const cv::Point2d p = s.camera.worldToPixel({xy.x(), xy.y(), 0.0});
    cells.emplace_back(i, j);
    pixels.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  }
  const cv::Mat image_from_grid = cv::getPerspectiveTransform(cells, pixels);
  cv::Mat floor_grey, grey, diff, mask, map;
  cv::cvtColor(s.model.mean, floor_grey, cv::COLOR_BGR2GRAY);
  const cv::Mat open = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  const cv::Mat close = cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5});
  for (auto _ : state) {
    cv::cvtColor(s.frame, grey, cv::COLOR_BGR2GRAY);
    cv::absdiff(grey, floor_grey, diff);
    cv::threshold(diff, mask, 20, 255, cv::THRESH_BINARY);
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, open);
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, close);
    cv::warpPerspective(mask, map, image_from_grid, cv::Size(grid.width, grid.height),
                        cv::INTER_NEAREST | cv::WARP_INVERSE_MAP);
    benchmark::DoNotOptimize(map.data);
  }
  state.counters["cells"] = grid.cells();
}

void BM_ObstacleSensor(benchmark::State& state) {
  const Scene s = makeScene(static_cast<int>(state.range(0)));
  std::ifstream in(OMNI_URDF_PATH);
  std::stringstream urdf;
  urdf << in.rdbuf();
  ObstacleSensor sensor(s.camera, omni_description::hullFromUrdf(urdf.str()), ObstacleSensorConfig{});
  sensor.setFloorModel(s.model);
  const RobotPlacement robot{kRobot.head<2>(), 0.0, kRobot.z(), 0.0};
  if (!sensor.process(s.frame, robot, 0.0) || sensor.map().occupiedCount() == 0) state.SkipWithError("no map");
  for (auto _ : state) benchmark::DoNotOptimize(sensor.process(s.frame, robot, 0.0));
  state.counters["occupied"] = sensor.map().occupiedCount();
  state.counters["cells"] = sensor.map().grid().cells();
}

// Its stages alone: segmentation (with the gain), and the map from ready labels.
void BM_Stage_Segment(benchmark::State& state) {
  const Scene s = makeScene(static_cast<int>(state.range(0)));
  FloorSegmenter seg(s.model, {});
  cv::Mat labels;
  for (auto _ : state) {
    seg.segment(s.frame, cv::Mat(), labels);
    benchmark::DoNotOptimize(labels.data);
  }
}

void BM_Stage_Map(benchmark::State& state) {
  const Scene s = makeScene(static_cast<int>(state.range(0)));
  FloorSegmenter seg(s.model, {});
  cv::Mat labels;
  seg.segment(s.frame, cv::Mat(), labels);
  const FloorProjection projection(s.camera, gridOverView(s.camera, 0.02, 6.0));
  ObstacleMap map(projection, MapConfig{});
  const std::vector<std::uint8_t> keep;
  for (auto _ : state) {
    map.update(labels, keep);
    benchmark::DoNotOptimize(map.values().data());
  }
}

}  // namespace

BENCHMARK(BM_Baseline_OpenCvPipeline)->DenseRange(0, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ObstacleSensor)->DenseRange(0, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Stage_Segment)->DenseRange(0, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Stage_Map)->DenseRange(0, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
