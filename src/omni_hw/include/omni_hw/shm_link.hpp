// CUnet frames in POSIX shared memory between processes of one user on one host (ROS-free).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "omni_hw/cunet_frame.hpp"
#include "omni_hw/cunet_link.hpp"

namespace omni_hw {
namespace cunet {

// A POSIX shared-memory segment of 64 slots (one per address), each with a sequence
// counter (seqlock) and the station's latest frame. Readers report a slot once per new
// write. Several processes of the same user may open the same name; the first creates it
// (mode 0600). A segment owned by another user, open to group or others, or of the wrong
// size is refused. Each local station is held by an open-file-description write lock on
// byte `address` of the segment, so two live endpoints can never own the same station; the
// last endpoint to close cleanly removes the name. All refusals throw std::runtime_error
// naming the segment and the fix.
class ShmLink : public Link {
 public:
  // `local` are the addresses this endpoint writes (it never reports their slots).
  ShmLink(const std::string& name, std::vector<std::uint8_t> local);
  ~ShmLink() override;
  void send(std::uint8_t address, const std::uint8_t* data, std::size_t size) override;
  void receive(const DatagramHandler& handler) override;
  std::string describe() const override;
  // Removes the segment's name (it stays mapped by whoever has it open).
  static void unlink(const std::string& name);
  // Whether this endpoint created the segment (rather than opening an existing one).
  bool created() const { return created_; }

 private:
  struct Segment;
  std::string name_;
  std::vector<std::uint8_t> local_;
  int fd_ = -1;  // kept open: the station locks belong to its open file description
  bool created_ = false;
  Segment* segment_ = nullptr;
  std::array<std::uint32_t, kMaxAddress + 1> last_seq_{};
  std::vector<std::uint8_t> scratch_;
};

}  // namespace cunet
}  // namespace omni_hw
