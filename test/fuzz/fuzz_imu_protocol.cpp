// libFuzzer: a stream of arbitrary frames into the IMU assembler. Whatever comes out is a unit
// quaternion with finite rate and specific force inside the protocol's ranges.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware_if/imu_protocol.hpp"

using namespace pronk::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  imu::Assembler a;
  for (std::size_t off = 0; off + 2 <= size; off += 10) {
    CanFrame f;
    f.id = imu::kDefaultBaseId + (data[off] % 4);
    f.len = static_cast<std::uint8_t>(data[off + 1] % 9);
    std::memcpy(f.data.data(), data + off + 2, std::min<std::size_t>(8, size - off - 2));
    a.add(f);
    if (const auto s = a.take()) {
      if (std::abs(s->q_WB.norm() - 1.0) > 1e-9) __builtin_trap();
      if (!s->omega_B.allFinite() || !s->f_B.allFinite()) __builtin_trap();
      if (s->omega_B.cwiseAbs().maxCoeff() > 32.768 || s->f_B.cwiseAbs().maxCoeff() > 65.535) __builtin_trap();
    }
  }
  return 0;
}
