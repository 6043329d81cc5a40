#include "omni_sim/floor_texture.hpp"

#include <algorithm>
#include <cmath>

#include "omni_sim/seeded_hash.hpp"

namespace omni_sim {

double valueNoise(std::uint64_t seed, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  double tx = x - fx, ty = y - fy;
  tx = tx * tx * (3.0 - 2.0 * tx);
  ty = ty * ty * (3.0 - 2.0 * ty);
  const double a = lattice(seed, i, j), b = lattice(seed, i + 1, j);
  const double c = lattice(seed, i, j + 1), d = lattice(seed, i + 1, j + 1);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

// The carpet: 0.5 m tiles laid alternately (beige / grey-beige, the fibre direction turned a
// quarter), a tone per tile, dark seams, blotches and fibres. Low saturation everywhere:
// RGB albedo in [0, 1].
Eigen::Vector3d carpetAlbedo(std::uint64_t seed, double x, double y) {
  constexpr double tile = 0.5;
  const double gx = x / tile, gy = y / tile;
  const auto tx = static_cast<std::int64_t>(std::floor(gx));
  const auto ty = static_cast<std::int64_t>(std::floor(gy));
  const bool odd = ((tx + ty) & 1) != 0;
  const Eigen::Vector3d beige(0.72, 0.65, 0.56), greige(0.64, 0.62, 0.58);
  Eigen::Vector3d base = odd ? greige : beige;
  double lum = 1.0 + 0.05 * lattice(seed + 11, tx, ty);
  // Fibres: elongated fine noise, along x on one kind of tile and along y on the other.
  const double fa = odd ? x / 0.004 : x / 0.013, fb = odd ? y / 0.013 : y / 0.004;
  lum += 0.09 * valueNoise(seed + 12, fa, fb);
  lum += 0.05 * valueNoise(seed + 13, x / 0.03, y / 0.03);
  lum += 0.07 * valueNoise(seed + 14, x / 0.17, y / 0.17);
  // Seams between tiles.
  const double ex = std::min(gx - std::floor(gx), std::ceil(gx) - gx) * tile;
  const double ey = std::min(gy - std::floor(gy), std::ceil(gy) - gy) * tile;
  if (std::min(ex, ey) < 0.003) lum *= 0.8;
  // A faint warm/cool drift over the room.
  const double tint = 0.02 * valueNoise(seed + 15, x / 0.6, y / 0.6);
  base += Eigen::Vector3d(tint, 0.0, -tint);
  return (base * lum).cwiseMax(0.0).cwiseMin(1.0);
}

}  // namespace omni_sim
