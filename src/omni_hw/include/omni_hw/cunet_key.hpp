// The CUnet bus key (ROS-free): 32 random bytes shared by the PC and the drivers, kept in
// locked memory that is zeroed when freed, loaded from a file only its owner can read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace omni_hw {
namespace cunet {

constexpr std::size_t kKeySize = 32;

// libsodium's one-time initialisation; safe to call from anywhere, any number of times.
// Throws std::runtime_error if the library cannot start.
void initCrypto();

// A refused key file; the message names the file and the fix.
struct KeyFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Key {
 public:
  explicit Key(const std::uint8_t* bytes);  // copies kKeySize bytes
  Key(const Key& other);
  Key& operator=(const Key&) = delete;
  ~Key();
  const std::uint8_t* data() const { return bytes_; }
  // A fresh random key (tests, the key generator).
  static Key random();

 private:
  friend Key loadKeyFile(const std::string& path);
  Key();
  std::uint8_t* bytes_;  // sodium_malloc: guard pages, mlock, zeroed by sodium_free
};

// "~" or "~/..." expanded with $HOME; anything else unchanged. Throws KeyFileError when
// $HOME is needed and not set.
std::string expandHome(const std::string& path);

// Reads a key file: a regular file of exactly kKeySize bytes, owned by the effective user,
// not readable or writable by group or others, not a symlink. Throws KeyFileError.
Key loadKeyFile(const std::string& path);

// Writes a new random key to `path` (mode 0600, whatever the umask; created, never through
// a symlink). Refuses an existing file unless `force`. Throws KeyFileError.
void createKeyFile(const std::string& path, bool force = false);

}  // namespace cunet
}  // namespace omni_hw
