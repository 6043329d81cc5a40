// cunet_keygen: writes a new CUnet bus key, 32 random bytes in a file of mode 0600.
//   rosrun omni_hw cunet_keygen [--force] FILE
// Refuses to replace an existing file unless --force. Exit code 0 on success, 1 otherwise.
#include <cstdio>
#include <cstring>
#include <string>

#include "omni_hw/cunet_key.hpp"

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: cunet_keygen [--force] FILE\n"
               "  writes a new 32-byte CUnet bus key to FILE (mode 0600); --force replaces an existing FILE.\n"
               "  Copy the same file to the PC and to the drivers; keep it private.\n");
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  bool force = false;
  std::string path;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--force")
      force = true;
    else if (arg == "-h" || arg == "--help" || (!arg.empty() && arg[0] == '-') || !path.empty())
      return usage();
    else
      path = arg;
  }
  if (path.empty()) return usage();
  try {
    path = omni_hw::cunet::expandHome(path);
    omni_hw::cunet::createKeyFile(path, force);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cunet_keygen: %s\n", e.what());
    return 1;
  }
  std::printf("cunet_keygen: wrote a new key to %s (mode 0600)\n", path.c_str());
  return 0;
}
