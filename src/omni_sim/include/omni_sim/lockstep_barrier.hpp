// The simulator's lockstep barrier (ROS-free): which lockstep client still has to react
// before simulated time may pass t. Each client tells how far the simulator may run without
// hearing from it again (`until`) and how many inputs it has published; the simulator counts
// the inputs it receives from each caller id, and holds time t while a client is behind it or
// its inputs are still in flight. A client is dropped when it falls silent or its process goes.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace omni_sim {

class LockstepBarrier {
 public:
  struct Client {
    double until = 0.0;            // s of simulated time it lets pass
    std::uint64_t published = 0;   // inputs it has published so far
    std::string publisher;         // the caller id of its inputs
    double heard = 0.0;            // wall time (s) of its last sync
    double waited = 0.0;           // s of wall time the simulator waited for it, in all
  };

  // A sync from `client`; an empty `publisher` is the client's own name.
  void sync(const std::string& client, double until, std::uint64_t published, const std::string& publisher,
            double wall_now);
  // One input received from `publisher`.
  void input(const std::string& publisher) { ++received_[publisher]; }

  // The client that holds time `t` (behind it, or its inputs in flight); none when t may pass.
  std::optional<std::string> blocking(double t) const;
  // Whether some client lets time only up to before `t` (inputs aside).
  bool wouldHold(double t) const;
  // Inputs the clients with this caller id have published: clients in one process (nodelets
  // in a manager) share a caller id, and their inputs add up.
  std::uint64_t publishedBy(const std::string& publisher) const;
  std::uint64_t receivedFrom(const std::string& publisher) const;

  bool has(const std::string& client) const { return clients_.count(client) != 0; }
  const Client* find(const std::string& client) const;
  const std::map<std::string, Client>& clients() const { return clients_; }
  void addWait(const std::string& client, double seconds);
  void drop(const std::string& client) { clients_.erase(client); }
  // Drops every client whose inputs come from `publisher` (its process is gone); returns their names.
  std::vector<std::string> dropPublisher(const std::string& publisher);

 private:
  std::map<std::string, Client> clients_;
  std::map<std::string, std::uint64_t> received_;
};

}  // namespace omni_sim
