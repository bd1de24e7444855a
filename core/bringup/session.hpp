// What every moving bring-up verb stands on: the robot's buses with per-joint commands and
// readings, a guardian that takes every driver out of motor mode when this process ends however
// it ends, and the operator's dead-man and e-stop.
//
// The guardian is a forked child holding the same bus sockets and a pipe from this process: when
// the pipe closes (a clean exit, a crash, SIGKILL) it sends exit-motor-mode to every configured
// driver, three times, and exits. It ignores SIGINT and SIGTERM, which a terminal or a test sends
// to the whole process group, so that it outlives the verb it guards.
#pragma once

#include <poll.h>
#include <sys/types.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/bringup/scan.hpp"
#include "core/common/joint_command.hpp"
#include "firmware_if/imu_protocol.hpp"
#include "firmware_if/mit_protocol.hpp"

namespace pronk::bringup {

struct JointReading {
  double q = 0.0, qd = 0.0, tau = 0.0;  // joint side, through the config's motor map
  bool fresh = false;                   // answered since the last collect()
  std::int64_t at_ns = 0;               // when (CLOCK_MONOTONIC)
};

class Session {
 public:
  Session(const model::Robot& robot, const BusOpener& open);
  ~Session();  // every driver out of motor mode, the guardian told and reaped
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  void special(int joint, can::mit::Special s);
  // Every driver asked for its state with exit-motor-mode (which keeps it out of motor mode).
  void probe();
  // Every driver its command (joint side, through the config's map).
  void command(const std::vector<JointCommand>& c);
  // Replies and IMU samples until deadline_ns.
  void collect(std::int64_t deadline_ns);
  void allOutOfMotorMode();

  const std::vector<JointReading>& readings() const { return readings_; }
  const std::optional<can::imu::Sample>& imu() const { return imu_; }
  std::uint64_t imuSamples() const { return imu_samples_; }
  pid_t guardian() const { return guardian_; }

 private:
  void send(int joint, const can::CanFrame& f);
  void handle(std::size_t slot, const can::CanFrame& f);

  const model::Robot& robot_;
  std::vector<int> bus_index_;  // slot → logical bus
  std::vector<std::unique_ptr<can::CanBus>> buses_;
  std::vector<std::size_t> slot_of_joint_;
  std::vector<pollfd> fds_;
  std::size_t imu_slot_ = 0;
  can::imu::Assembler assembler_;
  std::optional<can::imu::Sample> imu_;
  std::uint64_t imu_samples_ = 0;
  std::vector<JointReading> readings_;
  pid_t guardian_ = -1;
  int guardian_pipe_ = -1;
};

// A verb's fixed command rate: wait() collects replies until the next period begins.
class Pacer {
 public:
  Pacer(Session& s, double rate_hz)
      : s_(s), period_(static_cast<std::int64_t>(1e9 / rate_hz)), next_(can::monotonicNs()) {}
  void wait() {
    next_ += period_;
    s_.collect(next_);
  }
  std::int64_t now() const { return next_; }  // the period's start, CLOCK_MONOTONIC

 private:
  Session& s_;
  std::int64_t period_;
  std::int64_t next_;
};

// The operator's hands on the verb: motion only while the dead-man is held; an e-stop ends it.
class Operator {
 public:
  virtual ~Operator() = default;
  // Takes what the operator did since the last call.
  virtual void update(std::int64_t now_ns) = 0;
  virtual bool held(std::int64_t now_ns) const = 0;
  virtual bool estop() const = 0;
  // The way the held key asks a jog to go: +1, −1, or 0 for a key without a way.
  virtual int way() const { return 0; }
};

// From a file descriptor (the terminal, raw, when it is one; a pipe in tests): any byte holds the
// dead-man for `hold_s` after it (a held key repeats, so it stays held), except the e-stop keys:
// x, q, ESC, Ctrl-C. End of file is an e-stop. The way: + = k up, - j down.
class KeyboardOperator final : public Operator {
 public:
  explicit KeyboardOperator(int fd, double hold_s);
  ~KeyboardOperator() override;  // the terminal back as it was
  void update(std::int64_t now_ns) override;
  bool held(std::int64_t now_ns) const override;
  bool estop() const override { return estop_; }
  int way() const override { return way_; }

 private:
  int fd_;
  int way_ = 0;
  std::int64_t hold_ns_;
  std::int64_t last_ns_ = -1;
  bool estop_ = false;
  bool restore_ = false;
  struct Saved;
  std::unique_ptr<Saved> saved_;
};

}  // namespace pronk::bringup
