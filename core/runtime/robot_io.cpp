#include "core/runtime/robot_io.hpp"

#include <algorithm>

#include "core/common/error.hpp"
#include "firmware_if/bus_factory.hpp"
#include "firmware_if/sync_protocol.hpp"

namespace pronk::runtime {

RobotIo::RobotIo(const model::Robot& robot, const std::string& bus_base, bool lockstep)
    : RobotIo(
          robot, [&](int bus) { return can::openBus(can::busSpec(bus_base, bus)); }, lockstep) {}

RobotIo::RobotIo(const model::Robot& robot, const BusOpener& open, bool lockstep) : robot_(robot), lockstep_(lockstep) {
  const int nj = robot.model.nj;
  auto slot = [&](int bus) { return can::busSlot(bus_index_, buses_, bus, open); };
  for (int k = 0; k < nj; ++k) {
    const model::MotorMapEntry& m = robot.config.motors[k];
    motor_slot_.push_back(slot(m.bus));
    range_.push_back(can::mit::findActuator(m.model));
    if (range_.back() == nullptr) throw InputError(robot.config.config_path, "unknown actuator model " + m.model);
  }
  imu_slot_ = slot(robot.config.imu_bus);
  // Replies carry the motor id in byte 0: which joint each (bus, id) is, decided once.
  joint_of_.assign(buses_.size(), {});
  for (auto& table : joint_of_) table.fill(-1);
  for (int k = 0; k < nj; ++k)
    joint_of_[motor_slot_[k]][static_cast<std::uint8_t>(robot.config.motors[k].id)] = static_cast<std::int16_t>(k);
  for (const auto& b : buses_) fds_.push_back({b->fd(), POLLIN, 0});
  r_.q = Eigen::VectorXd::Zero(nj);
  r_.qd = Eigen::VectorXd::Zero(nj);
  r_.tau = Eigen::VectorXd::Zero(nj);
  r_.missed.assign(static_cast<std::size_t>(nj), 0);
  r_.answered.assign(static_cast<std::size_t>(nj), 0);
  frames_to_.assign(static_cast<std::size_t>(nj), 0);
  frames_asked_.assign(static_cast<std::size_t>(nj), 0);
  replies_from_.assign(static_cast<std::size_t>(nj), 0);
}

void RobotIo::sendSpecial(can::mit::Special s) {
  for (std::size_t k = 0; k < motor_slot_.size(); ++k) {
    const auto id = static_cast<std::uint32_t>(robot_.config.motors[k].id);
    if (!buses_[motor_slot_[k]]->send(can::mit::specialFrame(s, id))) ++stats_.send_failures;
    ++sent_;
    if (frames_to_[k] < 255) ++frames_to_[k];
  }
}

void RobotIo::write(const std::vector<JointCommand>& commands) {
  for (std::size_t k = 0; k < motor_slot_.size() && k < commands.size(); ++k) {
    const model::MotorMapEntry& m = robot_.config.motors[k];
    const JointCommand& c = commands[k];
    const can::mit::Command mc{m.motorAngle(c.q_des), m.direction * c.qd_des, c.kp, c.kd, m.direction * c.tau_ff};
    can::CanFrame f;
    const can::mit::EncodeStatus status = can::mit::encodeCommand(mc, *range_[k], static_cast<std::uint32_t>(m.id), f);
    if (status == can::mit::EncodeStatus::kClamped) {
      ++stats_.clamped_commands;
      stats_.clamped_joint = static_cast<int>(k);
    }
    if (status == can::mit::EncodeStatus::kRefusedNonFinite) {
      // Never send garbage: a zero-torque, damping-only frame instead.
      can::mit::encodeCommand({0.0, 0.0, 0.0, c.kd > 0 ? c.kd : 1.0, 0.0}, *range_[k], static_cast<std::uint32_t>(m.id),
                              f);
      ++stats_.send_failures;
    }
    if (!buses_[motor_slot_[k]]->send(f)) ++stats_.send_failures;
    ++sent_;
    if (frames_to_[k] < 255) ++frames_to_[k];
  }
  closePeriod();
}

void RobotIo::closePeriod() {
  // What this period asked: replies are counted against it until the next period's frames go out.
  frames_asked_.swap(frames_to_);
  std::fill(frames_to_.begin(), frames_to_.end(), 0);
  if (lockstep_) {
    if (!buses_[imu_slot_]->send(can::sync::encode({period_, sent_}))) ++stats_.send_failures;
  }
  sync_period_ = period_;
  ++period_;
  sent_ = 0;
}

void RobotIo::handle(std::size_t slot, const can::CanFrame& f) {
  if (slot == imu_slot_ && lockstep_ && can::sync::isDone(f)) {
    done_ = done_ || can::sync::getPeriod(f) == sync_period_;  // a late DONE of an earlier period is not this one's
    return;
  }
  if (slot == imu_slot_ && assembler_.add(f)) {
    if (auto s = assembler_.take()) {
      r_.imu = *s;
      r_.imu_fresh = true;
    }
    return;
  }
  // A frame to one of our motors' ids is a command (or special frame) from some master. A bus
  // never hands a process its own frames, so it is someone else's.
  if (!f.extended && f.id != 0 && f.id < 256 && joint_of_[slot][f.id] >= 0) {
    ++stats_.foreign_commands;
    ++r_.foreign_commands;
    r_.foreign_joint = joint_of_[slot][f.id];
    return;
  }
  // MIT replies go to the master id 0 and carry the motor id in byte 0.
  const int k = f.id == 0 && f.len >= 1 ? joint_of_[slot][f.data[0]] : -1;
  if (k < 0) {
    ++stats_.unknown_frames;
    return;
  }
  const model::MotorMapEntry& m = robot_.config.motors[k];
  const auto rep = can::mit::decodeReply(f, *range_[k]);
  if (!rep) {
    ++stats_.malformed_replies;
    return;
  }
  const double q = m.jointAngle(rep->p);
  const auto kk = static_cast<std::size_t>(k);
  if (replies_from_[kk] < 255) ++replies_from_[kk];
  if (r_.answered[kk] && replies_from_[kk] > std::max<int>(1, frames_asked_[kk])) {
    // More answers than questions: the first reply of the period stands.
    ++stats_.duplicate_replies;
    if (std::abs(q - r_.q[k]) > 0.05) ++stats_.conflicting_replies;
    return;
  }
  r_.q[k] = q;
  r_.qd[k] = m.direction * rep->v;
  r_.tau[k] = m.direction * rep->t;
  r_.answered[static_cast<std::size_t>(k)] = 1;
}

bool RobotIo::read(std::int64_t deadline_ns) {
  std::fill(r_.answered.begin(), r_.answered.end(), 0);
  std::fill(replies_from_.begin(), replies_from_.end(), 0);
  r_.imu_fresh = false;
  r_.foreign_commands = 0;
  r_.foreign_joint = -1;
  done_ = false;
  auto all = [&] {
    return r_.imu_fresh && std::all_of(r_.answered.begin(), r_.answered.end(), [](std::uint8_t a) { return a; });
  };
  can::CanFrame f;
  bool grace = false;
  while (true) {
    for (std::size_t s = 0; s < buses_.size(); ++s)
      while (buses_[s]->receive(f, 0)) handle(s, f);
    if (all()) break;
    const std::int64_t now = can::monotonicNs();
    // In lockstep the emulator sends DONE, naming this period's SYNC, after every reply and the
    // IMU sample: once it is here, a reply still missing is lost (a dead driver), not late. A
    // few ms for the other buses' sockets, then the period goes on without it. (Not the IMU
    // sample: one from the period before, arriving late, would end this period early.)
    if (lockstep_ && done_ && !grace) {
      grace = true;
      deadline_ns = std::min(deadline_ns, now + 2000000);
    }
    if (now >= deadline_ns) break;
    const std::int64_t wait = std::min<std::int64_t>(deadline_ns - now, 1000000000);
    const timespec ts{static_cast<time_t>(wait / 1000000000), static_cast<long>(wait % 1000000000)};
    for (pollfd& p : fds_) p.revents = 0;
    ppoll(fds_.data(), fds_.size(), &ts, nullptr);
  }
  bool every = true;
  for (std::size_t k = 0; k < r_.answered.size(); ++k) {
    r_.missed[k] = r_.answered[k] ? 0 : r_.missed[k] + 1;
    every = every && r_.answered[k];
  }
  r_.imu_missed = r_.imu_fresh ? 0 : r_.imu_missed + 1;
  ++stats_.periods;
  return every;
}

}  // namespace pronk::runtime
