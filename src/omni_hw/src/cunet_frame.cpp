#include "omni_hw/cunet_frame.hpp"

#include <cstring>

#include <boost/crc.hpp>

#include "omni_hw/little_endian.hpp"

namespace omni_hw {
namespace cunet {

using little_endian::getU32;
using little_endian::putU32;

std::uint32_t crc32(const std::uint8_t* data, std::size_t size) {
  boost::crc_32_type crc;
  crc.process_bytes(data, size);
  return crc.checksum();
}

const char* toString(Verdict verdict) {
  switch (verdict) {
    case Verdict::Accepted: return "accepted";
    case Verdict::TooShort: return "too short";
    case Verdict::TooLong: return "too long";
    case Verdict::BadMagic: return "bad magic";
    case Verdict::BadVersion: return "bad version";
    case Verdict::BadLength: return "bad length";
    case Verdict::BadRange: return "bad block range";
    case Verdict::BadChecksum: return "bad checksum";
    case Verdict::UnknownStation: return "unknown station";
    case Verdict::LocalStation: return "claims a local station";
    case Verdict::NotOwner: return "blocks not owned";
    case Verdict::OutOfOrder: return "out of order";
    case Verdict::kCount: break;
  }
  return "?";
}

std::size_t encodeFrame(const Frame& frame, FrameBuffer& out) {
  if (frame.block_count == 0 || std::size_t(frame.first_block) + frame.block_count > kBlockCount) return 0;
  const std::size_t payload = std::size_t(frame.block_count) * kBlockSize;
  out[0] = 'C';
  out[1] = 'U';
  out[2] = kFrameVersion;
  out[3] = frame.address;
  putU32(&out[4], frame.cycle);
  out[8] = frame.first_block;
  out[9] = frame.block_count;
  std::memcpy(&out[kFrameHeaderSize], frame.data.data(), payload);
  putU32(&out[kFrameHeaderSize + payload], crc32(out.data(), kFrameHeaderSize + payload));
  return kFrameHeaderSize + payload + kFrameCheckSize;
}

Verdict decodeFrame(const std::uint8_t* data, std::size_t size, Frame& out) {
  if (data == nullptr || size < kMinFrameSize) return Verdict::TooShort;
  if (size > kMaxFrameSize) return Verdict::TooLong;
  if (data[0] != 'C' || data[1] != 'U') return Verdict::BadMagic;
  if (data[2] != kFrameVersion) return Verdict::BadVersion;
  const std::size_t first = data[8], count = data[9];
  if (count == 0 || first + count > kBlockCount) return Verdict::BadRange;
  const std::size_t payload = count * kBlockSize;
  if (size != kFrameHeaderSize + payload + kFrameCheckSize) return Verdict::BadLength;
  if (getU32(data + kFrameHeaderSize + payload) != crc32(data, kFrameHeaderSize + payload))
    return Verdict::BadChecksum;
  out.address = data[3];
  out.cycle = getU32(data + 4);
  out.first_block = static_cast<std::uint8_t>(first);
  out.block_count = static_cast<std::uint8_t>(count);
  std::memcpy(out.data.data(), data + kFrameHeaderSize, payload);
  return Verdict::Accepted;
}

}  // namespace cunet
}  // namespace omni_hw
