// Fault injection around any CUnet link (ROS-free): the driver simulator and tests.
#pragma once

#include <memory>
#include <random>
#include <vector>

#include "omni_hw/cunet_link.hpp"

namespace omni_hw {
namespace cunet {

// Fault injection around a link: drops a fraction of the frames each way, corrupts a
// fraction (one random bit flipped), or mutes everything sent.
class FaultyLink : public Link {
 public:
  FaultyLink(std::unique_ptr<Link> inner, std::uint32_t seed = 1);
  void send(std::uint8_t address, const std::uint8_t* data, std::size_t size) override;
  void receive(const DatagramHandler& handler) override;
  std::string describe() const override;
  std::uint64_t refused() const override { return inner_->refused(); }

  // Fractions in [0, 1]; throw std::invalid_argument otherwise.
  void setDropFraction(double fraction);
  void setCorruptFraction(double fraction);
  double dropFraction() const { return drop_; }
  double corruptFraction() const { return corrupt_; }
  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t corrupted() const { return corrupted_; }

 private:
  bool roll(double fraction);
  // What goes on, after the drop and corrupt rolls: nullptr (dropped), `data`, or a corrupted copy.
  const std::uint8_t* pass(const std::uint8_t* data, std::size_t size);
  std::unique_ptr<Link> inner_;
  std::mt19937 rng_;
  double drop_ = 0.0;
  double corrupt_ = 0.0;
  std::uint64_t dropped_ = 0;
  std::uint64_t corrupted_ = 0;
  std::vector<std::uint8_t> scratch_;
};

}  // namespace cunet
}  // namespace omni_hw
