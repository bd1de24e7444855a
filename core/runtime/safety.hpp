// The safety state machine:
//
//   PASSIVE ──stand──▶ STAND_UP ──done──▶ STAND ──walk──▶ LOCOMOTION ──stand──▶ STAND
//      ▲
//      └──reset── DAMPING ◀── any fault, from any active state
//      └──reset── E_STOP  ◀── operator e-stop, from any state; latched until reset
//
// Faults: a motor that missed K replies in a row, the IMU silent, a joint beyond its limits, base
// roll or pitch beyond limits, estimator divergence, a loop stalled past the drivers' watchdog
// (they went limp), command frames to our motors that this controller did not send (another
// master on the bus; a fault unless configured off); in STAND and LOCOMOTION, where the robot
// carries its weight on its joints, a driver that has left motor mode (during a stand-up the
// controller re-arms it instead); a joint reading that jumped further than the joint can move.
// Every transition carries its reason; the last ones are kept in a ring for telemetry.
//
// An operator request the machine does not take is refused with its reason (refusal()), for the
// operator's acknowledgement: walk outside STAND, stand or walk in DAMPING or E_STOP, a reset
// with nothing to reset, and a stand-up while a joint still moves (a robot still falling or being
// put down: its posture is not the one the stand-up would start from). A walk asked for within
// stand_settle of entering STAND waits for it and then starts. A lost operator is not
// the machine's business: the controller zeroes the motion of a walk whose commands stop, and
// the robot walks on the spot until told to stand. Fixed-size throughout: a step allocates nothing.
#pragma once

#include <array>
#include <cstdint>

namespace pronk::runtime {

enum class Mode : std::uint8_t { kPassive, kStandUp, kStand, kLocomotion, kDamping, kEStop };
const char* modeName(Mode m);

struct SafetyLimits {
  // K: a motor silent this many periods in a row is lost (8: 5 % frame loss trips it once in hours).
  int missed_replies = 8;
  int imu_missed = 10;                // periods in a row without an IMU sample: the IMU is lost
  double max_roll = 0.7;              // rad
  double max_pitch = 0.7;             // rad
  double joint_margin = 0.02;         // rad beyond the config's limits before it is a fault
  double stand_up_joint_speed = 1.0;  // rad/s: a stand is refused while a joint moves faster
  // s in STAND before a walk starts: one asked for sooner waits (a trot started 5 ms after the
  // stand-up on a 10° slope tripped a knee's limit; 0.3 s later it walks).
  double stand_settle = 0.3;
  bool foreign_commands_fault = true;  // another master's command frames while powered: DAMPING
};

struct SafetyInputs {
  double time = 0.0;                    // s, controller clock
  const int* missed_replies = nullptr;  // per motor, consecutive periods without a reply
  int imu_missed = 0;                   // consecutive periods without an IMU sample
  const double* q_j = nullptr;          // joint angles, config order
  const double* q_min = nullptr;        // joint limits, config order
  const double* q_max = nullptr;
  int joints = 0;
  double roll = 0.0, pitch = 0.0;
  bool estimator_diverged = false;
  const double* qd_j = nullptr;       // joint velocities, config order (the stand-up guard)
  bool estop = false;                 // operator e-stop (latches)
  bool reset = false;                 // operator reset (leaves DAMPING and E_STOP for PASSIVE)
  bool shutdown = false;              // the controller is stopping: DAMPING, for good
  bool loop_stalled = false;          // this tick came later than the drivers' watchdog allows
  int driver_out_of_motor_mode = -1;  // a joint whose driver answers but no longer acts, or −1
  int implausible_joint = -1;         // a joint whose reading jumped beyond what it can move, or −1
  int foreign_commands = 0;           // command frames to our motors this period that we did not send
  int foreign_joint = -1;             // the joint the last of them addressed
  bool request_stand = false;         // PASSIVE → STAND_UP, LOCOMOTION → STAND
  bool stand_at_once = false;         // ... without waiting for the joints to come to rest
  bool request_walk = false;          // STAND → LOCOMOTION
  bool stand_up_done = false;         // the stand-up trajectory reached the nominal stance
};

struct Transition {
  double time = 0.0;
  Mode from = Mode::kPassive, to = Mode::kPassive;
  const char* reason = "";  // a string literal
  int detail = -1;          // the motor or joint concerned, or −1
};

// A request of the last step that was not taken, and why.
inline constexpr const char* kRefusalStillMoving = "a joint is still moving: let the robot come to rest, then stand";
struct Refusal {
  const char* reason = nullptr;  // a string literal; null: nothing refused
  int detail = -1;               // the joint concerned, or −1
};

class SafetyMonitor {
 public:
  explicit SafetyMonitor(const SafetyLimits& limits = {});

  Mode step(const SafetyInputs& in);
  Mode mode() const { return mode_; }

  std::uint64_t transitions() const { return count_; }  // since construction
  // The newest transitions, newest last (at most kHistory).
  static constexpr int kHistory = 16;
  const Transition& transition(int back) const;  // 0 = the newest
  std::uint64_t refusedRequests() const { return refused_; }
  const Refusal& refusal() const { return refusal_; }  // of the last step
  bool walkPending() const { return walk_pending_; }   // a walk asked for, waiting for the stand to settle

 private:
  void go(Mode to, double time, const char* reason, int detail = -1);
  void refuse(const char* reason, int detail = -1);
  void requests(const SafetyInputs& in);

  SafetyLimits limits_;
  Mode mode_ = Mode::kPassive;
  std::array<Transition, kHistory> ring_{};
  std::uint64_t count_ = 0, refused_ = 0;
  Refusal refusal_;
  bool walk_pending_ = false;
  double entered_s_ = 0.0;  // when the mode was entered
};

}  // namespace pronk::runtime
