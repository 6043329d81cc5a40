// The wiring identification on synthetic camera displacements: healthy, a mirrored unit, two
// swapped cables, both at once; exact and noisy; too few or degenerate trials.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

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

// Each joint pushed on its own both ways: the wheel at the place its station drives slides the
// base along that wheel's drive direction (`slide` m per rad of push) and turns it with the
// lever arm (`turn` rad per rad), as one constant twist, so the displacement is an arc.
std::vector<WiringPush> pushes(const OmniKinematics& k, const std::vector<std::size_t>& station_of,
                               const std::vector<int>& sign, double noise = 0.0, unsigned seed = 1,
                               double slide = 0.03, double turn = 0.12) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  std::vector<WiringPush> out;
  for (std::size_t j = 0; j < k.size(); ++j) {
    const std::size_t p = static_cast<std::size_t>(std::find(station_of.begin(), station_of.end(), j) - station_of.begin());
    const auto& wheel = k.wheels()[p];
    const double lever = wheel.position.x() * wheel.drive_direction.y() - wheel.position.y() * wheel.drive_direction.x();
    for (const double angle : {1.5, -1.5}) {
      const double way = sign[p] * angle;
      const Eigen::Vector2d v = slide * way * wheel.drive_direction;
      const double w = turn * way * (lever > 0.0 ? 1.0 : -1.0);
      // exp of the constant twist (v, w): the chord of its arc.
      const Eigen::Vector2d chord{(std::sin(w) * v.x() - (1.0 - std::cos(w)) * v.y()) / w,
                                  ((1.0 - std::cos(w)) * v.x() + std::sin(w) * v.y()) / w};
      out.push_back({j, angle, Pose2D{chord.x() + gauss(rng), chord.y() + gauss(rng), w + gauss(rng) / kL}});
    }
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

TEST(WiringIdentification, PushesTellTheSwapsThatBodyMotionsCannot) {
  const OmniKinematics k(paperWheels());
  // The x wheel at joint 0 and the y wheel at joint 3 swapped: to every body motion this is the
  // same as joints 1 and 2 swapped (their drive directions mirror the first pair's).
  const std::vector<std::size_t> station_of{3, 1, 2, 0};
  const std::vector<int> healthy{1, 1, 1, 1};
  const Wiring blind = identifyWiring(k, trials(k, station_of, healthy), kL);
  EXPECT_FALSE(confident(blind, 1.5)) << "misfit " << blind.cost << ", next " << blind.runner_up;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Wiring w = identifyWiring(k, trials(k, station_of, healthy, 0.002, 0.8, seed), kL,
                                    pushes(k, station_of, healthy, 0.002, seed));
    EXPECT_EQ(w.station_of, station_of) << seed;
    EXPECT_EQ(w.sign, healthy) << seed;
    EXPECT_TRUE(confident(w)) << seed << ": misfit " << w.cost << ", next " << w.runner_up;
  }
  // The other pair, with a mirrored unit at a third place.
  const std::vector<std::size_t> other{0, 2, 1, 3};
  const std::vector<int> sign{1, 1, 1, -1};
  const Wiring w = identifyWiring(k, trials(k, other, sign, 0.002, 0.8), kL, pushes(k, other, sign, 0.002));
  EXPECT_EQ(w.station_of, other);
  EXPECT_EQ(w.sign, sign);
  EXPECT_TRUE(confident(w));
}

TEST(WiringIdentification, PushesHoldForAnySplitBetweenSlidingAndTurning) {
  const OmniKinematics k(paperWheels());
  const std::vector<std::size_t> station_of{3, 1, 2, 0};
  const std::vector<int> healthy{1, 1, 1, 1};
  // Mostly turning (a light, wide robot), mostly sliding, and a sixth of a turn per push.
  for (const auto& [slide, turn] : {std::pair{0.005, 0.2}, std::pair{0.05, 0.01}, std::pair{0.03, 0.7}}) {
    const Wiring w = identifyWiring(k, trials(k, station_of, healthy, 0.002, 0.8), kL,
                                    pushes(k, station_of, healthy, 0.001, 3, slide, turn));
    EXPECT_EQ(w.station_of, station_of) << slide << " " << turn;
    EXPECT_TRUE(confident(w, 1.5)) << slide << " " << turn << ": misfit " << w.cost << ", next " << w.runner_up;
  }
}

TEST(WiringIdentification, RefusesABadPush) {
  const OmniKinematics k(paperWheels());
  const auto t = trials(k, {0, 1, 2, 3}, {1, 1, 1, 1});
  EXPECT_THROW(identifyWiring(k, t, kL, {WiringPush{4, 1.0, {}}}), std::invalid_argument);
  EXPECT_THROW(identifyWiring(k, t, kL, {WiringPush{0, 0.0, {}}}), std::invalid_argument);
  EXPECT_THROW(identifyWiring(k, t, kL, {WiringPush{0, 1.0, Pose2D{std::nan(""), 0.0, 0.0}}}), std::invalid_argument);
}
