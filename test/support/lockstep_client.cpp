#include "test/support/lockstep_client.hpp"

#include <poll.h>

#include <algorithm>

#include "firmware_if/bus_factory.hpp"
#include "firmware_if/mit_protocol.hpp"
#include "firmware_if/sync_protocol.hpp"

namespace pronk::test {

LockstepClient::LockstepClient(const model::Robot& robot, const std::string& bus_base)
    : q(Eigen::VectorXd::Zero(robot.model.nj)),
      qd(Eigen::VectorXd::Zero(robot.model.nj)),
      tau(Eigen::VectorXd::Zero(robot.model.nj)),
      answered(robot.model.nj, false),
      robot_(robot) {
  auto open = [&](int bus) {
    if (std::find(bus_index_.begin(), bus_index_.end(), bus) != bus_index_.end()) return;
    bus_index_.push_back(bus);
    buses_.push_back(can::openBus(can::busSpec(bus_base, bus)));
  };
  for (const auto& m : robot.config.motors) open(m.bus);
  open(robot.config.imu_bus);
  imu_slot_ = static_cast<std::size_t>(std::find(bus_index_.begin(), bus_index_.end(), robot.config.imu_bus) -
                                       bus_index_.begin());
}

static std::size_t slotOf(const std::vector<int>& index, int bus) {
  return static_cast<std::size_t>(std::find(index.begin(), index.end(), bus) - index.begin());
}

bool LockstepClient::enterMotorMode(double timeout_s) {
  for (const auto& m : robot_.config.motors) {
    buses_[slotOf(bus_index_, m.bus)]->send(
        can::mit::specialFrame(can::mit::Special::kEnterMotorMode, static_cast<std::uint32_t>(m.id)));
  }
  return finishPeriod(static_cast<std::uint16_t>(robot_.config.motors.size()), timeout_s);
}

bool LockstepClient::command(const Eigen::VectorXd& q_des, const Eigen::VectorXd& qd_des, double kp, double kd,
                             const Eigen::VectorXd& tau_ff, double timeout_s) {
  for (int k = 0; k < robot_.model.nj; ++k) {
    const auto& m = robot_.config.motors[k];
    const can::mit::Command c{m.motorAngle(q_des[k]), m.direction * qd_des[k], kp, kd, m.direction * tau_ff[k]};
    can::CanFrame f;
    can::mit::encodeCommand(c, *can::mit::findActuator(m.model), static_cast<std::uint32_t>(m.id), f);
    buses_[slotOf(bus_index_, m.bus)]->send(f);
  }
  return finishPeriod(static_cast<std::uint16_t>(robot_.model.nj), timeout_s);
}

bool LockstepClient::finishPeriod(std::uint16_t frames, double timeout_s) {
  buses_[imu_slot_]->send(can::sync::encode({period_++, frames}));
  std::fill(answered.begin(), answered.end(), false);
  imu.reset();
  const std::int64_t start = can::monotonicNs();
  const std::int64_t deadline = start + static_cast<std::int64_t>(timeout_s * 1e9);
  can::CanFrame f;
  auto complete = [&] { return imu && std::all_of(answered.begin(), answered.end(), [](bool a) { return a; }); };
  std::int64_t stop_at = deadline;
  while (!complete() && can::monotonicNs() < stop_at) {
    // The emulator sends the IMU sample after every reply, but frames on different buses may arrive
    // out of that order (vcan queues per CPU; in the emulated VM a reply came over 20 ms after the
    // IMU sample). So what is missing once the sample is here is lost only after a grace that
    // scales with how long this period took: 20 ms here, longer on a slow machine.
    if (imu && stop_at == deadline) {
      const std::int64_t now = can::monotonicNs();
      stop_at = std::min(deadline, now + std::max<std::int64_t>(20000000, 10 * (now - start)));
    }
    bool any = false;
    for (std::size_t s = 0; s < buses_.size(); ++s) {
      while (buses_[s]->receive(f, 0)) {
        any = true;
        if (s == imu_slot_ && assembler_.add(f)) {
          if (auto sample = assembler_.take()) imu = sample;
          continue;
        }
        if (f.id != 0) continue;
        for (int k = 0; k < robot_.model.nj; ++k) {
          const auto& m = robot_.config.motors[k];
          if (m.bus != bus_index_[s] || f.data[0] != m.id) continue;
          const auto r = can::mit::decodeReply(f, *can::mit::findActuator(m.model));
          if (!r) {
            ++malformed_replies;
            break;
          }
          q[k] = m.jointAngle(r->p);
          qd[k] = m.direction * r->v;
          tau[k] = m.direction * r->t;
          answered[k] = true;
        }
      }
    }
    if (!any) {
      std::vector<pollfd> fds;
      for (const auto& b : buses_) fds.push_back({b->fd(), POLLIN, 0});
      poll(fds.data(), fds.size(), 5);
    }
  }
  return complete();
}

}  // namespace pronk::test
