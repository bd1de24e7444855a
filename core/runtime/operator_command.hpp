// Operator commands: a command_t received over LCM becomes the controller's command only if every
// field is sane. Non-finite numbers, unknown modes or gaits, stale or reordered messages are
// rejected and counted by reason; motion fields out of range are clamped (and counted as
// clamped). An e-stop is taken even from a message whose other fields are rejected: stopping
// must never depend on the rest of a message being right.
//
// Replay protection is per sender (command_t.sender, random per session) and bounded by the
// freshness window: a message older than max_age is stale whatever its sequence number, so a
// sender's last sequence only needs remembering that long. No one message can lock anybody out
// for longer: a sequence of INT64_MAX blocks its own sender id for max_age + max_future, and
// every other sender (a new pronkctl, a reset from another terminal) not at all.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/triple_buffer.hpp"
#include "firmware_if/lcm_inbox.hpp"
#include "pronk_lcm/command_t.hpp"

namespace pronk::runtime {

struct CommandLimits {
  double v_x = 2.0, v_y = 0.6, yaw_rate = 1.2;  // |·| ≤, m/s and rad/s
  double height_min = 0.3, height_max = 0.55;   // m, when not 0 (nominal)
  double max_age = 0.25;                        // s between sending and receipt
  double max_future = 0.05;                     // s a sender's clock may run ahead
  // Commands that name their period (command_t.at_utime): taken only when set (lockstep tests),
  // and at most max_ahead s of controller time ahead.
  bool scheduled = false;
  double max_ahead = 5.0;
};

enum class CommandMode : std::uint8_t { kKeep = 0, kStand = 1, kWalk = 2, kReset = 3 };

struct OperatorCommand {
  CommandMode mode = CommandMode::kKeep;
  bool estop = false;
  double v_x = 0.0, v_y = 0.0, yaw_rate = 0.0, body_height = 0.0;
  int gait = -1;  // index into the gait names; −1 = keep
};

enum class Rejection : std::uint8_t {
  kNonFinite,
  kMode,
  kGait,
  kStale,
  kFuture,
  kReordered,
  kQueueFull,
  kUnscheduled,  // names a period, to a controller that takes commands on receipt
  kTooFarAhead,  // names a period beyond max_ahead (judged by the loop, which knows the time)
  kCount
};
const char* rejectionName(Rejection r);

// The motion fields a validation clamped, as bits.
enum ClampedField : std::uint8_t { kClampedVx = 1, kClampedVy = 2, kClampedYawRate = 4, kClampedHeight = 8 };

class CommandValidator {
 public:
  CommandValidator(const CommandLimits& limits, std::vector<std::string> gait_names);

  // receipt_us: the receiver's clock (µs since the epoch) when the message arrived. False if
  // rejected; `out` is written only when accepted. estop_seen is set for any message asking
  // for an e-stop, accepted or not.
  bool validate(const pronk_lcm::command_t& msg, std::int64_t receipt_us, OperatorCommand& out, bool& estop_seen);
  // Of the last validate: why it was rejected, and which fields were clamped (ClampedField bits).
  Rejection lastRejection() const { return last_rejection_; }
  std::uint8_t lastClamped() const { return last_clamped_; }
  // The operator's explanation of the last validate's rejection (msg: the message it judged) or
  // of a clamp mask. Not for the loop: they build strings.
  std::string explainRejection(const pronk_lcm::command_t& msg, std::int64_t receipt_us) const;
  std::string explainClamp(std::uint8_t clamped) const;
  const CommandLimits& limits() const { return limits_; }
  const std::vector<std::string>& gaitNames() const { return gaits_; }

  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t clamped() const { return clamped_; }
  std::uint64_t rejected(Rejection r) const { return rejected_[static_cast<int>(r)]; }
  std::uint64_t rejectedTotal() const;

 private:
  bool reject(Rejection r);

