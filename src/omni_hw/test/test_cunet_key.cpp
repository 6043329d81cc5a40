// The bus key file: what the loader refuses, and what cunet_keygen's writer makes.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "omni_hw/cunet_key.hpp"

using namespace omni_hw::cunet;

namespace {

// A fresh folder per test, removed afterwards.
struct TempDir {
  TempDir() {
    char t[] = "/tmp/omni_cunet_key_XXXXXX";
    path = mkdtemp(t);
  }
  ~TempDir() { std::system(("rm -rf " + path).c_str()); }
  std::string file(const std::string& name) const { return path + "/" + name; }
  std::string path;
};

void writeFile(const std::string& path, std::size_t size, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  ASSERT_GE(fd, 0);
  std::string bytes(size, 'k');
  ASSERT_EQ(::write(fd, bytes.data(), size), static_cast<ssize_t>(size));
  ASSERT_EQ(::fchmod(fd, mode), 0);
  ::close(fd);
}

std::string refusal(const std::string& path) {
  try {
    loadKeyFile(path);
  } catch (const KeyFileError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(CunetKey, LoadsAGoodKeyFile) {
  TempDir d;
  writeFile(d.file("k"), 32, 0600);
  const Key k = loadKeyFile(d.file("k"));
  EXPECT_EQ(k.data()[0], 'k');
  EXPECT_EQ(k.data()[31], 'k');
  const Key copy(k);
  EXPECT_EQ(copy.data()[5], 'k');
  EXPECT_NE(copy.data(), k.data());
}

TEST(CunetKey, RefusesAMissingFileNamingTheKeygen) {
  TempDir d;
  const std::string e = refusal(d.file("none"));
  EXPECT_TRUE(has(e, d.file("none"))) << e;
  EXPECT_TRUE(has(e, "does not exist")) << e;
  EXPECT_TRUE(has(e, "rosrun omni_hw cunet_keygen " + d.file("none"))) << e;
}

TEST(CunetKey, RefusesAnythingButThirtyTwoBytes) {
  TempDir d;
  for (std::size_t size : {0u, 31u, 33u, 64u}) {
    writeFile(d.file("k"), size, 0600);
    const std::string e = refusal(d.file("k"));
    EXPECT_TRUE(has(e, std::to_string(size) + " bytes, not 32")) << size << ": " << e;
    EXPECT_TRUE(has(e, d.file("k"))) << e;
  }
}

TEST(CunetKey, RefusesAFileGroupOrOthersMayRead) {
  TempDir d;
  for (mode_t mode : {0640, 0604, 0620, 0602, 0644, 0660}) {
    writeFile(d.file("k"), 32, mode);
    const std::string e = refusal(d.file("k"));
    EXPECT_TRUE(has(e, "chmod 600 " + d.file("k"))) << std::oct << mode << ": " << e;
  }
  writeFile(d.file("k"), 32, 0400);  // read-only for the owner is fine
  EXPECT_EQ(refusal(d.file("k")), "");
}

TEST(CunetKey, RefusesASymlinkEvenToAGoodKey) {
  TempDir d;
  writeFile(d.file("real"), 32, 0600);
  ASSERT_EQ(::symlink(d.file("real").c_str(), d.file("link").c_str()), 0);
  const std::string e = refusal(d.file("link"));
  EXPECT_TRUE(has(e, "symlink")) << e;
  EXPECT_TRUE(has(e, d.file("link"))) << e;
}

TEST(CunetKey, RefusesAFileOfAnotherUser) {
  TempDir d;
  writeFile(d.file("k"), 32, 0600);
  if (::geteuid() != 0) {
    // Only root can give a file away; as a user the check is still covered by the code path
    // of any file not created here, but it cannot be staged.
    GTEST_SKIP() << "not root: cannot chown a file to another user";
  }
  const int fd = ::open(d.file("k").c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::fchown(fd, 4242, static_cast<gid_t>(-1)), 0);
  ::close(fd);
  const std::string e = refusal(d.file("k"));
  EXPECT_TRUE(has(e, "owned by uid 4242")) << e;
  EXPECT_TRUE(has(e, d.file("k"))) << e;
}

TEST(CunetKey, TheGeneratorWritesMode0600AndNeverOverwritesUnlessForced) {
  TempDir d;
  const mode_t old = ::umask(0);  // the widest umask must not widen the file
  createKeyFile(d.file("new.key"));
  ::umask(old);
  struct stat st {};
  ASSERT_EQ(::stat(d.file("new.key").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(st.st_size, 32);
  const Key first = loadKeyFile(d.file("new.key"));
  const std::string before(reinterpret_cast<const char*>(first.data()), kKeySize);
  try {
    createKeyFile(d.file("new.key"));
    FAIL() << "overwrote an existing key";
  } catch (const KeyFileError& e) {
    EXPECT_TRUE(has(e.what(), "--force")) << e.what();
  }
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(loadKeyFile(d.file("new.key")).data()), kKeySize), before);
  createKeyFile(d.file("new.key"), true);
  EXPECT_NE(std::string(reinterpret_cast<const char*>(loadKeyFile(d.file("new.key")).data()), kKeySize), before);
  // Never through a symlink: with --force the link itself is replaced, its target untouched.
  writeFile(d.file("target"), 5, 0600);
  ASSERT_EQ(::symlink(d.file("target").c_str(), d.file("via").c_str()), 0);
  EXPECT_THROW(createKeyFile(d.file("via")), KeyFileError);
  createKeyFile(d.file("via"), true);
  ASSERT_EQ(::stat(d.file("target").c_str(), &st), 0);
  EXPECT_EQ(st.st_size, 5);
  EXPECT_EQ(refusal(d.file("via")), "");
}

TEST(CunetKey, ExpandsALeadingTilde) {
  const char* home = std::getenv("HOME");
  ASSERT_NE(home, nullptr);
  EXPECT_EQ(expandHome("~/.ros/omni_cunet.key"), std::string(home) + "/.ros/omni_cunet.key");
  EXPECT_EQ(expandHome("~"), std::string(home));
  EXPECT_EQ(expandHome("/abs/k"), "/abs/k");
  EXPECT_EQ(expandHome("~other/k"), "~other/k");
}
