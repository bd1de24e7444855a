// HIL: pronk-emulator and pronk-controller as two processes over CAN in lockstep (the bus named
// by PRONK_TEST_BUS: the userspace bus in a network namespace, or vcan), one run of the world
// PRONK_TEST_WORLD names (default config/worlds/hil_standing.yaml) recorded over LCM, then
// checked phase by phase: stand up from lying; hold the height within 1 cm from 4 s to the push
// (10 s in hil_standing); survive the push (50 N, 0.2 s) and settle; DAMPING within 12 ms of
// simulated time after a motor driver dies (K = 8 silent periods, so that 5 % frame loss does not
// trip it). The push and the driver's death are read from the world file, so its times are the
// test's. The estimator's error against the ground truth is reported.
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "firmware_if/lcm_subscribe.hpp"
#include "pronk_lcm/controller_state_t.hpp"
#include "pronk_lcm/ground_truth_t.hpp"
#include "pronk_lcm/safety_event_t.hpp"
#include "sim/world_config.hpp"
#include "test/support/child_process.hpp"
#include "test/support/random_robot.hpp"

namespace pronk {
namespace {

constexpr double kNominalHeight = 0.484;  // config/robots/a30.yaml nominal_stance.base_height
constexpr double kHoldFrom = 4.0;         // s: stood up (2 s) and settled
// From the world file (SetUpTestSuite): when the push comes, when the driver dies, the run's end.
double push_at = 0.0, kill_at = 0.0, end_at = 0.0;

struct Truth {
  double t, z, y, vx, vy, vz;
  bool all_feet;
};
struct State {
  double t, z, vx, vy, vz;
  std::string mode;
};
struct Event {
  double t;
  std::string from, to, reason;
  int detail;
};

struct Record {
  std::mutex m;
  std::vector<Truth> truth;
  std::vector<State> state;
  std::vector<Event> events;
  void onTruth(const lcm::ReceiveBuffer*, const std::string&, const pronk_lcm::ground_truth_t* g) {
    std::lock_guard<std::mutex> l(m);
    bool feet = g->num_feet == 4;
    for (int i = 0; i < g->num_feet; ++i) feet = feet && g->foot_contact[i];
    truth.push_back({g->utime * 1e-6, g->position[2], g->position[1], g->linear_velocity[0], g->linear_velocity[1],
                     g->linear_velocity[2], feet});
  }
  void onState(const lcm::ReceiveBuffer*, const std::string&, const pronk_lcm::controller_state_t* s) {
    std::lock_guard<std::mutex> l(m);
    state.push_back({s->utime * 1e-6, s->position[2], s->velocity[0], s->velocity[1], s->velocity[2], s->mode});
  }
  void onEvent(const lcm::ReceiveBuffer*, const std::string&, const pronk_lcm::safety_event_t* e) {
    std::lock_guard<std::mutex> l(m);
    events.push_back({e->utime * 1e-6, e->from_mode, e->to_mode, e->reason, e->detail});
  }
};

std::string env(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v != nullptr ? v : fallback;
}

class Standing : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    rec = new Record;
    const std::string src = test::sourceDir();
    const std::string bus = env("PRONK_TEST_BUS", "udp:239.74.163.2:23600");
    const std::string url = env("PRONK_TEST_LCM", "udpm://239.255.76.67:7681?ttl=0");
    const std::string world_path = env("PRONK_TEST_WORLD", (src + "/config/worlds/hil_standing.yaml").c_str());
    const sim::WorldConfig world = sim::loadWorldConfig(world_path);
    ASSERT_EQ(world.disturbances.size(), 1u) << world_path << ": one push";
    ASSERT_FALSE(world.faults.silent_joints.empty()) << world_path << ": a driver that dies";
    push_at = world.disturbances[0].start_s;
    kill_at = world.faults.silent_after_s;
    end_at = kill_at + 0.3;
    ASSERT_GE(push_at, kHoldFrom + 2.0) << world_path << ": two seconds of standing before the push";
    ASSERT_GE(kill_at, push_at + 2.0) << world_path << ": two seconds to settle after the push";
    lcm::LCM lcm(url);
    ASSERT_TRUE(lcm.good()) << url;
    lcmio::subscribeDecoded<pronk_lcm::ground_truth_t, &Record::onTruth>(lcm, "PRONK_GROUND_TRUTH", rec);
    lcmio::subscribeDecoded<pronk_lcm::controller_state_t, &Record::onState>(lcm, "PRONK_STATE", rec);
    lcmio::subscribeDecoded<pronk_lcm::safety_event_t, &Record::onEvent>(lcm, "PRONK_SAFETY", rec);
    test::ChildProcess emulator({test::helperPath("../tools/pronk-emulator"), src + "/config/robots/a30.yaml",
                                 "--world", world_path, "--bus", bus, "--clock",
                                 "lockstep", "--lcm", url, "--ground-truth-every", "5", "--idle-timeout", "60"});
    ASSERT_NE(emulator.readLine(60).find("ready"), std::string::npos);
    test::ChildProcess controller({test::helperPath("../tools/pronk-controller"), src + "/config/robots/a30.yaml",
                                   "--bus", bus, "--clock", "lockstep", "--lcm", url, "--decimation", "5", "--stand",
                                   "--duration", std::to_string(end_at), "--lockstep-timeout", "30"});
    // Record until the controller is done (its summary line) or a generous wall limit.
    std::string line;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(20);
    for (;;) {
      if (std::chrono::steady_clock::now() > give_up) break;
      lcm.handleTimeout(100);
      line = controller.readLine(0.0);
      if (line.find("periods") != std::string::npos) break;
      if (line.empty() && controller.pid() < 0) break;
      std::lock_guard<std::mutex> l(rec->m);
      if (!rec->state.empty() && rec->state.back().t > end_at + 1.0) break;
    }
    summary = new std::string(line);
    for (int i = 0; i < 20; ++i) lcm.handleTimeout(50);  // the last messages in flight
    std::printf("controller: %s\n", line.c_str());
  }
  static void TearDownTestSuite() {
    delete rec;
    delete summary;
  }
  static Record* rec;
  static std::string* summary;
};
Record* Standing::rec = nullptr;
std::string* Standing::summary = nullptr;

