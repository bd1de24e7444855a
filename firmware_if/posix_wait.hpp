// Waiting on one descriptor until an absolute CLOCK_MONOTONIC deadline, shared by the transports.
#pragma once

#include <cstdint>

namespace pronk::can {

// True if fd became readable before deadline_ns; false on timeout. EINTR restarts the wait.
bool waitReadable(int fd, std::int64_t deadline_ns);

}  // namespace pronk::can
