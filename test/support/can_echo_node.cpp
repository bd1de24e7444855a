// can_echo_node: a stub MIT-mode driver for transport tests and benchmarks. It answers every
// command frame (ids 1..127) on a bus with a 6-byte reply carrying the commanded position,
// velocity and torque, and every special frame with a reply of its state. It stops by itself
// after --seconds (default 60), on SIGTERM, or after --count frames.
//
//   can_echo_node BUS [--model mini-cheetah] [--seconds 60] [--count 0]
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "firmware_if/bus_factory.hpp"
#include "firmware_if/mit_protocol.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace pronk::can;
  if (argc < 2) {
    std::fprintf(stderr, "usage: can_echo_node BUS [--model M] [--seconds S] [--count N]\n");
    return 2;
  }
  std::string model = "mini-cheetah";
  double seconds = 60.0;
  long count = 0;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--model") == 0) model = argv[i + 1];
    if (std::strcmp(argv[i], "--seconds") == 0) seconds = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--count") == 0) count = std::atol(argv[i + 1]);
  }
  const mit::ActuatorRanges* ranges = mit::findActuator(model);
  if (ranges == nullptr) {
    std::fprintf(stderr, "can_echo_node: unknown actuator model '%s'\n", model.c_str());
    return 2;
  }
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  try {
    auto bus = openBus(argv[1]);
    std::printf("ready %s\n", bus->name().c_str());
    std::fflush(stdout);
    const std::int64_t end = monotonicNs() + static_cast<std::int64_t>(seconds * 1e9);
    long handled = 0;
    CanFrame f, reply;
    while (!g_stop && monotonicNs() < end && (count == 0 || handled < count)) {
      if (!bus->receive(f, std::min(end, monotonicNs() + 100000000))) continue;
      if (f.extended || f.id == 0 || f.id > 127) continue;
      mit::Reply r;
      r.motor_id = static_cast<std::uint8_t>(f.id);
      if (const auto c = mit::decodeCommand(f, *ranges)) {
        r.p = c->p_des;
        r.v = c->v_des;
        r.t = c->t_ff;
      } else if (!mit::decodeSpecial(f)) {
        continue;
      }
      if (mit::encodeReply(r, *ranges, 0, reply) == mit::EncodeStatus::kOk) bus->send(reply);
      ++handled;
    }
    std::fprintf(stderr, "can_echo_node: %ld frames answered, rx %llu, malformed %llu\n", handled,
                 static_cast<unsigned long long>(bus->stats().rx),
                 static_cast<unsigned long long>(bus->stats().malformed));
  } catch (const BusError& e) {
    std::fprintf(stderr, "can_echo_node: %s\n", e.what());
    return 1;
  }
  return 0;
}
