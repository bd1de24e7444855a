// bench_can: the MIT-mode and IMU codecs per frame (goal: encode + decode ≤ 20 ns), the
// userspace bus's datagram codec, and the round trip of a command to a driver node in another
// process that replies, on the bus named by PRONK_BENCH_BUS:
//   test/support/in-netns env PRONK_BENCH_BUS=udp build/release/test/bench_can
//   tools/in-vm test/support/run-on-vcan env PRONK_BENCH_BUS=vcan0 build/release/test/bench_can
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>

#include "firmware_if/bus_factory.hpp"
#include "firmware_if/imu_protocol.hpp"
#include "firmware_if/mit_protocol.hpp"
#include "firmware_if/udp_frame_codec.hpp"
#include "test/bench/latency.hpp"
#include "test/support/child_process.hpp"

namespace {

using namespace pronk::can;

void BM_MitCommandEncodeDecode(benchmark::State& state) {
  const mit::ActuatorRanges& r = *mit::findActuator("mini-cheetah");
  mit::Command c{0.3, -1.2, 30.0, 0.8, 2.5};
  CanFrame f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c);
    mit::encodeCommand(c, r, 1, f);
    benchmark::DoNotOptimize(f);
    auto d = mit::decodeCommand(f, r);
    benchmark::DoNotOptimize(d);
    c.p_des += 1e-9;
  }
}
BENCHMARK(BM_MitCommandEncodeDecode);

void BM_MitReplyEncodeDecode(benchmark::State& state) {
  const mit::ActuatorRanges& r = *mit::findActuator("mini-cheetah");
  mit::Reply rep;
  rep.motor_id = 2;
  rep.p = 0.7;
  rep.v = 3.0;
  rep.t = -1.0;
  CanFrame f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rep);
    mit::encodeReply(rep, r, 0, f);
    benchmark::DoNotOptimize(f);
    auto d = mit::decodeReply(f, r);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_MitReplyEncodeDecode);

void BM_ImuEncodeAssemble(benchmark::State& state) {
  imu::Sample s;
  s.q_WB = Eigen::Quaterniond(0.9, 0.1, -0.2, 0.3).normalized();
  s.omega_B = {0.1, 0.2, -0.3};
  s.f_B = {0.0, 0.5, 9.81};
  imu::Assembler a;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s);
    for (const CanFrame& f : imu::encode(s)) a.add(f);
    auto out = a.take();
    benchmark::DoNotOptimize(out);
    ++s.sequence;
  }
  // A sample is three frames: the time per frame, against the goal.
  state.counters["per_frame"] = benchmark::Counter(
      3.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
}
BENCHMARK(BM_ImuEncodeAssemble);

void BM_UdpDatagramEncodeDecode(benchmark::State& state) {
  CanFrame f;
  f.id = 3;
  f.len = 8;
  std::array<std::uint8_t, udp::kMaxDatagram> buf{};
  CanFrame g;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f);
    const std::size_t n = udp::encodeFrame(f, 1.0, buf);
    benchmark::DoNotOptimize(udp::decodeFrame(std::span(buf.data(), n), g));
  }
}
BENCHMARK(BM_UdpDatagramEncodeDecode);

// One command out, its reply back, through a can_echo_node process.
void BM_CommandRoundTrip(benchmark::State& state) {
  const char* spec = std::getenv("PRONK_BENCH_BUS");
  if (spec == nullptr) {
    state.SkipWithError("set PRONK_BENCH_BUS (udp, vcan0) to measure the round trip");
    return;
  }
  const std::string bus_spec = busSpec(spec, 4);  // vcan4, or the base port + 4
  pronk::test::ChildProcess node({pronk::test::helperPath("can_echo_node"), bus_spec, "--seconds", "300"});
  if (node.readLine().rfind("ready", 0) != 0) {
    state.SkipWithError("can_echo_node did not start");
    return;
  }
  auto bus = openBus(bus_spec);
  const mit::ActuatorRanges& r = *mit::findActuator("mini-cheetah");
  CanFrame cmd, reply;
  mit::encodeCommand({0.1, 0.0, 10.0, 0.5, 0.0}, r, 1, cmd);
  std::int64_t lost = 0;
  pronk::bench::timePerCall(state, [&] {
    bus->send(cmd);
    if (!bus->receive(reply, monotonicNs() + 1000000000)) ++lost;
  });
  state.counters["lost"] = static_cast<double>(lost);
}
BENCHMARK(BM_CommandRoundTrip)->UseRealTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
