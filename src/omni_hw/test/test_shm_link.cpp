// The shared-memory link's security: the segment's mode and owner, one live owner per
// station, and the name removed by the last endpoint to close.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <memory>
#include <string>

#include "omni_hw/shm_link.hpp"

using namespace omni_hw::cunet;

namespace {

// A segment name no other test or process uses.
std::string freshName() {
  static std::atomic<int> n{0};
  const std::string name = "/omni_cunet_shm_test_" + std::to_string(getpid()) + "_" + std::to_string(n++);
  ShmLink::unlink(name);
  return name;
}

bool exists(const std::string& name) {
  struct stat st {};
  return ::stat(("/dev/shm" + name).c_str(), &st) == 0;
}

std::string refusal(const std::string& name, std::vector<std::uint8_t> local) {
  try {
    ShmLink l(name, local);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(CunetShm, CreatesTheSegmentMode0600) {
  const std::string name = freshName();
  const mode_t old = ::umask(0);
  {
    ShmLink l(name, {1});
    ::umask(old);
    EXPECT_TRUE(l.created());
    struct stat st {};
    ASSERT_EQ(::stat(("/dev/shm" + name).c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0600u);
    EXPECT_EQ(st.st_uid, ::geteuid());
    ShmLink other(name, {2});
    EXPECT_FALSE(other.created());
  }
  ::umask(old);
  EXPECT_FALSE(exists(name));
}

TEST(CunetShm, RefusesASegmentOthersMayUse) {
  const std::string name = freshName();
  const int fd = ::shm_open(name.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::fchmod(fd, 0666), 0);
  ASSERT_EQ(::ftruncate(fd, 4096), 0);
  std::string e = refusal(name, {1});
  EXPECT_TRUE(has(e, "mode 0666")) << e;
  EXPECT_TRUE(has(e, "rm /dev/shm" + name)) << e;
  ASSERT_EQ(::fchmod(fd, 0600), 0);
  e = refusal(name, {1});
  EXPECT_TRUE(has(e, "bytes, not the")) << e;  // the size of another version
  ::close(fd);
  ShmLink::unlink(name);
}

TEST(CunetShm, RefusesASegmentOfAnotherUser) {
  if (::geteuid() != 0) GTEST_SKIP() << "not root: cannot give a segment to another user";
  const std::string name = freshName();
  {
    ShmLink mine(name, {1});
  }
  const int fd = ::shm_open(name.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::fchown(fd, 4242, static_cast<gid_t>(-1)), 0);
  const std::string e = refusal(name, {1});
  EXPECT_TRUE(has(e, "owned by uid 4242")) << e;
  EXPECT_TRUE(has(e, "rm /dev/shm" + name)) << e;
  ::close(fd);
  ShmLink::unlink(name);
}

TEST(CunetShm, AStationHasOneLiveOwner) {
  const std::string name = freshName();
  auto pc = std::make_unique<ShmLink>(name, std::vector<std::uint8_t>{1});
  {
    ShmLink drivers(name, {2, 3, 4, 5});
    // A second endpoint for station 3, even in this process (its own open of the segment).
    const std::string e = refusal(name, {3});
    EXPECT_TRUE(has(e, "station 3 is owned by another live process")) << e;
    EXPECT_TRUE(has(refusal(name, {1}), "station 1 is owned")) << refusal(name, {1});
  }
  // The drivers closed: their stations are free again, and the PC still has the name.
  EXPECT_TRUE(exists(name));
  {
    ShmLink again(name, {3});
  }
  EXPECT_TRUE(exists(name));
  pc.reset();  // the last holder: the name goes
  EXPECT_FALSE(exists(name));
}
