// bench_loop: the controller's periodic path (replies and IMU in, estimation, safety, the WBC,
// commands out) on recorded inputs. The robot is first brought up and stood up for real, with
// the emulator in a thread on the userspace bus, every frame it sends recorded; then the buses
// switch to replaying the standing part of that recording, in a loop, and each tick is timed.
// Goal: median ≤ 60 µs, p99 ≤ 120 µs.
//   test/support/in-netns build/release/test/bench_loop
#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>

#include "core/runtime/controller.hpp"
#include "core/runtime/robot_io.hpp"
#include "firmware_if/bus_factory.hpp"
#include "sim/emulator.hpp"
#include "test/bench/latency.hpp"
#include "test/support/random_robot.hpp"

namespace {

using namespace pronk;

// A bus that passes through to a live one, recording what it receives period by period (the
// benchmark marks each period's end), and later replays those periods in a loop.
class TapeBus final : public can::CanBus {
 public:
  explicit TapeBus(std::unique_ptr<can::CanBus> live) : live_(std::move(live)), name_(live_->name()) {}
  const std::string& name() const override { return name_; }
  bool send(const can::CanFrame& f) override { return replay_ ? true : live_->send(f); }
  bool receive(can::CanFrame& f, std::int64_t deadline_ns) override {
    if (replay_) {
      const auto& p = tape_[period_];
      if (pos_ >= p.size()) return false;
      f = p[pos_++];
      return true;
    }
    if (!live_->receive(f, deadline_ns)) return false;
    if (recording_) tape_.back().push_back(f);
    return true;
  }
  void setFilters(std::span<const can::CanFilter> filters) override { live_->setFilters(filters); }
  int fd() const override { return replay_ ? -1 : live_->fd(); }

  void record() {
    recording_ = true;
    tape_.assign(1, {});
  }
  void replay() {
    recording_ = false;
    replay_ = true;
    tape_.pop_back();  // the period in progress
    period_ = 0;
    pos_ = 0;
  }
  std::size_t periods() const { return tape_.size(); }
  // The end of a period: the frames received next belong to the next one.
  void mark() {
    if (replay_) {
      period_ = (period_ + 1) % tape_.size();
      pos_ = 0;
    } else if (recording_) {
      tape_.emplace_back();
    }
  }

 private:
  std::unique_ptr<can::CanBus> live_;
  std::string name_;
  std::vector<std::vector<can::CanFrame>> tape_;
  bool recording_ = false, replay_ = false;
  std::size_t period_ = 0, pos_ = 0;
};

void BM_ControllerTick(benchmark::State& state) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  const std::string bus = "udp:239.74.163.2:23950";
  sim::EmulatorOptions eo;
  eo.bus = bus;
  eo.lcm_url = "";
  std::atomic<bool> stop{false};
  sim::Emulator emulator(robot, sim::loadWorldConfig(test::sourceDir() + "/config/worlds/flat_lying.yaml"), eo);
  std::thread emu([&] { emulator.run(stop); });

  std::vector<TapeBus*> tapes;
  runtime::RobotIo io(
      robot,
      [&](int b) {
        auto t = std::make_unique<TapeBus>(can::openBus(can::busSpec(bus, b)));
        tapes.push_back(t.get());
        return t;
      },
      true);
  runtime::ControllerOptions opt;
  opt.stand_up_time = 1.0;
  runtime::Controller c(robot, io, opt);
  std::string why;
  if (!c.bringUp(10.0, why)) {
    state.SkipWithError(("bring-up: " + why).c_str());
    stop = true;
    emu.join();
    return;
  }
  runtime::OperatorCommand stand;
  stand.mode = runtime::CommandMode::kStand;
  c.command(stand, 0.0);
  int k = 1;
  auto tick = [&] {
    c.tick(++k * 0.001, can::monotonicNs() + 2000000000);
    for (TapeBus* t : tapes) t->mark();
  };
  while (k < 1500) tick();  // stand up, settle
  for (TapeBus* t : tapes) t->record();
  while (k < 3500) tick();  // two seconds of standing, recorded
  for (TapeBus* t : tapes) t->replay();
  stop = true;
  emu.join();

  pronk::bench::timePerCall(state, tick);
  state.counters["mode_is_stand"] = c.record().mode == runtime::Mode::kStand ? 1 : 0;
  state.counters["recorded_periods"] = static_cast<double>(tapes.front()->periods());
}
BENCHMARK(BM_ControllerTick)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
