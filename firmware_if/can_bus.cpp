#include "firmware_if/can_bus.hpp"

#include <algorithm>
#include <cerrno>
#include <ctime>

namespace pronk::can {

const char* toString(BusState s) {
  switch (s) {
    case BusState::kActive:
      return "error-active";
    case BusState::kErrorWarning:
      return "error-warning";
    case BusState::kErrorPassive:
      return "error-passive";
    case BusState::kBusOff:
      return "bus-off";
  }
  return "?";
}

bool CanBus::passes(const CanFrame& f) const {
  if (n_filters_ == 0) return true;
  for (std::size_t i = 0; i < n_filters_; ++i) {
    if ((f.id & filters_[i].mask) == (filters_[i].id & filters_[i].mask)) return true;
  }
  return false;
}

void CanBus::storeFilters(std::span<const CanFilter> filters) {
  if (filters.size() > filters_.size()) throw BusError(name() + ": at most 32 receive filters");
  n_filters_ = filters.size();
  std::copy(filters.begin(), filters.end(), filters_.begin());
}

bool CanBus::countSend(long written, std::size_t expected) {
  if (written == static_cast<long>(expected)) {
    ++stats_.tx;
    return true;
  }
  if (written < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
    ++stats_.tx_dropped;
  } else {
    ++stats_.errors;
  }
  return false;
}

static std::int64_t clockNs(clockid_t c) {
  timespec t{};
  clock_gettime(c, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}
std::int64_t monotonicNs() {
  return clockNs(CLOCK_MONOTONIC);
}
std::int64_t realtimeNs() {
  return clockNs(CLOCK_REALTIME);
}

}  // namespace pronk::can
