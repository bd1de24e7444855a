// The controller's non-real-time side: one thread that publishes what the loop
// hands it (through a lock-free queue, decimated) and receives the operator's commands
// (validated, then handed to the loop through a triple buffer). The loop never waits for it.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/common/triple_buffer.hpp"
#include "core/runtime/hardware_interface.hpp"
#include "core/runtime/operator_command.hpp"
#include "core/runtime/tick_record.hpp"

namespace lcm {
class LCM;
class ReceiveBuffer;
}  // namespace lcm

namespace pronk::runtime {

// What became of one operator command the loop took, as it hands it over once the period that
// took it has run: its acknowledgement (PRONK_COMMAND_ACK) is made from it on the telemetry thread.
struct CommandAck {
  double time = 0.0;  // controller clock of that period
  std::int64_t sender = 0, sequence = 0;
  bool accepted = false;                    // false: rejected (its e-stop, if any, taken)
  bool estop = false;                       // it asked for an e-stop
  Rejection rejection = Rejection::kCount;  // when not accepted
  std::uint8_t clamped = 0;                 // ClampedField bits
  Refusal refusal;                          // its mode request, not taken
  bool asked_motion = false;                // it asked for a velocity or yaw rate
  bool walk_pending = false;                // its walk waits for the stand to settle
  Mode mode = Mode::kPassive;               // after the period
  OperatorCommand taken;                    // the command as validated (clamped)
  int gait = -1;                            // the gait the operator's motion selects now
};

// One period, as the loop hands it over.
struct TelemetryItem {
  TickRecord rec;
  double compute_us = 0.0, wake_jitter_us = 0.0;
  std::int64_t deadline_misses = 0, periods = 0;
  IoStats io;
  bool has_transition = false;
  Transition transition;
  std::uint64_t commands_refused = 0;  // since start
};

class Telemetry {
 public:
  // url "" or "none": no LCM at all (the loop still runs). decimation: publish the state every
  // this many periods (safety events always).
  Telemetry(const std::string& url, const CommandLimits& limits, std::vector<std::string> gaits, int decimation);
  ~Telemetry();
  Telemetry(const Telemetry&) = delete;
  Telemetry& operator=(const Telemetry&) = delete;

  void start();
  void stop();

  // Loop side.
  void push(const TelemetryItem& item) { ring_.push(item); }
  void acknowledge(const CommandAck& ack) { acks_.push(ack); }
  // The oldest command not yet taken, if any (call until false: every one, in order).
  bool takeCommand(ReceivedCommand& out) { return commands_.take(out); }

  std::uint64_t dropped() const { return ring_.dropped() + acks_.dropped(); }
  const CommandValidator& validator() const { return commands_.validator(); }
  const lcmio::ChannelCounters& commandCounters() const { return commands_.counters(); }
  bool active() const { return lcm_ != nullptr; }

 private:
  void run();
  void publish(const TelemetryItem& item);
  void onCommand(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void publishAck(const CommandAck& ack);
  void publishRejection(const CommandReceipt& receipt, std::int64_t receipt_us);
  std::string gaitName(int gait) const;

  CommandReceiver commands_;
  int decimation_;
  SpscRing<TelemetryItem, 1024> ring_;
  SpscRing<CommandAck, 64> acks_;
  Mode mode_ = Mode::kPassive;     // the newest the loop handed over
  bool motion_timed_out_ = false;  // in the newest period
  std::string last_transition_;
  double last_transition_time_ = 0.0;
  double compute_max_ = 0.0, jitter_max_ = 0.0;
  std::int64_t count_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::unique_ptr<lcm::LCM> lcm_;  // last: destroyed first, so no handler outlives what it uses
};

// Microseconds since the epoch (CLOCK_REALTIME): what command_t.utime is measured against.
std::int64_t wallMicros();

}  // namespace pronk::runtime
