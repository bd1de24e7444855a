// Socket receive with an absolute deadline, shared by the transports.
#pragma once

#include <sys/socket.h>
#include <sys/types.h>
#include <cstdint>

namespace pronk::can {

// True if fd became readable before deadline_ns (CLOCK_MONOTONIC); false on timeout. EINTR
// restarts the wait.
bool waitReadable(int fd, std::int64_t deadline_ns);

// recvmsg without blocking past deadline_ns: the byte count, or kTimedOut, or kFailed (errno set).
inline constexpr ssize_t kTimedOut = -1;
inline constexpr ssize_t kFailed = -2;
ssize_t receiveUntil(int fd, msghdr& msg, std::int64_t deadline_ns);

// The kernel's receive timestamp (SCM_TIMESTAMPNS, CLOCK_REALTIME ns) in msg, or 0 if none.
std::int64_t kernelTimestampNs(msghdr& msg);

}  // namespace pronk::can
