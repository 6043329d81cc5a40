#include "omni_hw/cunet_key.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <new>

#include <sodium.h>

namespace omni_hw {
namespace cunet {
namespace {

std::string keygenFix(const std::string& path) { return "create one with: rosrun omni_hw cunet_keygen " + path; }

std::string octal(unsigned mode) {
  char s[8];
  std::snprintf(s, sizeof s, "%04o", mode & 07777);
  return s;
}

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

void initCrypto() {
  static const int status = sodium_init();  // 0 first time, 1 already done, -1 failure
  if (status < 0) throw std::runtime_error("libsodium failed to initialise");
}

Key::Key() {
  initCrypto();
  bytes_ = static_cast<std::uint8_t*>(sodium_malloc(kKeySize));
  if (bytes_ == nullptr) throw std::bad_alloc();
}

Key::Key(const std::uint8_t* bytes) : Key() { std::memcpy(bytes_, bytes, kKeySize); }

Key::Key(const Key& other) : Key() { std::memcpy(bytes_, other.bytes_, kKeySize); }

Key::~Key() { sodium_free(bytes_); }

Key Key::random() {
  Key k;
  randombytes_buf(k.bytes_, kKeySize);
  return k;
}

std::string expandHome(const std::string& path) {
  if (path.empty() || path[0] != '~' || (path.size() > 1 && path[1] != '/')) return path;
  const char* home = std::getenv("HOME");
  if (home == nullptr || *home == '\0')
    throw KeyFileError("key file '" + path + "' starts with ~ but $HOME is not set; give an absolute path");
  return std::string(home) + path.substr(1);
}

Key loadKeyFile(const std::string& path) {
  Fd f;
  f.fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (f.fd < 0) {
    const int e = errno;
    if (e == ENOENT) throw KeyFileError("CUnet key file " + path + " does not exist; " + keygenFix(path));
    if (e == ELOOP)
      throw KeyFileError("CUnet key file " + path + " is a symlink; refused (a link can be swapped): point the "
                         "parameter at the file itself");
    throw KeyFileError("CUnet key file " + path + " cannot be opened: " + std::strerror(e));
  }
  // fstat on the open descriptor: what is checked is what is read.
  struct stat st {};
  if (::fstat(f.fd, &st) != 0)
    throw KeyFileError("CUnet key file " + path + " cannot be examined: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw KeyFileError("CUnet key file " + path + " is not a regular file; " + keygenFix(path));
  if (st.st_uid != ::geteuid())
    throw KeyFileError("CUnet key file " + path + " is owned by uid " + std::to_string(st.st_uid) +
                       ", not by this user (uid " + std::to_string(::geteuid()) +
                       "); run as its owner, or make a key of your own: rosrun omni_hw cunet_keygen FILE");
  if (st.st_mode & 077)
    throw KeyFileError("CUnet key file " + path + " has mode " + octal(st.st_mode) +
                       ": group or others may read or write it; fix: chmod 600 " + path);
  if (st.st_size != static_cast<off_t>(kKeySize))
    throw KeyFileError("CUnet key file " + path + " has " + std::to_string(st.st_size) + " bytes, not " +
                       std::to_string(kKeySize) + "; " + keygenFix(path) + " --force");
  Key key;  // locked memory first, then the bytes go straight into it
  std::uint8_t* out = key.bytes_;
  std::size_t got = 0;
  while (got < kKeySize) {
    const ssize_t n = ::read(f.fd, out + got, kKeySize - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw KeyFileError("CUnet key file " + path + " could not be read whole; " + keygenFix(path) + " --force");
    got += static_cast<std::size_t>(n);
  }
  std::uint8_t extra;
  if (::read(f.fd, &extra, 1) != 0)
    throw KeyFileError("CUnet key file " + path + " is longer than " + std::to_string(kKeySize) + " bytes; " +
                       keygenFix(path) + " --force");
  return key;
}

void createKeyFile(const std::string& path, bool force) {
  initCrypto();
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (!force) throw KeyFileError("CUnet key file " + path + " exists; refused to overwrite it (add --force to replace it)");
    if (S_ISDIR(st.st_mode)) throw KeyFileError("CUnet key file " + path + " is a directory");
    if (::unlink(path.c_str()) != 0)
      throw KeyFileError("CUnet key file " + path + " cannot be replaced: " + std::strerror(errno));
  }
  const auto slash = path.rfind('/');
  if (slash != std::string::npos && slash > 0) {
    const std::string dir = path.substr(0, slash);
    if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST)
      throw KeyFileError("CUnet key file " + path + ": cannot create its folder " + dir + ": " + std::strerror(errno));
  }
  Fd f;
  f.fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (f.fd < 0) throw KeyFileError("CUnet key file " + path + " cannot be created: " + std::strerror(errno));
  const Key key = Key::random();
  bool ok = ::fchmod(f.fd, 0600) == 0;  // the umask may have taken bits away, never added; be explicit
  std::size_t put = 0;
  while (ok && put < kKeySize) {
    const ssize_t n = ::write(f.fd, key.data() + put, kKeySize - put);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ok = false;
    else put += static_cast<std::size_t>(n);
  }
  ok = ok && ::fsync(f.fd) == 0;
  if (!ok) {
    const std::string e = std::strerror(errno);
    ::unlink(path.c_str());
    throw KeyFileError("CUnet key file " + path + " could not be written: " + e);
  }
}

}  // namespace cunet
}  // namespace omni_hw
