#include "firmware_if/lcm_inbox.hpp"

#include <cstdio>
#include <ctime>

namespace pronk::lcmio {
namespace {

double monotonicSeconds() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

LcmInbox::LcmInbox(std::string process, std::string channel)
    : process_(std::move(process)), channel_(std::move(channel)) {}

void LcmInbox::refuse(std::uint64_t& counter, const char* what, const char* detail, std::size_t size) noexcept {
  ++counter;
  const double now = monotonicSeconds();
  if (now - last_log_ < log_interval) {
    ++unlogged_;
    return;
  }
  // A flood of bad datagrams costs one line a second, and the line says how many it stands for.
  if (unlogged_ > 0) {
    std::fprintf(stderr, "%s: %s: refused a %zu-byte message (%s: %s); %llu more refused since the last report\n",
                 process_.c_str(), channel_.c_str(), size, what, detail, static_cast<unsigned long long>(unlogged_));
  } else {
    std::fprintf(stderr, "%s: %s: refused a %zu-byte message (%s: %s)\n", process_.c_str(), channel_.c_str(), size,
                 what, detail);
  }
  last_log_ = now;
  unlogged_ = 0;
  ++log_lines_;
}

}  // namespace pronk::lcmio
