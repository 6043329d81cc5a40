#include "omni_sim/station_wiring.hpp"

#include <stdexcept>
#include <string>

namespace omni_sim {

StationWiring::StationWiring(std::size_t stations) : unit_(stations) {
  for (std::size_t i = 0; i < stations; ++i) unit_[i] = i;
}

std::vector<std::pair<std::size_t, std::size_t>> StationWiring::swap(std::size_t a, std::size_t b) {
  if (a >= unit_.size() || b >= unit_.size())
    throw std::out_of_range("station " + std::to_string(std::max(a, b)) + " does not exist (" +
                            std::to_string(unit_.size()) + " stations)");
  std::vector<std::pair<std::size_t, std::size_t>> exchanges;
  // Only pairs are ever exchanged, so undoing a station's swap restores its partner too.
  for (std::size_t s : {a, b}) {
    const std::size_t partner = unit_[s];
    if (partner == s) continue;
    std::swap(unit_[s], unit_[partner]);
    exchanges.emplace_back(s, partner);
  }
  if (a != b) {
    std::swap(unit_[a], unit_[b]);
    exchanges.emplace_back(a, b);
  }
  return exchanges;
}

bool StationWiring::identity() const {
  for (std::size_t i = 0; i < unit_.size(); ++i)
    if (unit_[i] != i) return false;
  return true;
}

}  // namespace omni_sim