TEST_F(Standing, StandsUpFromLying) {
  ASSERT_FALSE(rec->truth.empty());
  EXPECT_LT(rec->truth.front().z, 0.25) << "starts lying";
  ASSERT_GE(rec->events.size(), 2u);
  EXPECT_EQ(rec->events[0].to, "STAND_UP");
  EXPECT_EQ(rec->events[1].to, "STAND");
  EXPECT_LT(rec->events[1].t, 3.0);
}

TEST_F(Standing, HoldsTheHeightWithinACentimetreUntilThePush) {
  double worst = 0.0, est_sq = 0.0;
  int n = 0;
  std::size_t j = 0;
  for (const Truth& g : rec->truth) {
    if (g.t < kHoldFrom || g.t > push_at) continue;
    worst = std::max(worst, std::abs(g.z - kNominalHeight));
    EXPECT_TRUE(g.all_feet) << g.t;
    // The estimator against the truth at the same time (both on the simulated clock).
    while (j + 1 < rec->state.size() && rec->state[j].t < g.t - 1e-6) ++j;
    if (j < rec->state.size() && std::abs(rec->state[j].t - g.t) < 2.5e-3) {
      const State& s = rec->state[j];
      est_sq += std::pow(s.vx - g.vx, 2) + std::pow(s.vy - g.vy, 2) + std::pow(s.vz - g.vz, 2);
      ++n;
    }
  }
  EXPECT_LT(worst, 0.01);
  ASSERT_GT(n, 100);
  std::printf("standing %.0f-%.0f s: worst height error %.4f m; estimator velocity RMS error %.4f m/s (%d samples)\n",
              kHoldFrom, push_at, worst, std::sqrt(est_sq / n), n);
}

TEST_F(Standing, SurvivesAFiftyNewtonPush) {
  double y0 = 0, y_max = 0, z_err = 0;
  for (const Truth& g : rec->truth) {
    if (g.t < push_at - 0.01) y0 = g.y;
    if (g.t >= push_at && g.t < kill_at) {
      y_max = std::max(y_max, std::abs(g.y - y0));
      z_err = std::max(z_err, std::abs(g.z - kNominalHeight));
    }
  }
  for (const Event& e : rec->events) EXPECT_FALSE(e.t > push_at && e.t < kill_at) << e.reason;
  // Still standing, and back where it was.
  const Truth* settled = nullptr;
  for (const Truth& g : rec->truth)
    if (g.t < kill_at - 0.01) settled = &g;
  ASSERT_NE(settled, nullptr);
  EXPECT_LT(std::abs(settled->y - y0), 0.02);
  EXPECT_LT(z_err, 0.03);
  std::printf("push: largest sideways excursion %.4f m, height error %.4f m\n", y_max, z_err);
}

TEST_F(Standing, GoesToDampingWithinTwelveMillisecondsOfADeadDriver) {
  const Event* damping = nullptr;
  for (const Event& e : rec->events)
    if (e.to == "DAMPING") {
      damping = &e;
      break;
    }
  ASSERT_NE(damping, nullptr) << *summary;
  EXPECT_EQ(damping->reason, "motor lost: no reply");
  EXPECT_EQ(damping->detail, 2) << "LF_KFE";
  EXPECT_GE(damping->t, kill_at);
  EXPECT_LE(damping->t, kill_at + 0.012);  // K = 8 silent periods, and the tick that sees them
  std::printf("driver died at %.3f s, DAMPING at %.3f s (%.1f ms)\n", kill_at, damping->t,
              (damping->t - kill_at) * 1e3);
}

}  // namespace
}  // namespace pronk
