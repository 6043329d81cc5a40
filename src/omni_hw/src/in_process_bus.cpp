#include "omni_hw/in_process_bus.hpp"

#include <algorithm>

namespace omni_hw {
namespace cunet {

class InProcessBus::BusLink : public Link {
 public:
  explicit BusLink(std::shared_ptr<InProcessBus> bus) : bus_(std::move(bus)) {
    std::lock_guard<std::mutex> lock(bus_->mutex_);
    bus_->links_.push_back(this);
  }
  ~BusLink() override {
    std::lock_guard<std::mutex> lock(bus_->mutex_);
    bus_->links_.erase(std::remove(bus_->links_.begin(), bus_->links_.end(), this), bus_->links_.end());
  }
  void send(std::uint8_t, const std::uint8_t* data, std::size_t size) override {
    std::lock_guard<std::mutex> lock(bus_->mutex_);
    for (BusLink* other : bus_->links_)
      if (other != this) other->inbox_.emplace_back(data, data + size);
  }
  void receive(const DatagramHandler& handler) override {
    std::deque<std::vector<std::uint8_t>> inbox;
    {
      std::lock_guard<std::mutex> lock(bus_->mutex_);
      inbox.swap(inbox_);
    }
    for (const auto& d : inbox) handler(d.data(), d.size());
  }
  std::string describe() const override { return "in-process bus"; }

 private:
  std::shared_ptr<InProcessBus> bus_;
  std::deque<std::vector<std::uint8_t>> inbox_;  // guarded by bus_->mutex_
};

std::unique_ptr<Link> InProcessBus::attach() { return std::make_unique<BusLink>(shared_from_this()); }

}  // namespace cunet
}  // namespace omni_hw
