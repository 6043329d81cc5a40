#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "obstacle_scene.hpp"
#include "omni_vision/obstacle_sensor.hpp"

using namespace omni_vision;

namespace {

// The seed camera over a learned carpet.
struct Fixture {
  CameraModel camera = scene::seedCamera();
  cv::Mat floor = scene::carpet({320, 240}, 21);
  cv::RNG rng{9};
  ObstacleSensor sensor{camera, 0.173, 0.22, ObstacleSensorConfig{}};

  Fixture() {
    sensor.startLearning(30);
    bool learned = false;
    while (!learned) sensor.process(scene::render(floor, camera, {}, nullptr, {1.0, 2.0}, rng), std::nullopt, 0.0, &learned);
  }
  void see(const std::vector<scene::Prism>& prisms, double light = 1.0, double noise = 2.0,
           const Eigen::Vector3d* robot = nullptr) {
    std::optional<RobotPlacement> at;
    if (robot) at = RobotPlacement{robot->head<2>(), 0.0};
    ASSERT_TRUE(sensor.process(scene::render(floor, camera, prisms, robot, {light, noise}, rng), at, 0.0));
  }
  std::int8_t at(double x, double y) const {
    return sensor.map().values()[static_cast<std::size_t>(sensor.map().grid().cellAt(x, y))];
  }
};

struct Score {
  int footprint = 0, footprint_free = 0, deep_free = 0, visible = 0, visible_free = 0, occupied_outside = 0;
};

Score score(const Fixture& f, const std::vector<scene::Prism>& prisms) {
  const GridSpec& grid = f.sensor.map().grid();
  const scene::Truth t = scene::truth(grid, f.camera, prisms);
  const std::vector<bool> band = scene::nearFootprint(grid, t.footprint);
  const auto& pixel = f.sensor.projection().floorPixel();
  const auto& v = f.sensor.map().values();
  Score s;
  for (int c = 0; c < grid.cells(); ++c) {
    const std::size_t i = static_cast<std::size_t>(c);
    if (pixel[i] < 0) continue;
    if (t.footprint[i]) {
      ++s.footprint;
      if (v[i] == ObstacleMap::kFree) {
        ++s.footprint_free;
        if (scene::deepInside(grid, t.footprint, c)) ++s.deep_free;
      }
    } else if (t.visible[i] && !band[i]) {
      ++s.visible;
      s.visible_free += v[i] == ObstacleMap::kFree;
      s.occupied_outside += v[i] == ObstacleMap::kOccupied;
      if (v[i] == ObstacleMap::kOccupied && std::getenv("OBST_DEBUG"))
        std::printf("occupied outside at %.3f %.3f\n", grid.centre(c).x(), grid.centre(c).y());
    }
  }
  return s;
}

}  // namespace

TEST(ObstacleMap, EmptyFloorIsFreeAndOutsideTheViewUnknown) {
  Fixture f;
  f.see({});
  const auto& pixel = f.sensor.projection().floorPixel();
  const auto& v = f.sensor.map().values();
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (pixel[i] < 0) ASSERT_EQ(v[i], ObstacleMap::kUnknown);
    else ASSERT_EQ(v[i], ObstacleMap::kFree);
  }
  EXPECT_EQ(f.sensor.map().occupiedCount(), 0);
}

