// libFuzzer: any datagram on PRONK_COMMAND through the controller's own receive path
// (runtime::CommandReceiver: decode, validate, queue). Nothing may escape or crash, and whatever
// reaches the loop must be a command within its limits.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "core/runtime/operator_command.hpp"

using namespace pronk::runtime;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static CommandReceiver* rx = [] {
    auto* r = new CommandReceiver(CommandLimits{}, {"trot", "static_walk", "flying_trot"});
    r->inbox().log_interval = 1e9;  // one line, not one per input
    return r;
  }();
  // Received when it was sent (the utime field, bytes 8..15), so that fresh messages get past
  // the staleness check and the rest of the validation is reached.
  std::int64_t receipt = 0;
  if (size >= 16) {
    std::uint64_t u = 0;
    for (int i = 0; i < 8; ++i) u = (u << 8) | data[8 + i];
    receipt = static_cast<std::int64_t>(u);
  }
  rx->receive(data, size, receipt);
  const CommandLimits lim;
  ReceivedCommand rc;
  while (rx->take(rc)) {
    if (!rc.accepted) continue;
    const OperatorCommand& c = rc.command;
    if (!(std::abs(c.v_x) <= lim.v_x && std::abs(c.v_y) <= lim.v_y && std::abs(c.yaw_rate) <= lim.yaw_rate))
      __builtin_trap();
    if (c.body_height != 0.0 && !(c.body_height >= lim.height_min && c.body_height <= lim.height_max)) __builtin_trap();
    if (static_cast<int>(c.mode) > 3 || c.gait < -1 || c.gait > 2) __builtin_trap();
  }
  return 0;
}
