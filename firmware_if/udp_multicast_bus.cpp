#include "firmware_if/udp_multicast_bus.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

#include "firmware_if/posix_wait.hpp"

namespace pronk::can {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw BusError(name + ": " + what + " (" + std::strerror(errno) + ")");
}

}  // namespace

UdpMulticastBus::UdpMulticastBus(const UdpBusOptions& o)
    : name_("udp:" + o.group + ":" + std::to_string(o.port)), port_(o.port) {
  in_addr group{};
  if (inet_pton(AF_INET, o.group.c_str(), &group) != 1 || (ntohl(group.s_addr) >> 28) != 0xE) {
    throw BusError(name_ + ": '" + o.group + "' is not an IPv4 multicast address (224.0.0.0/4)");
  }
  group_ = group.s_addr;
  in_addr iface{};
  iface.s_addr = htonl(INADDR_ANY);
  if (!o.interface_address.empty() && inet_pton(AF_INET, o.interface_address.c_str(), &iface) != 1) {
    throw BusError(name_ + ": '" + o.interface_address + "' is not an IPv4 address");
  }
  if (o.ttl < 0 || o.ttl > 255) throw BusError(name_ + ": ttl must be 0..255");

  // Receive: bound to the group address (so buses on other groups of the same port stay apart),
  // port shared with python-can and any other node.
  rx_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (rx_ < 0) fail(name_, "cannot create a UDP socket");
  const int one = 1;
  setsockopt(rx_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  setsockopt(rx_, SOL_SOCKET, SO_REUSEPORT, &one, sizeof one);
  setsockopt(rx_, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(o.port);
  addr.sin_addr.s_addr = group_;
  if (bind(rx_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) fail(name_, "cannot bind the port");
  ip_mreq mreq{};
  mreq.imr_multiaddr.s_addr = group_;
  mreq.imr_interface = iface;
  if (setsockopt(rx_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0) {
    fail(name_, "cannot join the multicast group; is there a multicast route? (e.g. ip route add 224.0.0.0/4 dev lo)");
  }

  // Send: its own socket on an ephemeral port, which is how our own datagrams are recognized.
  // The ephemeral port may be one that another bus of this process binds next (they are all in
  // the kernel's ephemeral range): so it shares its port like the receivers do, and takes no
  // multicast (IP_MULTICAST_ALL off, no group joined), or that bus's traffic would queue here.
  tx_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (tx_ < 0) fail(name_, "cannot create a UDP socket");
  const int zero = 0;
  setsockopt(tx_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  setsockopt(tx_, SOL_SOCKET, SO_REUSEPORT, &one, sizeof one);
  setsockopt(tx_, IPPROTO_IP, IP_MULTICAST_ALL, &zero, sizeof zero);
  const unsigned char ttl = static_cast<unsigned char>(o.ttl);
  const unsigned char loop = 1;
  setsockopt(tx_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  setsockopt(tx_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop);
  if (!o.interface_address.empty()) setsockopt(tx_, IPPROTO_IP, IP_MULTICAST_IF, &iface, sizeof iface);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  if (bind(tx_, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0) fail(name_, "cannot bind the send socket");
  socklen_t len = sizeof local;
  getsockname(tx_, reinterpret_cast<sockaddr*>(&local), &len);
  tx_port_ = ntohs(local.sin_port);
  // Connected to the group: each send skips the route lookup.
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port_);
  to.sin_addr.s_addr = group_;
  if (connect(tx_, reinterpret_cast<sockaddr*>(&to), sizeof to) != 0) fail(name_, "cannot reach the multicast group");
}

UdpMulticastBus::~UdpMulticastBus() {
  if (rx_ >= 0) close(rx_);
  if (tx_ >= 0) close(tx_);
}

bool UdpMulticastBus::send(const CanFrame& frame) {
  if (!isValid(frame)) {
    ++stats_.malformed;
    return false;
  }
  const std::size_t n = udp::encodeFrame(frame, static_cast<double>(realtimeNs()) * 1e-9, buf_);
  return countSend(::send(tx_, buf_.data(), n, MSG_DONTWAIT), n);
}

bool UdpMulticastBus::receive(CanFrame& frame, std::int64_t deadline_ns) {
  for (;;) {
    sockaddr_in from{};
    iovec iov{buf_.data(), buf_.size()};
    alignas(cmsghdr) char control[64];
    msghdr msg{};
    msg.msg_name = &from;
    msg.msg_namelen = sizeof from;
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = receiveUntil(rx_, msg, deadline_ns);
    if (n == kTimedOut) return false;
    if (n == kFailed) {
      ++stats_.errors;
      return false;
    }
    if (ntohs(from.sin_port) == tx_port_) continue;  // our own datagram, looped back
    if ((msg.msg_flags & MSG_TRUNC) != 0 ||
        !udp::decodeFrame(std::span<const std::uint8_t>(buf_.data(), static_cast<std::size_t>(n)), frame)) {
      ++stats_.malformed;
      continue;
    }
    if (!passes(frame)) continue;
    const std::int64_t stamp = kernelTimestampNs(msg);
    frame.timestamp_ns = stamp != 0 ? stamp : realtimeNs();
    ++stats_.rx;
    return true;
  }
}

}  // namespace pronk::can
