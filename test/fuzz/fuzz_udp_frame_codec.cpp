// libFuzzer: arbitrary datagrams into the userspace bus's decoder. Whatever it accepts is a valid
// classic frame that survives a re-encode and decode unchanged.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware_if/udp_frame_codec.hpp"

using namespace pronk::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  CanFrame f;
  if (!udp::decodeFrame(std::span(data, size), f)) return 0;
  if (!isValid(f)) __builtin_trap();
  std::array<std::uint8_t, udp::kMaxDatagram> buf{};
  CanFrame g;
  if (!udp::decodeFrame(std::span(buf.data(), udp::encodeFrame(f, 0.0, buf)), g)) __builtin_trap();
  if (g.id != f.id || g.len != f.len || g.extended != f.extended || g.remote != f.remote || g.error != f.error) {
    __builtin_trap();
  }
  if (!f.remote && std::memcmp(g.data.data(), f.data.data(), f.len) != 0) __builtin_trap();
  return 0;
}
