// Lockstep SYNC (docs/architecture.md, time): in lockstep mode the controller ends each control period's
// commands with this frame on the IMU bus; the emulator then advances one period of physics and
// answers with that period's state. id 0x07F, 6 bytes little-endian: the period counter (u32) and
// the number of frames the controller sent this period before the SYNC, on all buses (u16), so
// the emulator waits for every one of them whatever order the buses deliver in.
// The emulator ends its answer with DONE (id 0x07E, 4 bytes: the period counter of the SYNC it answers),
// after the replies and the IMU sample, so that the controller knows the period's answer is
// complete even when the IMU is silent (a fault under test) and never waits out its timeout.
#pragma once

#include <cstdint>
#include <optional>

#include "firmware_if/can_bus.hpp"

namespace pronk::can::sync {

inline constexpr std::uint32_t kId = 0x07F;

struct Sync {
  std::uint32_t period = 0;
  std::uint16_t frames = 0;
};

inline constexpr std::uint32_t kDoneId = 0x07E;

// The period counter, little-endian in the first four data bytes of SYNC and DONE.
inline void putPeriod(CanFrame& f, std::uint32_t period) {
  for (int i = 0; i < 4; ++i) f.data[i] = static_cast<std::uint8_t>(period >> (8 * i));
}
inline std::uint32_t getPeriod(const CanFrame& f) {
  return std::uint32_t{f.data[0]} | (std::uint32_t{f.data[1]} << 8) | (std::uint32_t{f.data[2]} << 16) |
         (std::uint32_t{f.data[3]} << 24);
}

inline CanFrame encodeDone(std::uint32_t period) {
  CanFrame f;
  f.id = kDoneId;
  f.len = 4;
  putPeriod(f, period);
  return f;
}

inline bool isDone(const CanFrame& f) {
  return f.id == kDoneId && !f.extended && !f.remote && f.len == 4;
}

inline CanFrame encode(const Sync& s) {
  CanFrame f;
  f.id = kId;
  f.len = 6;
  putPeriod(f, s.period);
  f.data[4] = static_cast<std::uint8_t>(s.frames & 0xFF);
  f.data[5] = static_cast<std::uint8_t>(s.frames >> 8);
  return f;
}

inline std::optional<Sync> decode(const CanFrame& f) {
  if (f.id != kId || f.extended || f.remote || f.len != 6) return std::nullopt;
  Sync s;
  s.period = getPeriod(f);
  s.frames = static_cast<std::uint16_t>(f.data[4] | (f.data[5] << 8));
  return s;
}

}  // namespace pronk::can::sync
