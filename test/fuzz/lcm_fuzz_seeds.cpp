// Writes the LCM fuzz targets' seed corpora: the messages pronkctl and the HIL runner really send
// (stand, walk, move with a gait, e-stop, reset; every sim command action), one file each.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pronk_lcm/command_t.hpp"
#include "pronk_lcm/sim_command_t.hpp"

namespace {

template <class Msg>
void write(const std::string& dir, const std::string& name, const Msg& m) {
  std::vector<char> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  std::ofstream(dir + "/" + name, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: lcm_fuzz_seeds COMMAND_DIR SIM_COMMAND_DIR\n");
    return 2;
  }
  for (int i = 1; i < 3; ++i) std::filesystem::create_directories(argv[i]);
  const std::int64_t t = 1'765'000'000'000'000;
  auto cmd = [&](int mode, bool estop, double vx, double yaw, const char* gait) {
    pronk_lcm::command_t m{};
    m.utime = t;
    m.sender = 7;
    m.sequence = t;
    m.mode = static_cast<std::int8_t>(mode);
    m.estop = estop;
    m.v_x = vx;
    m.yaw_rate = yaw;
    m.gait = gait;
    return m;
  };
  write(argv[1], "stand", cmd(1, false, 0, 0, ""));
  write(argv[1], "walk", cmd(2, false, 0, 0, ""));
  write(argv[1], "reset", cmd(3, false, 0, 0, ""));
  write(argv[1], "estop", cmd(0, true, 0, 0, ""));
  write(argv[1], "move_trot", cmd(0, false, 0.5, 0.3, "trot"));
  write(argv[1], "move_flying_trot", cmd(0, false, 1.6, 0.0, "flying_trot"));
  auto sim = [&](const char* action, const char* joint, int bus, double value) {
    pronk_lcm::sim_command_t m{};
    m.utime = t;
    m.action = action;
    m.joint = joint;
    m.bus = bus;
    m.value = value;
    return m;
  };
  for (const char* a : {"silence", "garbage", "revive", "rest", "power_cycle"}) {
    write(argv[2], a, sim(a, "LF_HFE", 0, 0));
  }
  for (const char* a : {"imu_dropout", "imu_restore"}) write(argv[2], a, sim(a, "", 0, 0));
  write(argv[2], "unplug", sim("unplug", "", 1, 0));
  write(argv[2], "replug", sim("replug", "", 1, 0));
  write(argv[2], "frame_loss", sim("frame_loss", "", 0, 0.05));
  write(argv[2], "extra_delay", sim("extra_delay", "", 0, 0.002));
  pronk_lcm::sim_command_t push = sim("push", "", 0, 0);
  push.force[0] = 100;
  push.duration = 0.2;
  write(argv[2], "push", push);
  return 0;
}
