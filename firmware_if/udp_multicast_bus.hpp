// The userspace CAN bus: frames as UDP multicast datagrams in python-can's `udp_multicast`
// format, for machines whose kernel has no CAN or where the user is not root. python-can's
// tools see and inject the traffic: can.Bus(interface="udp_multicast", channel="239.74.163.2",
// port=43113). TTL 0 by default, so datagrams never leave the machine.
#pragma once

#include <cstdint>
#include <string>

#include "firmware_if/can_bus.hpp"
#include "firmware_if/udp_frame_codec.hpp"

namespace pronk::can {

struct UdpBusOptions {
  std::string group = "239.74.163.2";  // python-can's DEFAULT_GROUP_IPv4
  std::uint16_t port = 43113;          // python-can's default port
  int ttl = 0;                         // 0: this machine only
  std::string interface_address;       // IPv4 address of the interface to use; empty: routing decides
};

class UdpMulticastBus final : public CanBus {
 public:
  explicit UdpMulticastBus(const UdpBusOptions& options);
  ~UdpMulticastBus() override;

  const std::string& name() const override { return name_; }
  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame, std::int64_t deadline_ns) override;
  void setFilters(std::span<const CanFilter> filters) override { storeFilters(filters); }
  int fd() const override { return rx_; }
  std::uint16_t sendPort() const { return tx_port_; }  // the ephemeral port our datagrams come from
  int sendFd() const { return tx_; }

 private:
  std::string name_;
  int rx_ = -1;
  int tx_ = -1;
  std::uint16_t tx_port_ = 0;  // our datagrams come from this port: ignored on receive
  std::uint32_t group_ = 0;
  std::uint16_t port_ = 0;
  std::array<std::uint8_t, udp::kMaxDatagram> buf_{};
};

}  // namespace pronk::can
