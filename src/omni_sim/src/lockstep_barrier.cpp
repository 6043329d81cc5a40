#include "omni_sim/lockstep_barrier.hpp"

namespace omni_sim {

namespace {
constexpr double kTimeEps = 1e-6;  // stamps are whole nanoseconds
}

void LockstepBarrier::sync(const std::string& client, double until, std::uint64_t published,
                           const std::string& publisher, double wall_now) {
  Client& c = clients_[client];
  c.until = until;
  c.published = published;
  c.publisher = publisher.empty() ? client : publisher;
  c.heard = wall_now;
}

std::optional<std::string> LockstepBarrier::blocking(double t) const {
  for (const auto& [name, c] : clients_) {
    // A client wants to see the state at `until` before the simulation moves past it, and
    // its inputs must all have arrived.
    const bool behind = c.until < t - kTimeEps;
    const bool inputs_in_flight = receivedFrom(c.publisher) < publishedBy(c.publisher);
    if (behind || inputs_in_flight) return name;
  }
  return std::nullopt;
}

bool LockstepBarrier::wouldHold(double t) const {
  for (const auto& [name, c] : clients_)
    if (c.until < t - kTimeEps) return true;
  return false;
}

std::uint64_t LockstepBarrier::publishedBy(const std::string& publisher) const {
  std::uint64_t n = 0;
  for (const auto& [name, c] : clients_)
    if (c.publisher == publisher) n += c.published;
  return n;
}

std::uint64_t LockstepBarrier::receivedFrom(const std::string& publisher) const {
  const auto it = received_.find(publisher);
  return it == received_.end() ? 0 : it->second;
}

const LockstepBarrier::Client* LockstepBarrier::find(const std::string& client) const {
  const auto it = clients_.find(client);
  return it == clients_.end() ? nullptr : &it->second;
}

void LockstepBarrier::addWait(const std::string& client, double seconds) {
  const auto it = clients_.find(client);
  if (it != clients_.end()) it->second.waited += seconds;
}

std::vector<std::string> LockstepBarrier::dropPublisher(const std::string& publisher) {
  std::vector<std::string> dropped;
  for (auto it = clients_.begin(); it != clients_.end();) {
    if (it->second.publisher == publisher) {
      dropped.push_back(it->first);
      it = clients_.erase(it);
    } else {
      ++it;
    }
  }
  return dropped;
}

}  // namespace omni_sim
