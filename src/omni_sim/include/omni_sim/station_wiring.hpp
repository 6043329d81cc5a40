// Which wheel unit each motor-driver station is cabled to (ROS-free): the identity, or pairs
// of stations whose cables were exchanged. The Bullet fake hardware and the CUnet driver
// simulator both keep one, for the `swap_with` fault.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace omni_sim {

class StationWiring {
 public:
  explicit StationWiring(std::size_t stations);

  // Station `a` and station `b` exchange their units (a == b: `a` back on its own, and its
  // former partner too). Returns the unit exchanges that take the wiring there from where it
  // was, in order, for a simulator that moves unit state between stations. Throws
  // std::out_of_range for a station that does not exist.
  std::vector<std::pair<std::size_t, std::size_t>> swap(std::size_t a, std::size_t b);
  // The wheel unit that station `s` drives and reads.
  std::size_t unitOf(std::size_t s) const { return unit_.at(s); }
  // The station that drives unit `u` (the same pairing, read backwards).
  std::size_t stationOf(std::size_t u) const { return unit_.at(u); }
  bool identity() const;
  std::size_t size() const { return unit_.size(); }

 private:
  std::vector<std::size_t> unit_;
};

}  // namespace omni_sim
