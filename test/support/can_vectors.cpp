// can_vectors ROBOT N: prints N random frames of each kind a robot's bus carries, encoded by
// Pronk's codecs, one JSON object per line with the values that went in, for checks by
// independent decoders (test/tools/test_dbc_cantools.py).
#include <cstdio>
#include <cstdlib>
#include <random>

#include "core/model/robot_config.hpp"
#include "firmware_if/imu_protocol.hpp"
#include "firmware_if/mit_protocol.hpp"
#include "firmware_if/sync_protocol.hpp"

using namespace pronk::can;

namespace {
void print(const char* kind, const CanFrame& f, const char* values) {
  std::printf("{\"kind\": \"%s\", \"id\": %u, \"data\": \"", kind, f.id);
  for (int i = 0; i < f.len; ++i) std::printf("%02x", f.data[i]);
  std::printf("\", %s}\n", values);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  const auto robot = pronk::model::loadRobot(argv[1]);
  const int n = std::atoi(argv[2]);
  std::mt19937 rng(5);
  auto draw = [&](mit::Range r) { return std::uniform_real_distribution<double>(r.min, r.max)(rng); };
  char v[512];
  for (int k = 0; k < n; ++k) {
    const auto& m = robot.config.motors[static_cast<std::size_t>(k) % robot.config.motors.size()];
    const mit::ActuatorRanges& a = *mit::findActuator(m.model);
    const mit::Command c{draw(a.p), draw(a.v), draw(a.kp), draw(a.kd), draw(a.t)};
    CanFrame f;
    mit::encodeCommand(c, a, static_cast<std::uint32_t>(m.id), f);
    std::snprintf(v, sizeof v, "\"p_des\": %.17g, \"v_des\": %.17g, \"kp\": %.17g, \"kd\": %.17g, \"t_ff\": %.17g",
                  c.p_des, c.v_des, c.kp, c.kd, c.t_ff);
    print("command", f, v);
    mit::Reply r;
    r.motor_id = static_cast<std::uint8_t>(m.id);
    r.p = draw(a.p);
    r.v = draw(a.v);
    r.t = draw(a.t);
    mit::encodeReply(r, a, 0, f);
    std::snprintf(v, sizeof v, "\"motor_id\": %d, \"p\": %.17g, \"v\": %.17g, \"t\": %.17g", m.id, r.p, r.v, r.t);
    print("reply", f, v);
    imu::Sample s;
    std::normal_distribution<double> g(0.0, 1.0);
    s.q_WB = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
    s.omega_B = Eigen::Vector3d(g(rng), g(rng), g(rng)) * 5.0;
    s.f_B = Eigen::Vector3d(g(rng), g(rng), g(rng)) * 10.0;
    s.sequence = static_cast<std::uint8_t>(k);
    const auto frames = imu::encode(s);
    std::snprintf(v, sizeof v,
                  "\"q\": [%.17g, %.17g, %.17g, %.17g], \"rate\": [%.17g, %.17g, %.17g], \"accel\": [%.17g, %.17g, "
                  "%.17g], \"sequence\": %d",
                  s.q_WB.x(), s.q_WB.y(), s.q_WB.z(), s.q_WB.w(), s.omega_B.x(), s.omega_B.y(), s.omega_B.z(),
                  s.f_B.x(), s.f_B.y(), s.f_B.z(), k % 256);
    for (const CanFrame& fr : frames) print("imu", fr, v);
    // Lockstep: SYNC and DONE of a period (the counter runs through the 32 bits).
    const auto period = static_cast<std::uint32_t>(rng());
    const auto sent = static_cast<std::uint16_t>(rng() & 0xffff);
    std::snprintf(v, sizeof v, "\"period\": %u, \"frames\": %u", period, static_cast<unsigned>(sent));
    print("sync", sync::encode({period, sent}), v);
    print("done", sync::encodeDone(period), v);
  }
  return 0;
}
