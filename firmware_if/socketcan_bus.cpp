#include "firmware_if/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

#include "firmware_if/posix_wait.hpp"

#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40
#endif

namespace pronk::can {

namespace {
constexpr const char* kHowToVcan =
    "create virtual buses with `sudo tools/vcan-up 4` (needs root), or use the userspace bus (--bus udp)";
}

bool SocketCanBus::kernelHasCan() {
  const int s = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) return false;
  close(s);
  return true;
}

SocketCanBus::SocketCanBus(const std::string& interface) : name_(interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) throw BusError("'" + interface + "' is not an interface name");
  fd_ = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    throw BusError(name_ + ": this kernel has no SocketCAN (AF_CAN: " + std::strerror(errno) +
                   "); load the can, can_raw and vcan modules, run inside tools/in-vm, or use the userspace bus "
                   "(--bus udp)");
  }
  const unsigned index = if_nametoindex(interface.c_str());
  if (index == 0) {
    close(fd_);
    fd_ = -1;
    throw BusError(name_ + ": no such CAN interface; " + kHowToVcan);
  }
  const can_err_mask_t errors = CAN_ERR_MASK;
  setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors);
  const int one = 1;
  setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
  setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const std::string why = std::strerror(errno);
    close(fd_);
    fd_ = -1;
    throw BusError(name_ + ": cannot bind (" + why + "); is it a CAN interface, and up?");
  }
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) close(fd_);
}

void SocketCanBus::setFilters(std::span<const CanFilter> filters) {
  storeFilters(filters);
  // The kernel filters too, so unwanted frames never wake us; empty = everything.
  std::array<can_filter, 32> k{};
  for (std::size_t i = 0; i < filters.size(); ++i) {
    k[i].can_id = filters[i].id;
    k[i].can_mask = filters[i].mask;
  }
  if (filters.empty()) {
    k[0] = can_filter{0, 0};
    setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, k.data(), sizeof(can_filter));
  } else {
    setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, k.data(), static_cast<socklen_t>(filters.size() * sizeof(can_filter)));
  }
}

bool SocketCanBus::send(const CanFrame& f) {
  if (!isValid(f) || f.error) {
    ++stats_.malformed;
    return false;
  }
  can_frame k{};
  k.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0) | (f.remote ? CAN_RTR_FLAG : 0);
  k.can_dlc = f.len;
  std::memcpy(k.data, f.data.data(), 8);
  return countSend(write(fd_, &k, sizeof k), sizeof k);
}

void SocketCanBus::handleErrorFrame(std::uint32_t can_id, const std::uint8_t* data) {
  ++stats_.errors;
  if ((can_id & CAN_ERR_BUSOFF) != 0) {
    if (state_ != BusState::kBusOff) ++stats_.bus_off;
    state_ = BusState::kBusOff;
  }
  if ((can_id & CAN_ERR_RESTARTED) != 0) state_ = BusState::kActive;
  if ((can_id & CAN_ERR_CRTL) != 0) {
    const std::uint8_t c = data[1];
    if ((c & CAN_ERR_CRTL_RX_OVERFLOW) != 0 || (c & CAN_ERR_CRTL_TX_OVERFLOW) != 0) ++stats_.rx_dropped;
    if ((c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
      state_ = BusState::kErrorPassive;
    } else if ((c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0 && state_ == BusState::kActive) {
      state_ = BusState::kErrorWarning;
    }
    if ((c & CAN_ERR_CRTL_ACTIVE) != 0) state_ = BusState::kActive;
  }
}

bool SocketCanBus::receive(CanFrame& frame, std::int64_t deadline_ns) {
  for (;;) {
    can_frame k{};
    iovec iov{&k, sizeof k};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = receiveUntil(fd_, msg, deadline_ns);
    if (n == kTimedOut) return false;
    if (n == kFailed) {
      ++stats_.errors;
      return false;
    }
    const std::int64_t stamp = kernelTimestampNs(msg);
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        stats_.rx_dropped += drops - kernel_drops_;  // the kernel's count is cumulative
        kernel_drops_ = drops;
      }
    }
    if (n != static_cast<ssize_t>(sizeof k) || k.can_dlc > 8) {
      ++stats_.malformed;
      continue;
    }
    if ((k.can_id & CAN_ERR_FLAG) != 0) {
      handleErrorFrame(k.can_id & CAN_ERR_MASK, k.data);
      continue;
    }
    frame = CanFrame{};
    frame.extended = (k.can_id & CAN_EFF_FLAG) != 0;
    frame.remote = (k.can_id & CAN_RTR_FLAG) != 0;
    frame.id = k.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    frame.len = k.can_dlc;
    std::memcpy(frame.data.data(), k.data, 8);
    frame.timestamp_ns = stamp != 0 ? stamp : realtimeNs();
    if (!passes(frame)) continue;
    ++stats_.rx;
    return true;
  }
}

}  // namespace pronk::can
