#include "omni_hw/faulty_link.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

namespace omni_hw {
namespace cunet {

FaultyLink::FaultyLink(std::unique_ptr<Link> inner, std::uint32_t seed)
    : inner_(std::move(inner)), rng_(seed), scratch_(65536) {}

bool FaultyLink::roll(double fraction) {
  return fraction > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < fraction;
}

void FaultyLink::setDropFraction(double fraction) {
  if (!(fraction >= 0.0 && fraction <= 1.0))
    throw std::invalid_argument("drop fraction is " + std::to_string(fraction) + "; allowed: a number in [0, 1]");
  drop_ = fraction;
}

void FaultyLink::setCorruptFraction(double fraction) {
  if (!(fraction >= 0.0 && fraction <= 1.0))
    throw std::invalid_argument("corrupt fraction is " + std::to_string(fraction) + "; allowed: a number in [0, 1]");
  corrupt_ = fraction;
}

const std::uint8_t* FaultyLink::pass(const std::uint8_t* data, std::size_t size) {
  if (roll(drop_)) {
    ++dropped_;
    return nullptr;
  }
  if (size == 0 || size > scratch_.size() || !roll(corrupt_)) return data;
  std::memcpy(scratch_.data(), data, size);
  const std::size_t bit = std::uniform_int_distribution<std::size_t>(0, size * 8 - 1)(rng_);
  scratch_[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
  ++corrupted_;
  return scratch_.data();
}

void FaultyLink::send(std::uint8_t address, const std::uint8_t* data, std::size_t size) {
  if (const std::uint8_t* out = pass(data, size)) inner_->send(address, out, size);
}

void FaultyLink::receive(const DatagramHandler& handler) {
  inner_->receive([&](const std::uint8_t* data, std::size_t size) {
    if (const std::uint8_t* out = pass(data, size)) handler(out, size);
  });
}

std::string FaultyLink::describe() const { return inner_->describe() + " (with fault injection)"; }

}  // namespace cunet
}  // namespace omni_hw
