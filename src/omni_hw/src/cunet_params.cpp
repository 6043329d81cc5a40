#include "omni_hw/cunet_params.hpp"

#include <sys/stat.h>

#include <cerrno>

#include <ros/console.h>

#include "omni_description/ros_params.hpp"
#include "omni_hw/shm_link.hpp"
#include "omni_hw/udp_link.hpp"

using omni_description::ParameterError;
using omni_description::readParam;
using omni_description::readRange;

namespace omni_hw {
namespace {

int readInt(const ros::NodeHandle& nh, const std::string& name, int fallback, int lo, int hi) {
  const int v = readParam(nh, name, fallback);
  if (v < lo || v > hi)
    throw ParameterError("parameter '" + nh.resolveName(name) + "' is " + std::to_string(v) + "; allowed: " +
                         std::to_string(lo) + ".." + std::to_string(hi));
  return v;
}

}  // namespace

CunetBusConfig readCunetBusConfig(const ros::NodeHandle& nh) {
  CunetBusConfig bus;
  bus.pc_address = static_cast<std::uint8_t>(readInt(nh, "cunet/pc/address", bus.pc_address, 1, 63));
  bus.pc_first_block = static_cast<std::uint8_t>(readInt(nh, "cunet/pc/first_block", bus.pc_first_block, 0, 63));
  bus.lost_after_cycles =
      static_cast<unsigned>(readInt(nh, "cunet/lost_after_cycles", static_cast<int>(bus.lost_after_cycles), 1, 100000));
  bus.heartbeat_timeout =
      readRange(nh, "cunet/heartbeat_timeout", bus.heartbeat_timeout, 0.0, CunetBusConfig::kMaxHeartbeatTimeout);
  const auto joints = readParam(nh, "cunet/joints", std::vector<std::string>{});
  if (joints.empty())
    throw ParameterError("parameter '" + nh.resolveName("cunet/joints") +
                         "' is not set or empty; allowed: the wheel joints in eq. 1's order (load config/cunet.yaml)");
  for (const std::string& joint : joints) {
    const std::string p = "cunet/drivers/" + joint + "/";
    if (!nh.hasParam(p + "address"))
      throw ParameterError("parameter '" + nh.resolveName(p + "address") + "' is not set; every joint in '" +
                           nh.resolveName("cunet/joints") + "' needs its driver station");
    CunetDriverConfig d;
    d.joint = joint;
    d.address = static_cast<std::uint8_t>(readInt(nh, p + "address", 0, 1, 63));
    d.first_block = static_cast<std::uint8_t>(
        readInt(nh, p + "first_block", 0, 0, static_cast<int>(cunet::kBlockCount - CunetBusConfig::driverBlocks())));
    d.encoder_cpr = readRange(nh, p + "encoder_cpr", d.encoder_cpr, 0.0, 1e7);
    d.pulley_ratio = readRange(nh, p + "pulley_ratio", d.pulley_ratio, 0.0, 1000.0);
    d.direction = readInt(nh, p + "direction", 1, -1, 1);
    if (d.direction == 0)
      throw ParameterError("parameter '" + nh.resolveName(p + "direction") + "' is 0; allowed: 1 or -1");
    bus.drivers.push_back(d);
  }
  if (const std::string e = validate(bus); !e.empty()) throw ParameterError(e + " (parameters under '" + nh.resolveName("cunet") + "')");
  return bus;
}

std::unique_ptr<cunet::Link> openCunetLink(const ros::NodeHandle& nh, const CunetBusConfig& bus, CunetRole role) {
  const std::string transport = readParam<std::string>(nh, "cunet/transport", "udp");
  try {
    if (transport == "udp") {
      const std::string bind = readParam<std::string>(nh, "cunet/udp/bind_address", "127.0.0.1");
      const int pc_port = readInt(nh, "cunet/udp/pc_port", 47100, 1, 65535);
      const int drivers_port = readInt(nh, "cunet/udp/drivers_port", 47101, 1, 65535);
      const std::string pc_host = readParam<std::string>(nh, "cunet/udp/pc_host", "127.0.0.1");
      const std::string drivers_host = readParam<std::string>(nh, "cunet/udp/drivers_host", "127.0.0.1");
      cunet::UdpConfig c;
      c.bind_address = bind;
      c.port = role == CunetRole::Pc ? pc_port : drivers_port;
      c.peers = {role == CunetRole::Pc ? drivers_host + ":" + std::to_string(drivers_port)
                                       : pc_host + ":" + std::to_string(pc_port)};
      if (!cunet::isLoopbackAddress(bind)) {
        if (!readParam(nh, "cunet/udp/allow_network", false))
          throw ParameterError("parameter '" + nh.resolveName("cunet/udp/bind_address") + "' is '" + bind +
                               "', not loopback; binding the motor bus to a network needs '" +
                               nh.resolveName("cunet/udp/allow_network") +
                               "': true; allowed otherwise: 127.0.0.0/8 or ::1");
        ROS_WARN("CUnet UDP bound to %s, not loopback (cunet/udp/allow_network): the blocks are authenticated "
                 "with the bus key, but anyone on that network can flood the port", bind.c_str());
      }
      return std::make_unique<cunet::UdpLink>(c);
    }
    if (transport == "shm") {
      const std::string name = readParam<std::string>(nh, "cunet/shm/name", "/omni_cunet");
      std::vector<std::uint8_t> local;
      if (role == CunetRole::Pc)
        local.push_back(bus.pc_address);
      else
        for (const auto& d : bus.drivers) local.push_back(d.address);
      return std::make_unique<cunet::ShmLink>(name, local);
    }
  } catch (const std::runtime_error& e) {
    throw ParameterError(std::string("CUnet ") + transport + " link: " + e.what() + " (parameters under '" +
                         nh.resolveName("cunet") + "')");
  }
  if (transport == "board")
    throw ParameterError("parameter '" + nh.resolveName("cunet/transport") +
                         "' is 'board', but no CUnet board driver is built into this stack; implement "
                         "omni_hw::cunet::Link over the board's driver (see omni_hw/doc/cunet.md); allowed now: udp, shm");
  throw ParameterError("parameter '" + nh.resolveName("cunet/transport") + "' is '" + transport +
                       "'; allowed: udp, shm, board");
}

std::shared_ptr<const cunet::Key> readCunetKey(const ros::NodeHandle& nh, bool generate) {
  const std::string param = nh.resolveName("cunet/key_file");
  try {
    const std::string path = cunet::expandHome(readParam<std::string>(nh, "cunet/key_file", "~/.ros/omni_cunet.key"));
    struct stat st {};
    if (generate && ::lstat(path.c_str(), &st) != 0 && errno == ENOENT) {
      cunet::createKeyFile(path);
      ROS_INFO("CUnet: created a new bus key file %s (mode 0600)", path.c_str());
    }
    return std::make_shared<const cunet::Key>(cunet::loadKeyFile(path));
  } catch (const cunet::KeyFileError& e) {
    throw ParameterError(std::string(e.what()) + " (parameter '" + param + "')");
  }
}

}  // namespace omni_hw
