#include "omni_control/wiring_identification.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace omni_control {

bool Wiring::identity() const {
  for (std::size_t p = 0; p < station_of.size(); ++p)
    if (station_of[p] != p || sign[p] != 1) return false;
  return true;
}

namespace {
bool finite(const Twist2D& t) { return std::isfinite(t.vx) && std::isfinite(t.vy) && std::isfinite(t.wz); }
}  // namespace

Wiring identifyWiring(const OmniKinematics& kinematics, const std::vector<WiringTrial>& trials, double length) {
  const std::size_t n = kinematics.size();
  if (trials.size() < 3) throw std::invalid_argument("wiring: at least 3 trials needed, got " + std::to_string(trials.size()));
  if (!(std::isfinite(length) && length > 0.0)) throw std::invalid_argument("wiring: length must be > 0");
  if (n > 6) throw std::invalid_argument("wiring: at most 6 wheels (every signed permutation is tried)");
  std::vector<Eigen::VectorXd> commanded;  // joint displacements (rad) of each trial
  for (const auto& t : trials) {
    if (!finite(t.commanded) || !finite(t.observed)) throw std::invalid_argument("wiring: a trial is not finite");
    commanded.push_back(kinematics.jointVelocities(t.commanded));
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
    return (seen - scale * moved).squaredNorm() / static_cast<double>(trials.size());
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

bool confident(const Wiring& w, double ratio) { return w.runner_up >= ratio * w.cost && w.runner_up > 0.0; }

}  // namespace omni_control
