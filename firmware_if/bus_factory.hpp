// Opens a bus from its spec: an interface name (vcan0, can0: SocketCAN) or the userspace bus,
// `udp`, `udp:GROUP`, `udp:GROUP:PORT` or `udp::PORT`.
#pragma once

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "firmware_if/can_bus.hpp"

namespace pronk::can {

std::unique_ptr<CanBus> openBus(const std::string& spec);

// The spec of logical bus `index` given a base spec: vcan0 -> vcan<index>, can0 -> can<index>,
// udp[:GROUP][:PORT] -> the same group, port + index (one port per bus).
std::string busSpec(const std::string& base, int index);

// A process's buses, each logical bus opened once: the slot of `bus` in (index, buses), opened
// with open(bus) the first time it is asked for. index[slot] is the logical bus.
template <typename Open>
std::size_t busSlot(std::vector<int>& index, std::vector<std::unique_ptr<CanBus>>& buses, int bus, Open&& open) {
  const auto it = std::find(index.begin(), index.end(), bus);
  if (it != index.end()) return static_cast<std::size_t>(it - index.begin());
  index.push_back(bus);
  buses.push_back(open(bus));
  return buses.size() - 1;
}

}  // namespace pronk::can
