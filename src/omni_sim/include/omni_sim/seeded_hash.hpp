// Seeded integer hashes (ROS-free): the simulated camera's textures, distractors and noise are
// the same for the same seed on every machine.
#pragma once

#include <cstdint>

namespace omni_sim {

// splitmix64's finalizer: a good 64-bit mix.
inline std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// A pseudo-random value in [-1, 1) for a lattice point.
inline double lattice(std::uint64_t seed, std::int64_t i, std::int64_t j) {
  const std::uint64_t h =
      mix64(seed ^ mix64(static_cast<std::uint64_t>(i) * 0x632BE59BD9B4E019ULL +
                         static_cast<std::uint64_t>(j) * 0x8CB92BA72F3D8DD7ULL));
  return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

}  // namespace omni_sim
