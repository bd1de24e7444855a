// libFuzzer: any 0-8 byte frame through every MIT-mode decoder of every actuator model. A
// decoded command or reply must re-encode to the very same bytes (decoding lands on the grid).
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware_if/mit_protocol.hpp"

using namespace pronk::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  CanFrame f;
  f.id = data[0] & 0x7F;
  f.len = static_cast<std::uint8_t>(std::min<std::size_t>(size - 1, 8));
  std::memcpy(f.data.data(), data + 1, f.len);
  for (const mit::ActuatorRanges& r : mit::actuatorTable()) {
    if (const auto c = mit::decodeCommand(f, r)) {
      CanFrame g;
      if (mit::encodeCommand(*c, r, f.id, g) != mit::EncodeStatus::kOk) __builtin_trap();
      if (g.len != 8 || std::memcmp(g.data.data(), f.data.data(), 8) != 0) __builtin_trap();
    }
    if (const auto rep = mit::decodeReply(f, r)) {
      CanFrame g;
      if (mit::encodeReply(*rep, r, 0, g) != mit::EncodeStatus::kOk) __builtin_trap();
      if (std::memcmp(g.data.data(), f.data.data(), f.len) != 0) __builtin_trap();
    }
  }
  if (const auto s = mit::decodeSpecial(f)) {
    const CanFrame g = mit::specialFrame(*s, f.id);
    if (std::memcmp(g.data.data(), f.data.data(), 8) != 0) __builtin_trap();
  }
  return 0;
}
