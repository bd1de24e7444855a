// One CAN frame as one UDP datagram, in the msgpack map python-can's `udp_multicast` interface
// uses (can/interfaces/udp_multicast/utils.py: pack_message):
//   {timestamp: float, arbitration_id: int, is_extended_id: bool, is_remote_frame: bool,
//    is_error_frame: bool, channel: nil, dlc: int, data: bin, is_fd: bool,
//    bitrate_switch: bool, error_state_indicator: bool}
// The decoder takes any key order, skips keys it does not know, and refuses anything that is
// not a classic frame (FD, more than 8 bytes, ids out of range, truncated or malformed msgpack).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware_if/can_bus.hpp"

namespace pronk::can::udp {

inline constexpr std::size_t kMaxDatagram = 512;

// Returns the datagram length written into out (kMaxDatagram is always enough).
std::size_t encodeFrame(const CanFrame& frame, double timestamp_s, std::span<std::uint8_t, kMaxDatagram> out);

// False for anything that is not one valid classic frame.
bool decodeFrame(std::span<const std::uint8_t> datagram, CanFrame& frame);

}  // namespace pronk::can::udp
