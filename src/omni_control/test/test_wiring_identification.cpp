// The wiring identification on synthetic camera displacements: healthy, a mirrored unit, two
// swapped cables, both at once; exact and noisy; too few or degenerate trials.
#include <gtest/gtest.h>

#include <random>

#include "omni_control/wiring_identification.hpp"
#include "test_helpers.hpp"

using namespace omni_control;
using omni_control::test::kL;
using omni_control::test::paperWheels;

namespace {

// The robot's motion for commanded displacements when station_of/sign is its true wiring,
// through the forward kinematics (the rims' least-squares rigid motion), plus noise and a
// scale (slip and wheels fighting shorten the motion).
std::vector<WiringTrial> trials(const OmniKinematics& k, const std::vector<std::size_t>& station_of,
                                const std::vector<int>& sign, double noise = 0.0, double scale = 1.0,
                                unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  std::vector<WiringTrial> out;
  // ±3 cm along x and y, ±0.3 rad: the check's slow body motions.
  for (const Twist2D& c : {Twist2D{0.03, 0, 0}, Twist2D{-0.03, 0, 0}, Twist2D{0, 0.03, 0}, Twist2D{0, -0.03, 0},
                           Twist2D{0, 0, 0.3}, Twist2D{0, 0, -0.3}}) {
    const Eigen::VectorXd q = k.jointVelocities(c);
    Eigen::VectorXd turned(q.size());
    for (Eigen::Index p = 0; p < q.size(); ++p) turned(p) = sign[p] * q(static_cast<Eigen::Index>(station_of[p]));
    Twist2D seen = k.forwardFromJointVelocities(turned).twist;
    seen = {scale * seen.vx + gauss(rng), scale * seen.vy + gauss(rng), scale * seen.wz + gauss(rng) / kL};
    out.push_back({c, seen});
  }
  return out;
}

}  // namespace

TEST(WiringIdentification, AHealthyRobotIsTheIdentityExactlyAndWithNoise) {
  const OmniKinematics k(paperWheels());
  const Wiring exact = identifyWiring(k, trials(k, {0, 1, 2, 3}, {1, 1, 1, 1}), kL);
  EXPECT_TRUE(exact.identity());
  EXPECT_NEAR(exact.cost, 0.0, 1e-20);
  EXPECT_TRUE(confident(exact));
  // 2 mm of camera noise and motions 20 % short (slip): still the identity, clearly.
  const Wiring noisy = identifyWiring(k, trials(k, {0, 1, 2, 3}, {1, 1, 1, 1}, 0.002, 0.8), kL);
  EXPECT_TRUE(noisy.identity());
  EXPECT_TRUE(confident(noisy));
}

TEST(WiringIdentification, FindsAMirroredUnitAndTwoSwappedCables) {
  const OmniKinematics k(paperWheels());
  // The wheel at joint 2 mirrored; joints 0's and 3's stations swapped.
  const std::vector<std::size_t> station_of{3, 1, 2, 0};
  const std::vector<int> sign{1, 1, -1, 1};
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Wiring w = identifyWiring(k, trials(k, station_of, sign, 0.002, 0.8, seed), kL);
    EXPECT_EQ(w.station_of, station_of) << seed;
    EXPECT_EQ(w.sign, sign) << seed;
    EXPECT_TRUE(confident(w)) << seed << ": misfit " << w.cost << ", next " << w.runner_up;
  }
}

TEST(WiringIdentification, RefusesTooFewTrialsAndFlagsADegenerateSet) {
  const OmniKinematics k(paperWheels());
  auto t = trials(k, {0, 1, 2, 3}, {1, 1, 1, 1});
  EXPECT_THROW(identifyWiring(k, {t[0], t[1]}, kL), std::invalid_argument);
  t[0].observed.vx = std::nan("");
  EXPECT_THROW(identifyWiring(k, t, kL), std::invalid_argument);
  // Only ±x: the wheels driving y are never seen, so their wiring cannot be told apart.
  const auto all = trials(k, {0, 1, 2, 3}, {1, 1, 1, 1});
  const Wiring w = identifyWiring(k, {all[0], all[1], all[0]}, kL);
  EXPECT_FALSE(confident(w));
}
