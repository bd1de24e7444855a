// libFuzzer: any datagram on PRONK_SIM_COMMAND through the emulator's own receive path (the
// LcmInbox and the SimCommandValidator that Emulator::receiveSimCommand runs). Nothing may escape
// or crash, and an accepted command must name a real joint or bus and carry values in range.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware_if/lcm_inbox.hpp"
#include "sim/sim_command.hpp"

using namespace pronk;
using namespace pronk::sim;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static lcmio::LcmInbox* inbox = [] {
    auto* i = new lcmio::LcmInbox("fuzz", "PRONK_SIM_COMMAND");
    i->log_interval = 1e9;
    return i;
  }();
  static SimCommandValidator* validator = new SimCommandValidator({"LF_HAA", "LF_HFE", "LF_KFE"}, {0, 1, 4});
  inbox->receive<pronk_lcm::sim_command_t>(data, size, [](const pronk_lcm::sim_command_t& m) {
    SimCommand c;
    if (!validator->validate(m, c)) return;
    using A = SimCommand::Action;
    if ((c.action == A::kSilence || c.action == A::kGarbage || c.action == A::kRevive || c.action == A::kRest) &&
        !(c.joint >= 0 && c.joint < 3))
      __builtin_trap();
    if ((c.action == A::kUnplug || c.action == A::kReplug) && !(c.bus == 0 || c.bus == 1 || c.bus == 4))
      __builtin_trap();
    if (!(c.value >= 0.0 && c.value <= 1.0)) __builtin_trap();  // frame loss ≤ 1, delay ≤ 0.5 s
    if (!c.force_W.allFinite() || c.force_W.cwiseAbs().maxCoeff() > SimLimits::kMaxForce) __builtin_trap();
    if (!c.torque_W.allFinite() || c.torque_W.cwiseAbs().maxCoeff() > SimLimits::kMaxTorque) __builtin_trap();
    if (!(c.duration >= 0.0 && c.duration <= SimLimits::kMaxPushTime)) __builtin_trap();
  });
  return 0;
}