  // The senders heard within the freshness window (a fixed table: the oldest makes way).
  struct Sender {
    std::int64_t id = 0, last_sequence = 0, last_receipt_us = 0;
    bool used = false;
  };
  static constexpr int kSenders = 16;
  Sender* findSender(std::int64_t id, std::int64_t receipt_us);
  void remember(Sender* known, std::int64_t id, std::int64_t sequence, std::int64_t receipt_us);

  CommandLimits limits_;
  std::vector<std::string> gaits_;
  std::array<Sender, kSenders> senders_{};
  std::uint64_t accepted_ = 0, clamped_ = 0;
  std::array<std::uint64_t, static_cast<int>(Rejection::kCount)> rejected_{};
  Rejection last_rejection_ = Rejection::kCount;
  std::uint8_t last_clamped_ = 0;
};

struct ReceivedCommand {
  OperatorCommand command;
  bool accepted = false;  // false: only an e-stop seen in a rejected message
  bool estop = false;
  std::uint64_t serial = 0;
  // Which message it was, for the acknowledgement, and what the validator found.
  std::int64_t sender = 0, sequence = 0;
  Rejection rejection = Rejection::kCount;  // when not accepted
  std::uint8_t clamped = 0;                 // ClampedField bits
  std::int64_t at_us = 0;                   // the period it names (controller µs), 0 = on receipt
};

// What became of one datagram on the receiving side.
struct CommandReceipt {
  bool decoded = false;                     // one whole command_t
  bool queued = false;                      // handed to the loop (accepted, or an e-stop), which acknowledges it
  pronk_lcm::command_t message;             // as decoded
  Rejection rejection = Rejection::kCount;  // not queued: why
};

// The controller's end of PRONK_COMMAND: each datagram decoded (an LcmInbox: undecodable ones
// counted), validated, and queued for the loop. `receive` runs on the telemetry thread, `take` on
// the loop; neither blocks.
class CommandReceiver {
 public:
  CommandReceiver(const CommandLimits& limits, std::vector<std::string> gait_names);

  // One datagram as it came off the wire; never throws. The receipt says whether the loop will
  // acknowledge it (queued) or the caller should (a rejection).
  CommandReceipt receive(const void* data, std::size_t size, std::int64_t receipt_us) noexcept;
  // The oldest command not yet taken, if any (call until false: every one, in order).
  bool take(ReceivedCommand& out) { return queue_.pop(out); }

  const CommandValidator& validator() const { return validator_; }
  const lcmio::ChannelCounters& counters() const { return inbox_.counters(); }
  lcmio::LcmInbox& inbox() { return inbox_; }

 private:
  lcmio::LcmInbox inbox_{"pronk-controller", "PRONK_COMMAND"};
  CommandValidator validator_;
  // Every accepted command in order (a queue, not a latest-value slot): a mode request followed
  // closely by a plain motion update must not be overwritten by it before the loop sees it.
  SpscRing<ReceivedCommand, 32> queue_;
  std::uint64_t serial_ = 0;
};

// The loop's side of commands that name their period (command_t.at_utime, lockstep tests): each
// waits here for its period, in arrival order (one due behind one that waits waits too, so the
// order the sender meant stays), and the loop takes the due ones each period. A command for
// now or for no period (an operator's) passes at once unless one waits before it; one named
// beyond max_ahead is rejected (kTooFarAhead), to be answered in its turn. An e-stop never waits:
// when its command is not taken at once, add() says to take the e-stop now. Fixed capacity, no
// allocation.
class CommandSchedule {
 public:
  explicit CommandSchedule(std::int64_t max_ahead_us) : max_ahead_us_(max_ahead_us) {}
  // False if full (the command stays where it was). estop_now: take its e-stop this period.
  bool add(ReceivedCommand c, std::int64_t now_us, bool& estop_now);
  // The oldest command, if it is due at now_us.
  bool takeDue(std::int64_t now_us, ReceivedCommand& out);
  std::size_t waiting() const { return n_; }
  bool full() const { return n_ == slots_.size(); }

 private:
  std::int64_t max_ahead_us_;
  std::array<ReceivedCommand, 32> slots_{};
  std::size_t head_ = 0, n_ = 0;
};

}  // namespace pronk::runtime
