#include "firmware_if/posix_wait.hpp"

#include <poll.h>
#include <cerrno>

#include "firmware_if/can_bus.hpp"

namespace pronk::can {

bool waitReadable(int fd, std::int64_t deadline_ns) {
  for (;;) {
    const std::int64_t left = deadline_ns - monotonicNs();
    if (left <= 0) return false;
    timespec ts{static_cast<time_t>(left / 1000000000), static_cast<long>(left % 1000000000)};
    pollfd p{fd, POLLIN, 0};
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r > 0) return true;
    if (r == 0) return false;
    if (errno != EINTR) return false;
  }
}

}  // namespace pronk::can
