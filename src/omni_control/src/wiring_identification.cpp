#include "omni_control/wiring_identification.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <Eigen/LU>

namespace omni_control {

bool Wiring::identity() const {
  for (std::size_t p = 0; p < station_of.size(); ++p)
    if (station_of[p] != p || sign[p] != 1) return false;
  return true;
}

namespace {
bool finite(const Twist2D& t) { return std::isfinite(t.vx) && std::isfinite(t.vy) && std::isfinite(t.wz); }

// The constant body twist (times its duration) that moves the base by `d`: a push turns the
// base while it slides, which bends the path; the logarithm straightens it again.
Eigen::Vector3d se2Log(const Pose2D& d) {
  const double th = d.yaw;
  Eigen::Matrix2d v = Eigen::Matrix2d::Identity();
  if (std::abs(th) > 1e-9) v << std::sin(th) / th, -(1.0 - std::cos(th)) / th, (1.0 - std::cos(th)) / th,
      std::sin(th) / th;
  const Eigen::Vector2d u = v.inverse() * Eigen::Vector2d(d.x, d.y);
  return {u.x(), u.y(), th};
}

// How the wheel at one place pushes the base forward: its unit drive direction, and the sign
// of its lever arm about the centre (the way it turns the base; 0 through the centre).
struct PushDirection {
  Eigen::Vector2d along;
  double turn_sign;
};

// Squared misfit (m²) of a push's motion `seen` (vx, vy, length·wz) to the cone of motions the
// wheel makes pushed the way `way` (±1): translation along its drive direction and a turn of its
// lever arm's sign, each with a free non-negative scale.
double pushMisfit(const Eigen::Vector3d& seen, const PushDirection& d, double way) {
  const Eigen::Vector2d along = way * d.along;
  const Eigen::Vector2d slide = seen.head<2>();
  const double forward = std::max(0.0, slide.dot(along));
  const double sign = way * d.turn_sign;
  const double turn = sign > 0.0 ? std::max(0.0, seen(2)) : sign < 0.0 ? std::min(0.0, seen(2)) : 0.0;
  return (slide - forward * along).squaredNorm() + (seen(2) - turn) * (seen(2) - turn);
}
}  // namespace

Wiring identifyWiring(const OmniKinematics& kinematics, const std::vector<WiringTrial>& trials, double length,
                      const std::vector<WiringPush>& pushes) {
  const std::size_t n = kinematics.size();
  if (trials.size() < 3) throw std::invalid_argument("wiring: at least 3 trials needed, got " + std::to_string(trials.size()));
  if (!(std::isfinite(length) && length > 0.0)) throw std::invalid_argument("wiring: length must be > 0");
  if (n > 6) throw std::invalid_argument("wiring: at most 6 wheels (every signed permutation is tried)");
  std::vector<Eigen::VectorXd> commanded;  // joint displacements (rad) of each trial
  for (const auto& t : trials) {
    if (!finite(t.commanded) || !finite(t.observed)) throw std::invalid_argument("wiring: a trial is not finite");
    commanded.push_back(kinematics.jointVelocities(t.commanded));
  }
  std::vector<PushDirection> directions;  // of the wheel at each place
  for (std::size_t p = 0; p < n; ++p) {
    const Eigen::RowVector3d row = kinematics.bodyMatrix().row(static_cast<Eigen::Index>(p));
    directions.push_back({row.head<2>().transpose().normalized(), row(2) > 0.0 ? 1.0 : row(2) < 0.0 ? -1.0 : 0.0});
  }
  std::vector<Eigen::Vector3d> pushed;  // each push's constant-twist motion, rotation weighted
  for (const auto& p : pushes) {
    if (p.joint >= n) throw std::invalid_argument("wiring: a push of joint " + std::to_string(p.joint) + " of " + std::to_string(n));
    if (!(std::isfinite(p.angle) && p.angle != 0.0) ||
        !(std::isfinite(p.observed.x) && std::isfinite(p.observed.y) && std::isfinite(p.observed.yaw)))
      throw std::invalid_argument("wiring: a push is zero or not finite");
    const Eigen::Vector3d log = se2Log(p.observed);
    pushed.emplace_back(log.x(), log.y(), length * log.z());
  }
  // Observed and predicted motions as one weighted vector over the trials.
  Eigen::VectorXd seen(3 * trials.size()), moved(3 * trials.size());
  for (std::size_t k = 0; k < trials.size(); ++k) {
    const Twist2D& o = trials[k].observed;
    seen.segment<3>(static_cast<Eigen::Index>(3 * k)) << o.vx, o.vy, length * o.wz;
  }
  auto misfit = [&](const std::vector<std::size_t>& station_of, unsigned signs) {
    Eigen::VectorXd turned(n);
    for (std::size_t k = 0; k < trials.size(); ++k) {
      for (std::size_t p = 0; p < n; ++p)
        turned(static_cast<Eigen::Index>(p)) = ((signs >> p) & 1u ? -1.0 : 1.0) *
                                               commanded[k](static_cast<Eigen::Index>(station_of[p]));
      const Twist2D m = kinematics.forwardFromJointVelocities(turned).twist;
      moved.segment<3>(static_cast<Eigen::Index>(3 * k)) << m.vx, m.vy, length * m.wz;
    }
    // One free scale for the whole set: slip, carpet creep and wheels fighting shorten every
    // motion alike; it never turns a motion round (at least 0).
    const double mm = moved.squaredNorm();
    const double scale = mm > 0.0 ? std::max(0.0, seen.dot(moved) / mm) : 0.0;
    double cost = (seen - scale * moved).squaredNorm() / static_cast<double>(trials.size());
    // A push of joint j moves the wheel at the place p that j's station drives.
    for (std::size_t k = 0; k < pushes.size(); ++k) {
      const std::size_t p = static_cast<std::size_t>(
          std::find(station_of.begin(), station_of.end(), pushes[k].joint) - station_of.begin());
      const double way = ((signs >> p) & 1u ? -1.0 : 1.0) * (pushes[k].angle > 0.0 ? 1.0 : -1.0);
      cost += pushMisfit(pushed[k], directions[p], way) / static_cast<double>(pushes.size());
    }
    return cost;
  };
  Wiring best;
  best.cost = best.runner_up = std::numeric_limits<double>::infinity();
  std::vector<std::size_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  do {
    for (unsigned signs = 0; signs < (1u << n); ++signs) {
      const double c = misfit(perm, signs);
      if (c < best.cost) {
        best.runner_up = best.cost;
        best.cost = c;
        best.station_of = perm;
        best.sign.assign(n, 1);
        for (std::size_t p = 0; p < n; ++p) best.sign[p] = (signs >> p) & 1u ? -1 : 1;
      } else if (c < best.runner_up) {
        best.runner_up = c;
      }
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

bool confident(const Wiring& w, double ratio, double floor) {
  return w.runner_up >= ratio * w.cost && w.runner_up - w.cost > floor;
}

}  // namespace omni_control
