#include <gtest/gtest.h>

#include "obstacle_scene.hpp"
#include "omni_vision/floor_grid.hpp"

using namespace omni_vision;

TEST(FloorGrid, CoversTheCamerasViewOfTheFloor) {
  const CameraModel camera = scene::seedCamera();
  const GridSpec grid = gridOverView(camera, 0.02, 6.0);
  // The seed camera sees y from about 0.9 m to 3.9 m, the workspace x in [-0.7, 0.7] m whole.
  EXPECT_LT(grid.origin_y, 0.95);
  EXPECT_GT(grid.origin_y + grid.height * grid.resolution, 3.8);
  EXPECT_LT(grid.origin_x, -1.0);
  EXPECT_GT(grid.origin_x + grid.width * grid.resolution, 1.0);
  EXPECT_EQ(grid.cellAt(grid.origin_x - 0.001, 2.0), -1);
  const int c = grid.cellAt(0.011, 2.011);
  ASSERT_GE(c, 0);
  EXPECT_LT((grid.centre(c) - Eigen::Vector2d(0.011, 2.011)).cwiseAbs().maxCoeff(), 0.01 + 1e-9);
  EXPECT_THROW(gridOverView(camera, 0.0, 6.0), std::invalid_argument);
  EXPECT_THROW(gridOverView(camera, 0.0001, 6.0), std::invalid_argument);
}

TEST(FloorGrid, FloorPixelsAreTheExactProjectionsOfTheCellCentres) {
  for (const auto& [w, h] : {std::pair{320, 240}, {640, 480}}) {
    const CameraModel camera = scene::seedCamera(w, h);
    const FloorProjection projection(camera, gridOverView(camera, 0.02, 6.0));
    const GridSpec& grid = projection.grid();
    int in_view = 0;
    for (int c = 0; c < grid.cells(); ++c) {
      const Eigen::Vector2d xy = grid.centre(c);
      const cv::Point2d p = camera.worldToPixel({xy.x(), xy.y(), 0.0});
      const long u = std::lround(p.x), v = std::lround(p.y);
      const bool inside = u >= 0 && v >= 0 && u < w && v < h;
      const int pixel = projection.floorPixel()[static_cast<std::size_t>(c)];
      ASSERT_EQ(pixel >= 0, inside) << c;
      if (!inside) continue;
      ++in_view;
      EXPECT_EQ(pixel, v * w + u);
      // Back through the pixel centre onto the floor: within half a pixel's footprint of the cell.
      Eigen::Vector3d back;
      ASSERT_TRUE(camera.pixelToPlane(cv::Point2d(u, v), 0.0, back));
      const Eigen::Matrix2d j = camera.planeJacobian(cv::Point2d(u, v), 0.0);
      EXPECT_LE((back.head<2>() - xy).norm(), 0.5 * (j.col(0).norm() + j.col(1).norm()) + 1e-9);
    }
    EXPECT_EQ(static_cast<int>(projection.order().size()), in_view);
  }
}

TEST(FloorGrid, RaysRunFromTheCamerasFootOutwards) {
  const CameraModel camera = scene::seedCamera();
  const FloorProjection projection(camera, gridOverView(camera, 0.02, 6.0));
  const auto& order = projection.order();
  for (std::size_t k = 1; k < order.size(); ++k)
    ASSERT_LE(projection.radial()[static_cast<std::size_t>(order[k - 1])],
              projection.radial()[static_cast<std::size_t>(order[k])]);
  int with_nearer = 0;
  for (const int c : order) {
    const int n = projection.nearer()[static_cast<std::size_t>(c)];
    if (n < 0) continue;
    ++with_nearer;
    const Eigen::Vector2d a = projection.grid().centre(c), b = projection.grid().centre(n);
    // One cell nearer to the foot (0, 0), on the same ray to within a cell.
    EXPECT_NEAR((a - b).norm(), 0.02, 0.0083);
    EXPECT_LT(projection.radial()[static_cast<std::size_t>(n)], projection.radial()[static_cast<std::size_t>(c)]);
    const double off_ray = std::abs(a.x() * b.y() - a.y() * b.x()) / a.norm();
    EXPECT_LE(off_ray, 0.0142);
    // Its image lies lower in the image (the camera looks along +y, tilted down).
    EXPECT_GE(projection.floorPixel()[static_cast<std::size_t>(n)] / 320,
              projection.floorPixel()[static_cast<std::size_t>(c)] / 320);
  }
  // All but the view's near edge have a nearer cell in view.
  EXPECT_GT(with_nearer, 0.97 * order.size());
}
