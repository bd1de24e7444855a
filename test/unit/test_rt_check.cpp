// The real-time check's probe (on fake /sys and /proc trees, and on this machine against
// uname) and its verdict, finding by finding. The timing run itself is the CLI test's
// (test/tools/test_rt_check.py): it makes its process SCHED_FIFO.
#include <gtest/gtest.h>
#include <sys/utsname.h>

#include <filesystem>
#include <fstream>

#include "core/runtime/rt_check.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::runtime {
namespace {

namespace fs = std::filesystem;

class FakeRoot {
 public:
  FakeRoot() : dir_(fs::temp_directory_path() / ("pronk_rt_" + std::to_string(::getpid()))) {
    fs::remove_all(dir_);
  }
  ~FakeRoot() { fs::remove_all(dir_); }
  void put(const std::string& path, const std::string& text) const {
    fs::create_directories((dir_ / path).parent_path());
    std::ofstream(dir_ / path) << text << "\n";
  }
  std::string path() const { return dir_.string(); }

 private:
  fs::path dir_;
};

TEST(RtCheck, ProbeReadsTheKernelsFiles) {
  FakeRoot rt;
  rt.put("proc/sys/kernel/osrelease", "6.1.0-27-rt-amd64");
  rt.put("proc/sys/kernel/version", "#1 SMP PREEMPT_RT Debian 6.1.115-1");
  rt.put("sys/kernel/realtime", "1");
  rt.put("sys/devices/system/cpu/cpu0/cpufreq/scaling_governor", "performance");
  rt.put("sys/devices/system/cpu/cpu1/cpufreq/scaling_governor", "powersave");
  rt.put("sys/devices/system/cpu/cpu2/online", "1");
  rt.put("sys/devices/system/cpu/isolated", "2");
  rt.put("proc/sys/kernel/sched_rt_runtime_us", "-1");
  const RtSystem s = probeSystem(rt.path());
  EXPECT_EQ(s.kernel, "6.1.0-27-rt-amd64 #1 SMP PREEMPT_RT Debian 6.1.115-1");
  EXPECT_TRUE(s.preempt_rt);
  EXPECT_EQ(s.cpus, 3);
  EXPECT_EQ(s.governors, (std::vector<std::string>{"performance", "powersave"}));
  EXPECT_EQ(s.isolated, "2");
  EXPECT_EQ(s.rt_runtime_us, -1);

  FakeRoot plain;
  plain.put("proc/sys/kernel/osrelease", "6.1.0-27-amd64");
  plain.put("proc/sys/kernel/version", "#1 SMP PREEMPT_DYNAMIC Debian 6.1.115-1");
  plain.put("sys/devices/system/cpu/cpu0/online", "1");
  plain.put("sys/devices/system/cpu/isolated", "");
  plain.put("proc/sys/kernel/sched_rt_runtime_us", "950000");
  const RtSystem p = probeSystem(plain.path());
  EXPECT_FALSE(p.preempt_rt);  // PREEMPT_DYNAMIC is not PREEMPT_RT
  EXPECT_TRUE(p.governors.empty());
  EXPECT_EQ(p.isolated, "");
  EXPECT_EQ(p.rt_runtime_us, 950000);
  // The file alone says so too (a version string need not name the preemption model).
  plain.put("sys/kernel/realtime", "1");
  EXPECT_TRUE(probeSystem(plain.path()).preempt_rt);
}

TEST(RtCheck, ProbeOfThisMachineAgreesWithUname) {
  utsname u{};
  ASSERT_EQ(uname(&u), 0);
  const RtSystem s = probeSystem();
  EXPECT_EQ(s.kernel, std::string(u.release) + " " + u.version);
  std::ifstream f("/sys/kernel/realtime");
  int realtime = 0;
  f >> realtime;
  EXPECT_EQ(s.preempt_rt, realtime == 1 || std::string(u.version).find("PREEMPT_RT") != std::string::npos);
  EXPECT_EQ(s.cpus, static_cast<int>(sysconf(_SC_NPROCESSORS_CONF)));
  EXPECT_EQ(s.root, geteuid() == 0);
}

// A machine fit for a robot, then one defect at a time.
RtSystem goodSystem() {
  RtSystem s;
  s.kernel = "6.1.0-27-rt-amd64 #1 SMP PREEMPT_RT";
  s.preempt_rt = true;
  s.governors = {"performance", "performance"};
  s.isolated = "1";
  s.cpus = 2;
  return s;
}
RtTiming goodTiming() {
  RtTiming t;
  t.period_us = 1000;
  t.periods = 10000;
  const double jitter[4] = {5, 12, 20, 35}, compute[4] = {45, 80, 95, 120};
  std::copy(jitter, jitter + 4, t.jitter_us);
  std::copy(compute, compute + 4, t.compute_us);
  t.grants.fifo = t.grants.memory_locked = t.grants.cpu_pinned = true;
  t.stand_fraction = 1.0;
  return t;
}

int count(const RtVerdict& v, RtFinding::Level level) {
  return static_cast<int>(std::count_if(v.findings.begin(), v.findings.end(),
                                        [&](const RtFinding& f) { return f.level == level; }));
}

// The one failed finding's text holds `what` and its fix `fix`.
void expectOneFailure(const RtVerdict& v, const std::string& what, const std::string& fix) {
  EXPECT_FALSE(v.ready);
  ASSERT_EQ(count(v, RtFinding::Level::kFail), 1);
  for (const RtFinding& f : v.findings) {
    if (f.level != RtFinding::Level::kFail) continue;
    EXPECT_NE(f.what.find(what), std::string::npos) << f.what;
    EXPECT_NE(f.fix.find(fix), std::string::npos) << f.fix;
  }
}

TEST(RtCheck, AFitMachineIsReady) {
  const RtVerdict v = judge(goodSystem(), goodTiming(), 1);
  EXPECT_TRUE(v.ready);
  EXPECT_EQ(count(v, RtFinding::Level::kFail), 0);
  EXPECT_EQ(count(v, RtFinding::Level::kWarn), 0);
  EXPECT_NE(formatReport(goodSystem(), goodTiming(), v).find("verdict: ready"), std::string::npos);
}

TEST(RtCheck, EachDefectFailsWithWhatToChange) {
  RtSystem s = goodSystem();
  s.preempt_rt = false;
  expectOneFailure(judge(s, goodTiming(), 1), "not PREEMPT_RT", "linux-image-rt");

  RtTiming t = goodTiming();
  t.grants.fifo = false;
  t.grants.fifo_error = "Operation not permitted";
  expectOneFailure(judge(goodSystem(), t, 1), "SCHED_FIFO refused (Operation not permitted", "cap_sys_nice");

  t = goodTiming();
  t.grants.memory_locked = false;
  t.grants.mlock_error = "Cannot allocate memory";
  expectOneFailure(judge(goodSystem(), t, 1), "mlockall refused", "memlock unlimited");

  t = goodTiming();
  t.grants.cpu_pinned = false;
  t.grants.cpu_error = "Invalid argument";
  expectOneFailure(judge(goodSystem(), t, 7), "CPU 7 refused", "0..1");

  // The budget is half the period: 400 + 95 fits 500 µs, 420 + 95 does not (the jitter's fault).
  t = goodTiming();
  t.jitter_us[2] = 400;
  EXPECT_TRUE(judge(goodSystem(), t, 1).ready);
  t.jitter_us[2] = 420;
  expectOneFailure(judge(goodSystem(), t, 1), "against the 500 µs", "PREEMPT_RT kernel");
  t = goodTiming();
  t.compute_us[2] = 490;  // the tick's fault
  expectOneFailure(judge(goodSystem(), t, 1), "compute 490", "lower --rate");
  t = goodTiming();
  t.period_us = 2500;  // 400 Hz: the same times fit
  t.compute_us[2] = 490;
  EXPECT_TRUE(judge(goodSystem(), t, 1).ready);

  t = goodTiming();
  t.deadline_misses = 3;
  expectOneFailure(judge(goodSystem(), t, 1), "3 of 10000 periods", "watchdog");
}

TEST(RtCheck, GovernorsAndIsolationOnlyWarn) {
  RtSystem s = goodSystem();
  s.governors = {"performance", "schedutil"};
  RtVerdict v = judge(s, goodTiming(), 1);
  EXPECT_TRUE(v.ready);
  EXPECT_EQ(count(v, RtFinding::Level::kWarn), 1);
  s = goodSystem();
  s.governors.clear();  // a virtual machine
  EXPECT_EQ(count(judge(s, goodTiming(), 1), RtFinding::Level::kWarn), 1);
  s = goodSystem();
  s.isolated = "";
  v = judge(s, goodTiming(), -1);
  EXPECT_TRUE(v.ready);
  ASSERT_EQ(count(v, RtFinding::Level::kWarn), 1);
  const auto w = std::find_if(v.findings.begin(), v.findings.end(),
                              [](const RtFinding& f) { return f.level == RtFinding::Level::kWarn; });
  EXPECT_NE(w->fix.find("isolcpus=1"), std::string::npos) << w->fix;
  EXPECT_NE(w->fix.find("--cpu 1"), std::string::npos) << w->fix;
  // Isolated CPUs but the loop elsewhere: name them.
  s = goodSystem();
  s.isolated = "1";
  v = judge(s, goodTiming(), 0);
  EXPECT_EQ(count(v, RtFinding::Level::kWarn), 1);
}

// The held-still robot: every driver answers at the nominal stance with the torque its command
// asks there, clamped to the joint's effort.
TEST(RtCheck, HeldStillHardwareAnswersWithTheCommandedTorque) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  HeldStillHardware hw(robot);
  EXPECT_TRUE(hw.read(0));
  EXPECT_TRUE(hw.readings().imu_fresh);
  EXPECT_EQ(hw.readings().q, robot.config.nominal_joints);
  std::vector<JointCommand> c(static_cast<std::size_t>(robot.model.nj));
  c[0] = {.q_des = robot.config.nominal_joints[0] + 0.1, .qd_des = 0.0, .tau_ff = 2.0, .kp = 50.0, .kd = 1.0};
  c[1] = {.q_des = 0.0, .qd_des = 0.0, .tau_ff = 1e4, .kp = 0.0, .kd = 0.0};
  hw.write(c);
  EXPECT_DOUBLE_EQ(hw.readings().tau[0], 50.0 * 0.1 + 2.0);
  EXPECT_DOUBLE_EQ(hw.readings().tau[1], robot.config.joint_limits[1].effort);
  EXPECT_DOUBLE_EQ(hw.readings().tau[2], 0.0);
}

}  // namespace
}  // namespace pronk::runtime
