// A classic CAN frame and the one bus interface every transport implements (SocketCAN, the
// userspace multicast bus). Send never blocks; receive waits at most until a deadline; nothing
// here allocates after the bus is open.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace pronk::can {

inline constexpr std::uint32_t kMaxStandardId = 0x7FF;
inline constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;

struct CanFrame {
  std::uint32_t id = 0;  // 11-bit, or 29-bit when extended
  bool extended = false;
  bool remote = false;   // RTR
  bool error = false;    // an error frame (SocketCAN's CAN_ERR_FLAG); id holds the class
  std::uint8_t len = 0;  // 0..8
  std::array<std::uint8_t, 8> data{};
  std::int64_t timestamp_ns = 0;  // receive time, CLOCK_REALTIME (the kernel's stamp where it gives one)
};

// A frame a transport may put on the wire: id inside its range, at most 8 bytes.
inline bool isValid(const CanFrame& f) {
  return f.len <= 8 && f.id <= (f.extended ? kMaxExtendedId : kMaxStandardId);
}

// Accept a frame when (frame.id & mask) == (id & mask), as SocketCAN's CAN_RAW_FILTER does.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
};

enum class BusState { kActive, kErrorWarning, kErrorPassive, kBusOff };
const char* toString(BusState s);

struct BusStats {
  std::uint64_t tx = 0;          // frames handed to the transport
  std::uint64_t rx = 0;          // frames delivered to the caller
  std::uint64_t tx_dropped = 0;  // send refused: queue full (EAGAIN/ENOBUFS), never retried
  std::uint64_t rx_dropped = 0;  // frames the kernel dropped before we read them (SO_RXQ_OVFL)
  std::uint64_t errors = 0;      // error frames and transport errors
  std::uint64_t malformed = 0;   // received data that was not a valid frame, refused
  std::uint64_t bus_off = 0;     // times the controller went bus-off
};

// Thrown only while opening a bus: a missing interface, no AF_CAN in the kernel, a bad address.
class BusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;

  virtual const std::string& name() const = 0;
  // Queues one frame without blocking. False (and a tx_dropped) when it cannot go out now, or an
  // invalid frame (counted as malformed).
  virtual bool send(const CanFrame& frame) = 0;
  // The next frame that passes the filters; waits until deadline_ns (CLOCK_MONOTONIC) at most.
  // A deadline in the past polls once. False when none came.
  virtual bool receive(CanFrame& frame, std::int64_t deadline_ns) = 0;
  // Replaces the receive filters; empty = accept everything.
  virtual void setFilters(std::span<const CanFilter> filters) = 0;
  // The descriptor to poll() for readability when waiting on several buses at once.
  virtual int fd() const = 0;

  const BusStats& stats() const { return stats_; }
  BusState state() const { return state_; }

  // Calls f(frame) for every frame already waiting, without blocking; returns how many.
  template <typename F>
  int drain(F&& f) {
    CanFrame frame;
    int n = 0;
    while (receive(frame, 0)) {
      f(frame);
      ++n;
    }
    return n;
  }

 protected:
  bool passes(const CanFrame& f) const;
  void storeFilters(std::span<const CanFilter> filters);
  // Books a send of `expected` bytes that returned `written` (errno set when negative): a full
  // queue is a drop, anything else short an error. True if the frame went out.
  bool countSend(long written, std::size_t expected);

  BusStats stats_;
  BusState state_ = BusState::kActive;
  std::array<CanFilter, 32> filters_{};
  std::size_t n_filters_ = 0;
};

std::int64_t monotonicNs();
std::int64_t realtimeNs();

}  // namespace pronk::can
