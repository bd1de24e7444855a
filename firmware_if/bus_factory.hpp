// Opens a bus from its spec: an interface name (vcan0, can0: SocketCAN) or the userspace bus,
// `udp`, `udp:GROUP`, `udp:GROUP:PORT` or `udp::PORT`.
#pragma once

#include <memory>
#include <string>

#include "firmware_if/can_bus.hpp"

namespace pronk::can {

std::unique_ptr<CanBus> openBus(const std::string& spec);

// The spec of logical bus `index` given a base spec: vcan0 -> vcan<index>, can0 -> can<index>,
// udp[:GROUP][:PORT] -> the same group, port + index (one port per bus).
std::string busSpec(const std::string& base, int index);

}  // namespace pronk::can
