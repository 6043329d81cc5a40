// CUnet endpoints in one process (ROS-free): tests and benchmark baselines.
#pragma once

#include <deque>
#include <memory>
#include <mutex>
#include <vector>

#include "omni_hw/cunet_link.hpp"

namespace omni_hw {
namespace cunet {

// Endpoints in one process: every datagram sent is queued for every other attached link.
class InProcessBus : public std::enable_shared_from_this<InProcessBus> {
 public:
  std::unique_ptr<Link> attach();

 private:
  class BusLink;
  friend class BusLink;
  std::mutex mutex_;
  std::vector<BusLink*> links_;
};

}  // namespace cunet
}  // namespace omni_hw
