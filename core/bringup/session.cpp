#include "core/bringup/session.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>

#include "firmware_if/bus_factory.hpp"

namespace pronk::bringup {

Session::Session(const model::Robot& robot, const BusOpener& open) : robot_(robot) {
  const model::RobotConfig& c = robot.config;
  auto slot = [&](int bus) { return can::busSlot(bus_index_, buses_, bus, open); };
  for (const auto& m : c.motors) slot_of_joint_.push_back(slot(m.bus));
  imu_slot_ = slot(c.imu_bus);
  for (const auto& b : buses_) fds_.push_back({b->fd(), POLLIN, 0});
  readings_.resize(c.motors.size());

  int p[2];
  if (pipe(p) != 0) throw std::runtime_error("bring-up: cannot create the guardian's pipe");
  guardian_ = fork();
  if (guardian_ < 0) throw std::runtime_error("bring-up: cannot fork the guardian");
  if (guardian_ == 0) {
    // The guardian: waits for the pipe to close, then every driver out of motor mode. Only
    // async-signal-safe calls from here (the parent may have had threads).
    signal(SIGINT, SIG_IGN);
    signal(SIGTERM, SIG_IGN);
    close(p[1]);
    char byte;
    while (read(p[0], &byte, 1) != 0) {
    }
    for (int round = 0; round < 3; ++round) {
      for (std::size_t k = 0; k < c.motors.size(); ++k) {
        buses_[slot_of_joint_[k]]->send(
            can::mit::specialFrame(can::mit::Special::kExitMotorMode, static_cast<std::uint32_t>(c.motors[k].id)));
      }
      usleep(2000);
    }
    _exit(0);
  }
  close(p[0]);
  guardian_pipe_ = p[1];
}

Session::~Session() {
  allOutOfMotorMode();
  close(guardian_pipe_);
  if (guardian_ > 0) waitpid(guardian_, nullptr, 0);
}

void Session::send(int joint, const can::CanFrame& f) {
  buses_[slot_of_joint_[static_cast<std::size_t>(joint)]]->send(f);
}

void Session::special(int joint, can::mit::Special s) {
  send(joint, can::mit::specialFrame(s, static_cast<std::uint32_t>(robot_.config.motors[joint].id)));
}

void Session::allOutOfMotorMode() {
  for (int k = 0; k < static_cast<int>(readings_.size()); ++k) special(k, can::mit::Special::kExitMotorMode);
}

void Session::probe() {
  for (JointReading& r : readings_) r.fresh = false;
  allOutOfMotorMode();
}

void Session::command(const std::vector<JointCommand>& commands) {
  for (std::size_t k = 0; k < readings_.size(); ++k) {
    readings_[k].fresh = false;
    const JointCommand& c = commands[k];
    const auto& m = robot_.config.motors[k];
    const can::mit::Command cmd{m.motorAngle(c.q_des), m.direction * c.qd_des, c.kp, c.kd, m.direction * c.tau_ff};
    can::CanFrame f;
    if (can::mit::encodeCommand(cmd, *can::mit::findActuator(m.model), static_cast<std::uint32_t>(m.id), f) !=
        can::mit::EncodeStatus::kRefusedNonFinite) {
      send(static_cast<int>(k), f);
    }
  }
}

void Session::handle(std::size_t slot, const can::CanFrame& f) {
  if (slot == imu_slot_ && assembler_.add(f)) {
    if (auto s = assembler_.take()) {
      imu_ = s;
      ++imu_samples_;
    }
    return;
  }
  if (f.extended || f.remote || f.error || f.len < 6) return;
  const model::RobotConfig& c = robot_.config;
  for (std::size_t k = 0; k < c.motors.size(); ++k) {
    const auto& m = c.motors[k];
    if (slot_of_joint_[k] != slot || f.data[0] != m.id) continue;
    if (const auto r = can::mit::decodeReply(f, *can::mit::findActuator(m.model))) {
      readings_[k] = {m.jointAngle(r->p), m.direction * r->v, m.direction * r->t, true, can::monotonicNs()};
    }
    return;
  }
}

void Session::collect(std::int64_t deadline_ns) {
  can::CanFrame f;
  for (std::int64_t now = can::monotonicNs();; now = can::monotonicNs()) {
    for (std::size_t s = 0; s < buses_.size(); ++s)
      while (buses_[s]->receive(f, 0)) handle(s, f);
    if (now >= deadline_ns) return;
    for (pollfd& p : fds_) p.revents = 0;
    ::poll(fds_.data(), fds_.size(), std::max(1, static_cast<int>((deadline_ns - now) / 1000000)));
  }
}

struct KeyboardOperator::Saved {
  termios t;
  int flags = -1;  // the descriptor's status flags
};

KeyboardOperator::KeyboardOperator(int fd, double hold_s)
    : fd_(fd), hold_ns_(static_cast<std::int64_t>(hold_s * 1e9)), saved_(std::make_unique<Saved>()) {
  if (isatty(fd) && tcgetattr(fd, &saved_->t) == 0) {
    termios raw = saved_->t;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO | ISIG);  // Ctrl-C a byte, handled as an e-stop
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    restore_ = tcsetattr(fd, TCSANOW, &raw) == 0;
  }
  saved_->flags = fcntl(fd, F_GETFL);
  fcntl(fd, F_SETFL, saved_->flags | O_NONBLOCK);
}

// The terminal as it was: a shell sharing it would otherwise read a non-blocking, raw stdin.
KeyboardOperator::~KeyboardOperator() {
  if (restore_) tcsetattr(fd_, TCSANOW, &saved_->t);
  if (saved_->flags >= 0) fcntl(fd_, F_SETFL, saved_->flags);
}

void KeyboardOperator::update(std::int64_t now_ns) {
  unsigned char buf[64];
  while (true) {
    const ssize_t n = read(fd_, buf, sizeof buf);
    if (n == 0 && !isatty(fd_)) estop_ = true;  // the pipe closed: nobody holds the dead-man
    if (n <= 0) return;
    for (ssize_t i = 0; i < n; ++i) {
      const unsigned char b = buf[i];
      if (b == 'x' || b == 'q' || b == 27 || b == 3) estop_ = true;
      way_ = (b == '+' || b == '=' || b == 'k') ? 1 : (b == '-' || b == 'j') ? -1 : 0;
    }
    last_ns_ = now_ns;
  }
}

bool KeyboardOperator::held(std::int64_t now_ns) const {
  return !estop_ && last_ns_ >= 0 && now_ns - last_ns_ <= hold_ns_;
}

}  // namespace pronk::bringup
