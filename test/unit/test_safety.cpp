// The safety state machine: the normal sequence, every fault from every powered mode, the
// latching e-stop, refused requests, and the recorded reasons.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>

#include "core/runtime/safety.hpp"
#include "test/support/alloc_counter.hpp"

namespace pronk::runtime {
namespace {

struct Bench {
  std::array<int, 12> missed{};
  std::array<double, 12> q{}, qd{}, q_min{}, q_max{};
  SafetyInputs in;
  Bench() {
    q_min.fill(-1.0);
    q_max.fill(1.0);
    in.missed_replies = missed.data();
    in.q_j = q.data();
    in.qd_j = qd.data();
    in.q_min = q_min.data();
    in.q_max = q_max.data();
    in.joints = 12;
  }
  // One step with the given one-off requests, then the requests cleared.
  Mode step(SafetyMonitor& s, double dt = 0.001) {
    in.time += dt;
    const Mode m = s.step(in);
    in.request_stand = in.request_walk = in.reset = in.stand_up_done = false;
    return m;
  }
};

// Drives a fresh monitor to `target` through the normal sequence.
void driveTo(SafetyMonitor& s, Bench& b, Mode target) {
  if (target == Mode::kPassive) return;
  b.in.request_stand = true;
  ASSERT_EQ(b.step(s), Mode::kStandUp);
  if (target == Mode::kStandUp) return;
  b.in.stand_up_done = true;
  ASSERT_EQ(b.step(s), Mode::kStand);
  if (target == Mode::kStand) return;
  b.in.request_walk = true;
  ASSERT_EQ(b.step(s, SafetyLimits{}.stand_settle), Mode::kLocomotion);
}

// A walk asked for as the stand begins waits for the stand to settle, then starts by itself; a
// stand asked for meanwhile cancels it, and so does a fault.
// A fresh monitor in STAND with a walk asked for at once.
void walkAtOnce(SafetyMonitor& s, Bench& b, Mode& after) {
  driveTo(s, b, Mode::kStand);
  b.in.request_walk = true;
  after = b.step(s);
}

TEST(Safety, AWalkJustAfterTheStandUpWaitsForTheStandToSettle) {
  const double settle = SafetyLimits{}.stand_settle;
  SafetyMonitor s;
  Bench b;
  Mode after;
  walkAtOnce(s, b, after);
  EXPECT_EQ(after, Mode::kStand);
  EXPECT_TRUE(s.walkPending());
  EXPECT_EQ(s.refusal().reason, nullptr) << "taken, not refused";
  EXPECT_EQ(b.step(s, settle - 0.01), Mode::kStand);
  EXPECT_EQ(b.step(s, 0.01), Mode::kLocomotion);
  EXPECT_STREQ(s.transition(0).reason, "operator: walk");
  EXPECT_FALSE(s.walkPending());

  SafetyMonitor c;
  Bench d;
  walkAtOnce(c, d, after);
  d.in.request_stand = true;
  d.step(c);
  EXPECT_FALSE(c.walkPending()) << "a stand cancels it";
  EXPECT_EQ(d.step(c, settle), Mode::kStand);

  SafetyMonitor f;
  Bench g;
  walkAtOnce(f, g, after);
  g.in.loop_stalled = true;
  EXPECT_EQ(g.step(f), Mode::kDamping);
  EXPECT_FALSE(f.walkPending()) << "a fault cancels it";
}

TEST(Safety, TheNormalSequenceAndItsReasons) {
  SafetyMonitor s;
  Bench b;
  EXPECT_EQ(b.step(s), Mode::kPassive);
  driveTo(s, b, Mode::kLocomotion);
  b.in.request_stand = true;
  EXPECT_EQ(b.step(s), Mode::kStand);
  EXPECT_EQ(s.transitions(), 4u);
  EXPECT_STREQ(s.transition(0).reason, "operator: stand");
  EXPECT_EQ(s.transition(0).from, Mode::kLocomotion);
  EXPECT_STREQ(s.transition(1).reason, "operator: walk");
  EXPECT_STREQ(s.transition(3).reason, "operator: stand");
  EXPECT_EQ(s.transition(3).from, Mode::kPassive);
}

TEST(Safety, WalkingIsRefusedUntilStanding) {
  SafetyMonitor s;
  Bench b;
  b.in.request_walk = true;
  EXPECT_EQ(b.step(s), Mode::kPassive);
  EXPECT_EQ(s.refusedRequests(), 1u);
  EXPECT_EQ(s.transitions(), 0u);
}

// Each fault, from each powered mode, goes to DAMPING with its reason; PASSIVE ignores them.
TEST(Safety, EveryFaultFromEveryPoweredModeGoesToDamping) {
  struct FaultCase {
    const char* reason;
    void (*apply)(Bench&);
  };
  const FaultCase faults[] = {
      {"motor lost: no reply", [](Bench& b) { b.missed[7] = SafetyLimits{}.missed_replies; }},
      {"IMU lost: no sample", [](Bench& b) { b.in.imu_missed = SafetyLimits{}.imu_missed; }},
      {"joint beyond its limits", [](Bench& b) { b.q[4] = 1.05; }},
      {"base roll or pitch beyond limits", [](Bench& b) { b.in.pitch = -0.8; }},
      {"state estimator diverged", [](Bench& b) { b.in.estimator_diverged = true; }},
      {"loop stalled past the drivers' watchdog", [](Bench& b) { b.in.loop_stalled = true; }},
  };
  for (Mode start : {Mode::kStandUp, Mode::kStand, Mode::kLocomotion}) {
    for (const FaultCase& f : faults) {
      SafetyMonitor s;
      Bench b;
      driveTo(s, b, start);
      f.apply(b);
      EXPECT_EQ(b.step(s), Mode::kDamping) << modeName(start) << " " << f.reason;
      EXPECT_STREQ(s.transition(0).reason, f.reason);
      EXPECT_EQ(s.transition(0).from, start);
      // It stays there whatever is asked, until a reset.
      b.in.request_stand = true;
      EXPECT_EQ(b.step(s), Mode::kDamping);
      b.in.reset = true;
      EXPECT_EQ(b.step(s), Mode::kPassive);
    }
  }
  for (const FaultCase& f : faults) {
    SafetyMonitor s;
    Bench b;
    f.apply(b);
    EXPECT_EQ(b.step(s), Mode::kPassive) << "unpowered: " << f.reason;
  }
}

TEST(Safety, AMotorIsLostAfterKMissedRepliesNotBefore) {
  SafetyMonitor s(SafetyLimits{});
  Bench b;
  driveTo(s, b, Mode::kStand);
  const int k = SafetyLimits{}.missed_replies;
  b.missed[2] = k - 1;
  EXPECT_EQ(b.step(s), Mode::kStand);
  b.missed[2] = k;
  EXPECT_EQ(b.step(s), Mode::kDamping);
  EXPECT_EQ(s.transition(0).detail, 2);
}

TEST(Safety, ALostImuStopsEveryPoweredModeButNotPassive) {
  SafetyMonitor passive;
  Bench p;
  p.in.imu_missed = 100;
  EXPECT_EQ(p.step(passive), Mode::kPassive) << "nothing is powered";
  for (Mode start : {Mode::kStandUp, Mode::kStand, Mode::kLocomotion}) {
    SafetyMonitor s;
    Bench b;
    driveTo(s, b, start);
    b.in.imu_missed = 9;
    EXPECT_EQ(b.step(s), start) << "nine periods are tolerated";
    b.in.imu_missed = 10;
    EXPECT_EQ(b.step(s), Mode::kDamping);
    EXPECT_STREQ(s.transition(0).reason, "IMU lost: no sample");
  }
}

// Every request a mode does not take is refused with a reason the operator can act on, and
// changes nothing; a refusal lasts one step.
TEST(Safety, RefusedRequestsSayWhy) {
  struct Case {
    Mode from;
    bool stand, walk, reset;
    const char* reason;
  };
  const Case cases[] = {
      {Mode::kPassive, false, true, false, "walk starts from STAND: stand first"},
      {Mode::kStandUp, false, true, false, "the stand-up is under way: walk once in STAND"},
      {Mode::kPassive, false, false, true, "nothing to reset: not in DAMPING or E_STOP"},
      {Mode::kLocomotion, false, false, true, "nothing to reset: not in DAMPING or E_STOP"},
  };
  for (const Case& c : cases) {
    SafetyMonitor s;
    Bench b;
    driveTo(s, b, c.from);
    const std::uint64_t transitions = s.transitions(), refused = s.refusedRequests();
    b.in.request_stand = c.stand;
    b.in.request_walk = c.walk;
    b.in.reset = c.reset;
    EXPECT_EQ(b.step(s), c.from) << c.reason;
    ASSERT_NE(s.refusal().reason, nullptr) << c.reason;
    EXPECT_STREQ(s.refusal().reason, c.reason);
    EXPECT_EQ(s.transitions(), transitions);
    EXPECT_EQ(s.refusedRequests(), refused + 1);
    b.step(s);
    EXPECT_EQ(s.refusal().reason, nullptr) << "a refusal is of one step";
  }
  // In DAMPING and E_STOP, stand and walk wait for a reset.
  SafetyMonitor s;
  Bench b;
  driveTo(s, b, Mode::kStand);
  b.in.loop_stalled = true;
  ASSERT_EQ(b.step(s), Mode::kDamping);
  b.in.loop_stalled = false;
  b.in.request_walk = true;
  EXPECT_EQ(b.step(s), Mode::kDamping);
  EXPECT_STREQ(s.refusal().reason, "in DAMPING after a fault: reset first");
  b.in.estop = true;
  b.in.request_stand = true;
  EXPECT_EQ(b.step(s), Mode::kEStop);
  EXPECT_STREQ(s.refusal().reason, "e-stop: the request was not taken");
  b.in.estop = false;
  b.in.request_stand = true;
  EXPECT_EQ(b.step(s), Mode::kEStop);
  EXPECT_STREQ(s.refusal().reason, "the e-stop is latched: reset first");
  // Requests that are taken, or ask for the mode already in force, refuse nothing.
  SafetyMonitor t;
  Bench c;
  driveTo(t, c, Mode::kStand);
  c.in.request_stand = true;
  EXPECT_EQ(c.step(t), Mode::kStand);
  EXPECT_EQ(t.refusal().reason, nullptr);
}

// A stand-up starts from the posture the robot is in: not while it is still falling or being put
// down (a joint moving faster than the limit), with the fastest joint named; once at rest it goes.
TEST(Safety, AStandUpWaitsForTheJointsToComeToRest) {
  SafetyMonitor s;
  Bench b;
  const double limit = SafetyLimits{}.stand_up_joint_speed;
  b.qd[3] = 0.5 * limit;
  b.qd[8] = -1.5 * limit;
  b.qd[10] = 1.2 * limit;
  b.in.request_stand = true;
  EXPECT_EQ(b.step(s), Mode::kPassive);
  ASSERT_NE(s.refusal().reason, nullptr);
  EXPECT_STREQ(s.refusal().reason, "a joint is still moving: let the robot come to rest, then stand");
  EXPECT_EQ(s.refusal().detail, 8) << "the fastest";
  b.qd[8] = std::nan("");
  b.in.request_stand = true;
  EXPECT_EQ(b.step(s), Mode::kPassive) << "an unknown speed is not at rest";
  EXPECT_EQ(s.refusal().detail, 8);
  b.qd.fill(0.9 * limit);
  b.in.request_stand = true;
  EXPECT_EQ(b.step(s), Mode::kStandUp);
  EXPECT_EQ(s.refusal().reason, nullptr);
}

TEST(Safety, TheEStopLatchesUntilAnExplicitReset) {
  for (Mode start : {Mode::kPassive, Mode::kStand, Mode::kLocomotion}) {
    SafetyMonitor s;
    Bench b;
    driveTo(s, b, start);
    b.in.estop = true;
    EXPECT_EQ(b.step(s), Mode::kEStop);
    b.in.estop = false;
    b.in.request_stand = true;
    EXPECT_EQ(b.step(s), Mode::kEStop) << "released but not reset: still stopped";
    // A reset while the e-stop is still pressed does nothing.
    b.in.estop = true;
    b.in.reset = true;
    EXPECT_EQ(b.step(s), Mode::kEStop);
    b.in.estop = false;
    b.in.reset = true;
    EXPECT_EQ(b.step(s), Mode::kPassive);
    EXPECT_STREQ(s.transition(0).reason, "operator reset");
  }
  // From DAMPING too.
  SafetyMonitor s;
  Bench b;
  driveTo(s, b, Mode::kStand);
  b.in.estimator_diverged = true;
  EXPECT_EQ(b.step(s), Mode::kDamping);
  b.in.estop = true;
  EXPECT_EQ(b.step(s), Mode::kEStop);
}

TEST(Safety, StoppingTheControllerDampsForGood) {
  SafetyMonitor s;
  Bench b;
  driveTo(s, b, Mode::kLocomotion);
  b.in.shutdown = true;
  EXPECT_EQ(b.step(s), Mode::kDamping);
  EXPECT_STREQ(s.transition(0).reason, "controller stopping");
  b.in.reset = true;
  EXPECT_EQ(b.step(s), Mode::kDamping) << "no reset out of a shutdown";
}

TEST(Safety, NonFiniteInputsAreFaultsNotPasses) {
  SafetyMonitor s;
  Bench b;
  driveTo(s, b, Mode::kStand);
  b.in.roll = std::nan("");
  EXPECT_EQ(b.step(s), Mode::kDamping);
  SafetyMonitor s2;
  Bench b2;
  driveTo(s2, b2, Mode::kStand);
  b2.q[0] = std::nan("");
  EXPECT_EQ(b2.step(s2), Mode::kDamping);
}

TEST(Safety, TheRingKeepsTheNewestTransitionsAndAStepAllocatesNothing) {
  SafetyMonitor s;
  Bench b;
  for (int i = 0; i < 30; ++i) {
    driveTo(s, b, Mode::kStand);
    b.in.estimator_diverged = true;
    b.step(s);
    b.in.estimator_diverged = false;
    b.in.reset = true;
    b.step(s);
  }
  EXPECT_EQ(s.transitions(), 120u);
  EXPECT_STREQ(s.transition(0).reason, "operator reset");
  EXPECT_STREQ(s.transition(1).reason, "state estimator diverged");
  EXPECT_STREQ(s.transition(SafetyMonitor::kHistory).reason, "") << "older than the ring";
  if (!test::allocationCountingAvailable()) GTEST_SKIP();
  test::AllocationScope scope;
  for (int i = 0; i < 1000; ++i) b.step(s);
  EXPECT_EQ(scope.count(), 0u);
}

// Another master's command frames: a fault in every powered mode (with the joint they addressed),
// counted but harmless in PASSIVE, and no fault at all when configured off.
TEST(Safety, ForeignCommandFramesAreAFaultWhilePowered) {
  for (Mode target : {Mode::kStandUp, Mode::kStand, Mode::kLocomotion}) {
    SafetyMonitor s;
    Bench b;
    driveTo(s, b, target);
    b.in.foreign_commands = 2;
    b.in.foreign_joint = 7;
    EXPECT_EQ(b.step(s), Mode::kDamping) << modeName(target);
    EXPECT_STREQ(s.transition(0).reason, "foreign command frames on the bus");
    EXPECT_EQ(s.transition(0).detail, 7);
  }
  SafetyMonitor passive;
  Bench b;
  b.in.foreign_commands = 1;
  EXPECT_EQ(b.step(passive), Mode::kPassive);
  SafetyLimits off;
  off.foreign_commands_fault = false;
  SafetyMonitor lenient(off);
  Bench c;
  driveTo(lenient, c, Mode::kStand);
  c.in.foreign_commands = 1;
  EXPECT_EQ(c.step(lenient), Mode::kStand);
}

}  // namespace
}  // namespace pronk::runtime