TEST(ObstacleMap, TallBoxOccupiesItsFootprintAndHidesTheFloorBehind) {
  Fixture f;
  // 0.2 m square, 0.5 m high, its near edge at y = 1.9 m: it hides the floor to about 2.7 m.
  const scene::Prism box = scene::box(0.0, 2.0, 0.0, 0.2, 0.2, 0.5, cv::Scalar(60, 60, 190));
  f.see({box});
  for (double x = -0.08; x <= 0.08; x += 0.02)
    for (double y = 1.91; y <= 2.09; y += 0.02) EXPECT_NE(f.at(x, y), ObstacleMap::kFree) << x << ", " << y;
  // The near edge is where the box meets the floor: occupied.
  EXPECT_EQ(f.at(0.0, 1.91), ObstacleMap::kOccupied);
  EXPECT_EQ(f.at(0.0, 2.05), ObstacleMap::kOccupied);
  // Hidden floor behind it, beyond max_obstacle_depth: unknown.
  EXPECT_EQ(f.at(0.0, 2.4), ObstacleMap::kUnknown);
  EXPECT_EQ(f.at(0.0, 2.6), ObstacleMap::kUnknown);
  // Seen floor in front, beside and beyond its shadow: free.
  EXPECT_EQ(f.at(0.0, 1.8), ObstacleMap::kFree);
  EXPECT_EQ(f.at(0.3, 2.0), ObstacleMap::kFree);
  EXPECT_EQ(f.at(0.0, 2.9), ObstacleMap::kFree);
  const Score s = score(f, {box});
  EXPECT_EQ(s.footprint_free, 0);
  // The edge margin grows the occupied run (to max_obstacle_depth, 0.35 m behind the near edge,
  // hidden floor included) by a cell sideways onto the seen floor beside the shadow: two sides of
  // about 0.45 m, 2 x 23 cells, and their diagonal steps; a pixel of the silhouette's edge
  // starts a run on seen floor at a few more.
  EXPECT_LE(s.occupied_outside, 100);
  EXPECT_GE(s.visible_free, 0.99 * s.visible);
}

TEST(ObstacleMap, AnObstacleRemovedIsFreeAgain) {
  Fixture f;
  const scene::Prism box = scene::box(0.2, 1.5, 0.3, 0.15, 0.1, 0.3, cv::Scalar(200, 200, 200));
  f.see({box});
  EXPECT_EQ(f.at(0.2, 1.5), ObstacleMap::kOccupied);
  f.see({});
  EXPECT_EQ(f.at(0.2, 1.5), ObstacleMap::kFree);
  EXPECT_EQ(f.sensor.map().occupiedCount(), 0);
}

TEST(ObstacleMap, TheEdgeMarginGrowsOccupiedCellsIntoFreeOnesOnly) {
  Fixture f;
  // A low box: its near edge at y = 1.95 m, sides at x = +-0.05 m.
  const scene::Prism box = scene::box(0.0, 2.0, 0.0, 0.1, 0.1, 0.1, cv::Scalar(200, 60, 60));
  f.see({box});
  const int with_margin = f.sensor.map().occupiedCount();
  // One cell (0.02 m) outside the near and the side edges: the margin; two cells out: free.
  EXPECT_EQ(f.at(0.0, 1.935), ObstacleMap::kEdgeMargin);
  EXPECT_EQ(f.at(0.065, 2.0), ObstacleMap::kEdgeMargin);
  EXPECT_EQ(f.at(0.0, 1.975), ObstacleMap::kOccupied);
  EXPECT_EQ(f.at(0.0, 1.895), ObstacleMap::kFree);
  EXPECT_EQ(f.at(0.105, 2.0), ObstacleMap::kFree);
  ObstacleSensorConfig none;
  none.map.edge_cells = 0;
  f.sensor.setConfig(none.segmenter, none.map);
  f.see({box});
  EXPECT_EQ(f.at(0.065, 2.0), ObstacleMap::kFree);
  EXPECT_GT(with_margin, f.sensor.map().occupiedCount());
  none.map.edge_cells = 6;
  EXPECT_NE(validate(none.map, 1.83), "");
}

