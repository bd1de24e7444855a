#include "firmware_if/posix_wait.hpp"

#include <poll.h>
#include <cerrno>
#include <cstring>
#include <ctime>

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

ssize_t receiveUntil(int fd, msghdr& msg, std::int64_t deadline_ns) {
  const socklen_t name_len = msg.msg_namelen;
  const std::size_t control_len = msg.msg_controllen;
  for (;;) {
    msg.msg_namelen = name_len;
    msg.msg_controllen = control_len;
    const ssize_t n = recvmsg(fd, &msg, MSG_DONTWAIT);
    if (n >= 0) return n;
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return kFailed;
    if (!waitReadable(fd, deadline_ns)) return kTimedOut;
  }
}

std::int64_t kernelTimestampNs(msghdr& msg) {
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts;
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
    }
  }
  return 0;
}

}  // namespace pronk::can
