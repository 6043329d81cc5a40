#include "omni_hw/cunet_endpoint.hpp"

#include <algorithm>
#include <stdexcept>

namespace omni_hw {
namespace cunet {
namespace {

std::vector<std::uint8_t> remoteAddresses(const EndpointConfig& c) {
  std::vector<std::uint8_t> remote;
  for (const StationConfig& s : c.stations)
    if (std::find(c.local.begin(), c.local.end(), s.address) == c.local.end()) remote.push_back(s.address);
  return remote;
}

const EndpointConfig& checked(const EndpointConfig& c) {
  if (const std::string e = validate(c); !e.empty()) throw std::invalid_argument(e);
  return c;
}

}  // namespace

std::string validate(const EndpointConfig& config) {
  if (std::string e = validate(config.stations); !e.empty()) return e;
  if (config.local.empty()) return "the endpoint owns no station; allowed: one or more of the network's stations";
  for (std::uint8_t a : config.local) {
    const bool known = std::any_of(config.stations.begin(), config.stations.end(),
                                   [a](const StationConfig& s) { return s.address == a; });
    if (!known) return "local station " + std::to_string(a) + " is not in the network's station list";
  }
  if (config.lost_after_cycles < 1 || config.lost_after_cycles > 100000)
    return "lost_after_cycles is " + std::to_string(config.lost_after_cycles) + "; allowed: 1..100000";
  return {};
}

Endpoint::Endpoint(EndpointConfig config, std::unique_ptr<Link> link)
    : config_(checked(config)),
      link_(std::move(link)),
      memory_(config_.stations),
      participation_(remoteAddresses(config_), config_.lost_after_cycles) {
  if (!link_) throw std::invalid_argument("the endpoint has no link");
}

std::uint64_t Endpoint::rejected() const {
  std::uint64_t n = 0;
  for (std::size_t i = 1; i < counts_.size(); ++i) n += counts_[i];
  return n;
}

Verdict Endpoint::accept(const std::uint8_t* data, std::size_t size) {
  Verdict v = decodeFrame(data, size, frame_);
  if (v == Verdict::Accepted) {
    const StationConfig* s = memory_.station(frame_.address);
    const bool local = std::find(config_.local.begin(), config_.local.end(), frame_.address) != config_.local.end();
    if (s == nullptr)
      v = Verdict::UnknownStation;
    else if (local)
      v = Verdict::LocalStation;
    else if (!s->owns(frame_.first_block, frame_.block_count))
      v = Verdict::NotOwner;
    else if (participation_.participating(frame_.address) && !cycleAfter(frame_.cycle, last_cycle_[frame_.address]))
      v = Verdict::OutOfOrder;  // a station that was lost or never heard may restart its counter
  }
  ++counts_[static_cast<std::size_t>(v)];
  if (v != Verdict::Accepted) return v;
  memory_.write(frame_.address, frame_.first_block, frame_.data.data(), frame_.block_count);
  last_cycle_[frame_.address] = frame_.cycle;
  participation_.heard(frame_.address);
  return v;
}

void Endpoint::receive() {
  link_->receive([this](const std::uint8_t* data, std::size_t size) { accept(data, size); });
  participation_.endCycle();
}

bool Endpoint::write(std::uint8_t address, std::size_t first_block, const std::uint8_t* data, std::size_t count) {
  if (std::find(config_.local.begin(), config_.local.end(), address) == config_.local.end()) return false;
  return memory_.write(address, first_block, data, count);
}

void Endpoint::send(std::uint8_t address) {
  const StationConfig* s = memory_.station(address);
  if (s == nullptr || std::find(config_.local.begin(), config_.local.end(), address) == config_.local.end()) return;
  frame_.address = address;
  frame_.cycle = cycle_;
  frame_.first_block = s->first_block;
  frame_.block_count = s->block_count;
  std::copy_n(memory_.bytes(s->first_block), std::size_t(s->block_count) * kBlockSize, frame_.data.begin());
  const std::size_t n = encodeFrame(frame_, buffer_);
  link_->send(address, buffer_.data(), n);
}

void Endpoint::sendAll() {
  for (std::uint8_t a : config_.local) send(a);
  ++cycle_;
}

}  // namespace cunet
}  // namespace omni_hw
