#include "omni_hw/shm_link.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace omni_hw {
namespace cunet {

namespace {
constexpr std::uint32_t kShmMagic = 0x43554e54;  // "CUNT"
constexpr std::uint32_t kShmVersion = 1;

struct ShmSlot {
  std::atomic<std::uint32_t> seq;  // odd while the owner writes
  std::uint32_t size;
  std::uint8_t data[kMaxFrameSize];
};
}  // namespace

struct ShmLink::Segment {
  std::atomic<std::uint32_t> magic;
  std::uint32_t version;
  std::uint32_t slot_size;
  std::uint32_t reserved;
  ShmSlot slots[kMaxAddress + 1];
};

namespace {

std::string systemError(const std::string& what) { return what + ": " + std::strerror(errno); }

std::string octal(unsigned mode) {
  char s[8];
  std::snprintf(s, sizeof s, "%04o", mode & 07777);
  return s;
}

// An open-file-description lock on bytes [start, start + len): per open of the segment, not
// per process, so it also keeps two links of one process apart, and it goes with the fd.
bool ofdLock(int fd, short type, off_t start, off_t len, struct flock* conflict = nullptr) {
  struct flock l {};
  l.l_type = type;
  l.l_whence = SEEK_SET;
  l.l_start = start;
  l.l_len = len;
  if (::fcntl(fd, F_OFD_SETLK, &l) == 0) return true;
  if (conflict != nullptr) {
    *conflict = l;
    conflict->l_type = F_WRLCK;
    if (::fcntl(fd, F_OFD_GETLK, conflict) != 0) conflict->l_pid = 0;
  }
  return false;
}

}  // namespace

ShmLink::ShmLink(const std::string& name, std::vector<std::uint8_t> local)
    : name_(name), local_(std::move(local)), scratch_(kMaxFrameSize) {
  if (name.size() < 2 || name[0] != '/' || name.find('/', 1) != std::string::npos)
    throw std::runtime_error("shared memory name is '" + name + "'; allowed: '/name' with no other '/'");
  for (std::uint8_t a : local_)
    if (a < 1 || a > kMaxAddress) throw std::runtime_error("local station " + std::to_string(a) + " is not in 1..63");
  const std::string file = "/dev/shm" + name;
  auto refuse = [&](const std::string& why) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("shared memory " + name + " " + why);
  };
  fd_ = ::shm_open(name.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd_ >= 0) {
    created_ = true;
    if (::fchmod(fd_, 0600) != 0 || ::ftruncate(fd_, sizeof(Segment)) != 0) {
      const std::string e = systemError("cannot be set up");
      ::shm_unlink(name.c_str());
      refuse(e);
    }
  } else if (errno == EEXIST) {
    fd_ = ::shm_open(name.c_str(), O_RDWR | O_CLOEXEC | O_NOFOLLOW, 0);
    if (fd_ < 0) refuse(systemError("exists but cannot be opened") + "; fix: rm " + file + " or run as its owner");
    struct stat st {};
    // The creator sizes it right after creating it: give it a moment.
    for (int i = 0; i < 100; ++i) {
      if (::fstat(fd_, &st) != 0) refuse(systemError("cannot be examined"));
      if (st.st_size != 0) break;
      ::usleep(1000);
    }
    if (st.st_uid != ::geteuid())
      refuse("is owned by uid " + std::to_string(st.st_uid) + ", not by this user (uid " +
             std::to_string(::geteuid()) + "); fix: rm " + file + " or run as its owner");
    if (st.st_mode & 077)
      refuse("has mode " + octal(st.st_mode) + ": group or others may read or write it; fix: rm " + file +
             " (or run as its owner and chmod 600 " + file + ")");
    if (st.st_size != static_cast<off_t>(sizeof(Segment)))
      refuse("has " + std::to_string(st.st_size) + " bytes, not the " + std::to_string(sizeof(Segment)) +
             " of this version; fix: rm " + file);
  } else {
    refuse(systemError("cannot be created"));
  }
  for (std::uint8_t a : local_) {
    struct flock other {};
    if (!ofdLock(fd_, F_WRLCK, a, 1, &other)) {
      const std::string pid = other.l_pid > 0 ? std::to_string(other.l_pid) : "unknown: an OFD lock does not name it";
      refuse("refused: station " + std::to_string(a) + " is owned by another live process (pid " + pid +
             "); stop that process, or give this one another segment");
    }
  }
  void* p = ::mmap(nullptr, sizeof(Segment), PROT_READ | PROT_WRITE, MAP_SHARED, fd_, 0);
  if (p == MAP_FAILED) refuse(systemError("cannot be mapped"));
  segment_ = static_cast<Segment*>(p);
  std::uint32_t expected = 0;
  if (segment_->magic.compare_exchange_strong(expected, kShmMagic)) {
    segment_->version = kShmVersion;
    segment_->slot_size = sizeof(ShmSlot);
  } else if (expected != kShmMagic || segment_->version != kShmVersion || segment_->slot_size != sizeof(ShmSlot)) {
    ::munmap(segment_, sizeof(Segment));
    segment_ = nullptr;
    refuse("is not a CUnet segment of this version; fix: rm " + file);
  }
  for (std::size_t a = 0; a <= kMaxAddress; ++a) last_seq_[a] = segment_->slots[a].seq.load(std::memory_order_acquire);
}

ShmLink::~ShmLink() {
  if (segment_ != nullptr) ::munmap(segment_, sizeof(Segment));
  if (fd_ < 0) return;
  // If no other endpoint holds a station, this was the last one: remove the name. The lock
  // over every station byte succeeds only then (our own locks are the same description's).
  if (ofdLock(fd_, F_WRLCK, 0, kMaxAddress + 1)) ::shm_unlink(name_.c_str());
  ::close(fd_);  // releases this description's locks
}

void ShmLink::unlink(const std::string& name) { ::shm_unlink(name.c_str()); }

void ShmLink::send(std::uint8_t address, const std::uint8_t* data, std::size_t size) {
  if (address > kMaxAddress || size > kMaxFrameSize) return;
  ShmSlot& slot = segment_->slots[address];
  const std::uint32_t s = slot.seq.load(std::memory_order_relaxed);
  const std::uint32_t writing = (s | 1u) + ((s & 1u) ? 2u : 0u);  // odd; recovers from a writer that died mid-write
  slot.seq.store(writing, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  slot.size = static_cast<std::uint32_t>(size);
  std::memcpy(slot.data, data, size);
  slot.seq.store(writing + 1, std::memory_order_release);
}

void ShmLink::receive(const DatagramHandler& handler) {
  for (std::size_t a = 1; a <= kMaxAddress; ++a) {
    if (std::find(local_.begin(), local_.end(), a) != local_.end()) continue;
    ShmSlot& slot = segment_->slots[a];
    for (int attempt = 0; attempt < 3; ++attempt) {
      const std::uint32_t s1 = slot.seq.load(std::memory_order_acquire);
      if (s1 == last_seq_[a] || (s1 & 1u)) break;  // nothing new, or being written: next cycle
      const std::size_t size = std::min<std::size_t>(slot.size, kMaxFrameSize);
      std::memcpy(scratch_.data(), slot.data, size);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (slot.seq.load(std::memory_order_relaxed) != s1) continue;  // torn: read again
      last_seq_[a] = s1;
      handler(scratch_.data(), size);
      break;
    }
  }
}

std::string ShmLink::describe() const { return "shm " + name_; }

}  // namespace cunet
}  // namespace omni_hw
