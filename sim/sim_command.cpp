#include "sim/sim_command.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace pronk::sim {

const char* simRejectionName(SimRejection r) {
  switch (r) {
    case SimRejection::kAction:
      return "unknown action";
    case SimRejection::kJoint:
      return "unknown joint";
    case SimRejection::kBus:
      return "bus not in use";
    case SimRejection::kNonFinite:
      return "non-finite field";
    case SimRejection::kRange:
      return "value out of range";
    case SimRejection::kCount:
      break;
  }
  return "?";
}

SimCommandValidator::SimCommandValidator(std::vector<std::string> joints, std::vector<int> buses)
    : joints_(std::move(joints)), buses_(std::move(buses)) {}

std::uint64_t SimCommandValidator::rejectedTotal() const {
  std::uint64_t n = 0;
  for (std::uint64_t r : rejected_) n += r;
  return n;
}

bool SimCommandValidator::reject(SimRejection r) {
  ++rejected_[static_cast<int>(r)];
  last_ = r;
  return false;
}

bool SimCommandValidator::validate(const pronk_lcm::sim_command_t& m, SimCommand& out) {
  using A = SimCommand::Action;
  static constexpr std::pair<const char*, A> kActions[] = {
      {"silence", A::kSilence},        {"garbage", A::kGarbage},        {"revive", A::kRevive}, {"rest", A::kRest},
      {"imu_dropout", A::kImuDropout}, {"imu_restore", A::kImuRestore}, {"unplug", A::kUnplug}, {"replug", A::kReplug},
      {"frame_loss", A::kFrameLoss},   {"extra_delay", A::kExtraDelay}, {"push", A::kPush},
      {"power_cycle", A::kPowerCycle}};
  const auto* action =
      std::find_if(std::begin(kActions), std::end(kActions), [&](const auto& a) { return m.action == a.first; });
  if (action == std::end(kActions)) return reject(SimRejection::kAction);
  SimCommand c;
  c.action = action->second;
  switch (c.action) {
    case A::kSilence:
    case A::kGarbage:
    case A::kRevive:
    case A::kRest:
    case A::kPowerCycle: {
      const auto it = std::find(joints_.begin(), joints_.end(), m.joint);
      if (it == joints_.end()) return reject(SimRejection::kJoint);
      c.joint = static_cast<int>(it - joints_.begin());
      break;
    }
    case A::kUnplug:
    case A::kReplug:
      if (std::find(buses_.begin(), buses_.end(), m.bus) == buses_.end()) return reject(SimRejection::kBus);
      c.bus = m.bus;
      break;
    case A::kFrameLoss:
    case A::kExtraDelay: {
      if (!std::isfinite(m.value)) return reject(SimRejection::kNonFinite);
      const double hi = c.action == A::kFrameLoss ? 1.0 : SimLimits::kMaxExtraDelay;
      if (m.value < 0.0 || m.value > hi) return reject(SimRejection::kRange);
      c.value = m.value;
      break;
    }
    case A::kPush:
      for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(m.force[i]) || !std::isfinite(m.torque[i])) return reject(SimRejection::kNonFinite);
        if (std::abs(m.force[i]) > SimLimits::kMaxForce || std::abs(m.torque[i]) > SimLimits::kMaxTorque)
          return reject(SimRejection::kRange);
        c.force_W[i] = m.force[i];
        c.torque_W[i] = m.torque[i];
      }
      if (!std::isfinite(m.duration)) return reject(SimRejection::kNonFinite);
      if (!(m.duration > 0.0 && m.duration <= SimLimits::kMaxPushTime)) return reject(SimRejection::kRange);
      c.duration = m.duration;
      break;
    case A::kImuDropout:
    case A::kImuRestore:
      break;
  }
  out = c;
  ++accepted_;
  return true;
}

}  // namespace pronk::sim
