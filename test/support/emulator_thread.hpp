// The emulator in a thread of the test's process, stopped and joined when the object goes (or
// at halt(), after which its world can be read).
#pragma once

#include <atomic>
#include <cstdlib>
#include <string>
#include <thread>

#include "sim/emulator.hpp"

namespace pronk::test {

// The first bus of a test: PRONK_TEST_BUS (`udp:GROUP:PORT` inside test/support/in-netns, or
// `vcan0` where vcan exists), on the userspace bus a port range of its own per offset.
inline std::string testBus(int offset) {
  const char* s = std::getenv("PRONK_TEST_BUS");
  const std::string base = s != nullptr ? s : "udp:239.74.163.2:23400";
  if (base.rfind("udp", 0) == 0) {
    return "udp:239.74.163.2:" + std::to_string(std::stoi(base.substr(base.rfind(':') + 1)) + 10 * offset);
  }
  return base;
}

class EmulatorThread {
 public:
  EmulatorThread(const model::Robot& robot, const sim::WorldConfig& world, const sim::EmulatorOptions& o)
      : emulator(robot, world, o), thread([this] { emulator.run(stop); }) {}
  ~EmulatorThread() { halt(); }
  EmulatorThread(const EmulatorThread&) = delete;
  EmulatorThread& operator=(const EmulatorThread&) = delete;
  void halt() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
  std::atomic<bool> stop{false};
  sim::Emulator emulator;
  std::thread thread;
};

}  // namespace pronk::test