// Seeded layouts of 1-6 boxes and cylinders, sides 0.08-0.35 m, heights 0.05-0.6 m, colours
// at least 15 ΔE from the floor (greys and the markers' colours among them), at three lights.
TEST(ObstacleMap, SeededLayoutsMeetTheFootprintAndFreeFloorTargets) {
  Fixture f;
  const cv::Scalar floor_mean = cv::mean(f.floor);
  std::mt19937 gen(18);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<cv::Scalar> palette = {{255, 51, 0},  {25, 204, 0},   {128, 128, 128}, {90, 90, 90},
                                           {170, 170, 170}, {60, 60, 200}, {40, 160, 220}, {140, 100, 60}};
  Score total;
  for (int layout = 0; layout < 24; ++layout) {
    std::vector<scene::Prism> prisms;
    const int n = 1 + layout % 6;
    while (static_cast<int>(prisms.size()) < n) {
      cv::Scalar colour = palette[static_cast<std::size_t>(gen() % palette.size())];
      for (int c = 0; c < 3; ++c) colour[c] = std::clamp(colour[c] + 40.0 * (u(gen) - 0.5), 0.0, 255.0);
      if (scene::deltaE(colour, floor_mean) < 15.0) continue;
      const double x = -0.6 + 1.2 * u(gen), y = 1.2 + 1.8 * u(gen), h = 0.05 + 0.55 * u(gen);
      const double sx = 0.08 + 0.27 * u(gen), sy = 0.08 + 0.27 * u(gen);
      // Separate objects, at least 5 cm apart.
      bool apart = true;
      for (const auto& other : prisms) {
        double reach = 0.0;
        Eigen::Vector2d c(0, 0);
        for (const auto& v : other.base) c += v / static_cast<double>(other.base.size());
        for (const auto& v : other.base) reach = std::max(reach, (v - c).norm());
        apart = apart && (c - Eigen::Vector2d(x, y)).norm() > reach + 0.5 * std::hypot(sx, sy) + 0.05;
      }
      if (!apart) continue;
      prisms.push_back(u(gen) < 0.5 ? scene::box(x, y, M_PI * u(gen), sx, sy, h, colour)
                                    : scene::cylinder(x, y, sx, h, colour));
    }
    const double light = layout % 3 == 0 ? 1.0 : layout % 3 == 1 ? 0.7 : 1.3;
    f.see(prisms, light, 2.5);
    const Score s = score(f, prisms);
    EXPECT_EQ(s.deep_free, 0) << "layout " << layout;
    if (s.deep_free > 0 && std::getenv("OBST_DEBUG")) {
      for (const auto& p : prisms) {
        const Score one = score(f, {p});
        std::printf("  prism at (%.2f %.2f) h %.2f colour %.0f %.0f %.0f dE %.1f n %zu: footprint %d free %d deep %d\n",
                    p.base[0].x(), p.base[0].y(), p.height, p.bgr[0], p.bgr[1], p.bgr[2], scene::deltaE(p.bgr, floor_mean),
                    p.base.size(), one.footprint, one.footprint_free, one.deep_free);
      }
      cv::Mat out = f.sensor.labels() * 100;
      cv::imwrite("/tmp/obst_labels_" + std::to_string(layout) + ".png", out);
      cv::imwrite("/tmp/obst_frame_" + std::to_string(layout) + ".png", scene::render(f.floor, f.camera, prisms, nullptr, {light, 2.5}, f.rng));
    }
    total.footprint += s.footprint;
    total.footprint_free += s.footprint_free;
    total.deep_free += s.deep_free;
    total.visible += s.visible;
    total.visible_free += s.visible_free;
  }
  RecordProperty("footprint_cells", total.footprint);
  RecordProperty("footprint_free", total.footprint_free);
  RecordProperty("visible_free_permille", 1000 * total.visible_free / std::max(1, total.visible));
  std::printf("footprint cells %d, free %d (%.2f %%); visible floor %d, free %.2f %%\n", total.footprint,
              total.footprint_free, 100.0 * total.footprint_free / total.footprint, total.visible,
              100.0 * total.visible_free / total.visible);
  EXPECT_LE(total.footprint_free, 0.005 * total.footprint);
  EXPECT_GE(total.visible_free, 0.97 * total.visible);
}

TEST(ObstacleMap, RefusesBadInput) {
  Fixture f;
  std::vector<std::uint8_t> keep;
  ObstacleMap map(f.sensor.projection(), MapConfig{});
  EXPECT_THROW(map.update(cv::Mat(10, 10, CV_8UC1), keep), std::invalid_argument);
  EXPECT_THROW(map.update(cv::Mat::zeros(240, 320, CV_8UC1), std::vector<std::uint8_t>(3)), std::invalid_argument);
  MapConfig bad;
  bad.max_obstacle_height = 1.8;
  EXPECT_THROW(ObstacleMap(f.sensor.projection(), bad), std::invalid_argument);
  EXPECT_THROW(f.sensor.process(cv::Mat(240, 320, CV_8UC1), std::nullopt, 0.0), std::invalid_argument);
  FloorModel small;
  small.mean = cv::Mat(10, 10, CV_8UC3);
  EXPECT_THROW(f.sensor.setFloorModel(small), std::invalid_argument);
}
