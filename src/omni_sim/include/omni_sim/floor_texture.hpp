// The simulated room's floor (ROS-free): a procedural carpet, the same for the same seed.
#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace omni_sim {

// Smooth value noise in [-1, 1], one lattice cell per unit.
double valueNoise(std::uint64_t seed, double x, double y);

// The carpet's RGB albedo in [0, 1] at the floor point (x, y) of world, m.
Eigen::Vector3d carpetAlbedo(std::uint64_t seed, double x, double y);

}  // namespace omni_sim
