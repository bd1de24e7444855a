#include "firmware_if/bus_factory.hpp"

#include <cctype>

#include "firmware_if/socketcan_bus.hpp"
#include "firmware_if/udp_multicast_bus.hpp"

namespace pronk::can {
namespace {

UdpBusOptions parseUdp(const std::string& spec) {
  UdpBusOptions o;
  if (spec == "udp") return o;
  const std::string rest = spec.substr(4);  // after "udp:"
  const auto colon = rest.find(':');
  const std::string group = rest.substr(0, colon);
  if (!group.empty()) o.group = group;
  if (colon != std::string::npos) {
    const std::string port = rest.substr(colon + 1);
    char* end = nullptr;
    const long p = std::strtol(port.c_str(), &end, 10);
    if (port.empty() || *end != '\0' || p < 1 || p > 65535) throw BusError("'" + spec + "': bad port '" + port + "'");
    o.port = static_cast<std::uint16_t>(p);
  }
  return o;
}

bool isUdp(const std::string& spec) {
  return spec == "udp" || spec.rfind("udp:", 0) == 0;
}

}  // namespace

std::unique_ptr<CanBus> openBus(const std::string& spec) {
  if (isUdp(spec)) return std::make_unique<UdpMulticastBus>(parseUdp(spec));
  return std::make_unique<SocketCanBus>(spec);
}

std::string busSpec(const std::string& base, int index) {
  if (isUdp(base)) {
    const UdpBusOptions o = parseUdp(base);
    return "udp:" + o.group + ":" + std::to_string(o.port + index);
  }
  std::size_t digits = base.size();
  while (digits > 0 && std::isdigit(static_cast<unsigned char>(base[digits - 1]))) --digits;
  const int first = digits < base.size() ? std::stoi(base.substr(digits)) : 0;
  return base.substr(0, digits) + std::to_string(first + index);
}

}  // namespace pronk::can
