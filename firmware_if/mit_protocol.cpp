#include "firmware_if/mit_protocol.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace pronk::can::mit {
namespace {

// Where each number comes from:
// - mini-cheetah: Katz's motor-controller firmware for the Mini Cheetah actuator (bgkatz
//   motorcontrol, its CAN command limits): p ±12.5 rad, v ±65 rad/s, kp 0..500, kd 0..5, t ±18 N·m,
//   all at the 6:1 planetary's output (gearbox 6).
// - mini-cheetah-knee: the same driver behind the knee's belt. Cheetah-Software (rt_spi.cpp)
//   converts the knee with knee_side_sign = 0.6429: q_driver = q / 0.6429, τ_driver = τ · 0.6429,
//   and passes kp and kd through unchanged, so the joint there sees 1/0.6429² ≈ 2.42 times the
//   commanded kp and kd. Here the table is the driver's behind r = 1/0.6429 (≈ 14:9), kp and kd
//   included, so a joint-side gain is the joint's stiffness.
// - ak80-9, ak70-10: CubeMars' AK-series manual, MIT-mode limits of each motor; gearboxes 9:1 and
//   10:1 (their names).
// - pronk-d40: the a30's drive (40 N·m peak, 12 rad/s), with headroom: ours, no firmware to follow;
//   a 10:1 planetary like the AK70-10's.
constexpr ActuatorRanges kMiniCheetah{"mini-cheetah", {-12.5, 12.5}, {-65.0, 65.0}, {0.0, 500.0},
                                      {0.0, 5.0},     {-18.0, 18.0}, "mini-cheetah", 1.0, 6.0};
constexpr double kKneeBelt = 1.0 / 0.6429;

constexpr std::array<ActuatorRanges, 5> kTable{{
    kMiniCheetah,
    behindTransmission(kMiniCheetah, "mini-cheetah-knee", kKneeBelt),
    {"ak80-9", {-12.5, 12.5}, {-50.0, 50.0}, {0.0, 500.0}, {0.0, 5.0}, {-18.0, 18.0}, "ak80-9", 1.0, 9.0},
    {"ak70-10", {-12.5, 12.5}, {-50.0, 50.0}, {0.0, 500.0}, {0.0, 5.0}, {-25.0, 25.0}, "ak70-10", 1.0, 10.0},
    {"pronk-d40", {-12.5, 12.5}, {-25.0, 25.0}, {0.0, 500.0}, {0.0, 10.0}, {-60.0, 60.0}, "pronk-d40", 1.0, 10.0},
}};

bool finite(const Command& c) {
  return std::isfinite(c.p_des) && std::isfinite(c.v_des) && std::isfinite(c.kp) && std::isfinite(c.kd) &&
         std::isfinite(c.t_ff);
}

bool inside(double x, Range r) {
  return x >= r.min && x <= r.max;
}

}  // namespace

std::span<const ActuatorRanges> actuatorTable() {
  return kTable;
}

const ActuatorRanges* findActuator(std::string_view model) {
  for (const ActuatorRanges& a : kTable) {
    if (a.model == model) return &a;
  }
  return nullptr;
}

std::uint32_t toUint(double x, Range r, int bits) {
  const double top = static_cast<double>((1u << bits) - 1);
  const double clamped = std::clamp(x, r.min, r.max);
  // Non-negative, so adding ½ and truncating rounds half away from zero, as lround does.
  return static_cast<std::uint32_t>((clamped - r.min) * top / (r.max - r.min) + 0.5);
}

double fromUint(std::uint32_t x, Range r, int bits) {
  const double top = static_cast<double>((1u << bits) - 1);
  return static_cast<double>(x) * (r.max - r.min) / top + r.min;
}

EncodeStatus encodeCommand(const Command& c, const ActuatorRanges& r, std::uint32_t motor_id, CanFrame& frame) {
  if (!finite(c)) return EncodeStatus::kRefusedNonFinite;
  const bool clamped = !(inside(c.p_des, r.p) && inside(c.v_des, r.v) && inside(c.kp, r.kp) && inside(c.kd, r.kd) &&
                         inside(c.t_ff, r.t));
  const std::uint32_t p = toUint(c.p_des, r.p, 16);
  const std::uint32_t v = toUint(c.v_des, r.v, 12);
  const std::uint32_t kp = toUint(c.kp, r.kp, 12);
  const std::uint32_t kd = toUint(c.kd, r.kd, 12);
  std::uint32_t t = toUint(c.t_ff, r.t, 12);
  // All fields at full scale would spell a special frame (FF×7 FC..FE): back t off to FFB.
  if (p == 0xFFFF && v == 0xFFF && kp == 0xFFF && kd == 0xFFF && t >= 0xFFC && t <= 0xFFE) t = 0xFFB;
  frame = CanFrame{};
  frame.id = motor_id;
  frame.len = 8;
  auto& d = frame.data;
  d[0] = static_cast<std::uint8_t>(p >> 8);
  d[1] = static_cast<std::uint8_t>(p & 0xFF);
  d[2] = static_cast<std::uint8_t>(v >> 4);
  d[3] = static_cast<std::uint8_t>(((v & 0xF) << 4) | (kp >> 8));
  d[4] = static_cast<std::uint8_t>(kp & 0xFF);
  d[5] = static_cast<std::uint8_t>(kd >> 4);
  d[6] = static_cast<std::uint8_t>(((kd & 0xF) << 4) | (t >> 8));
  d[7] = static_cast<std::uint8_t>(t & 0xFF);
  return clamped ? EncodeStatus::kClamped : EncodeStatus::kOk;
}

std::optional<Command> decodeCommand(const CanFrame& frame, const ActuatorRanges& r) {
  if (frame.len != 8 || frame.remote || frame.error || decodeSpecial(frame)) return std::nullopt;
  const auto& d = frame.data;
  const std::uint32_t p = (std::uint32_t{d[0]} << 8) | d[1];
  const std::uint32_t v = (std::uint32_t{d[2]} << 4) | (d[3] >> 4);
  const std::uint32_t kp = ((std::uint32_t{d[3]} & 0xF) << 8) | d[4];
  const std::uint32_t kd = (std::uint32_t{d[5]} << 4) | (d[6] >> 4);
  const std::uint32_t t = ((std::uint32_t{d[6]} & 0xF) << 8) | d[7];
  return Command{fromUint(p, r.p, 16), fromUint(v, r.v, 12), fromUint(kp, r.kp, 12), fromUint(kd, r.kd, 12),
                 fromUint(t, r.t, 12)};
}

CanFrame specialFrame(Special s, std::uint32_t motor_id) {
  CanFrame f;
  f.id = motor_id;
  f.len = 8;
  f.data.fill(0xFF);
  f.data[7] = static_cast<std::uint8_t>(s);
  return f;
}

std::optional<Special> decodeSpecial(const CanFrame& frame) {
  if (frame.len != 8) return std::nullopt;
  for (int i = 0; i < 7; ++i) {
    if (frame.data[i] != 0xFF) return std::nullopt;
  }
  const std::uint8_t last = frame.data[7];
  if (last < 0xFC || last > 0xFE) return std::nullopt;
  return static_cast<Special>(last);
}

EncodeStatus encodeReply(const Reply& reply, const ActuatorRanges& r, std::uint32_t master_id, CanFrame& frame) {
  const int len = reply.length;
  if (!std::isfinite(reply.p) || !std::isfinite(reply.v) || !std::isfinite(reply.t) || len < 6 || len > 8) {
    return EncodeStatus::kRefusedNonFinite;
  }
  const bool clamped = !(inside(reply.p, r.p) && inside(reply.v, r.v) && inside(reply.t, r.t));
  const std::uint32_t p = toUint(reply.p, r.p, 16);
  const std::uint32_t v = toUint(reply.v, r.v, 12);
  const std::uint32_t t = toUint(reply.t, r.t, 12);
  frame = CanFrame{};
  frame.id = master_id;
  frame.len = static_cast<std::uint8_t>(len);
  auto& d = frame.data;
  d[0] = reply.motor_id;
  d[1] = static_cast<std::uint8_t>(p >> 8);
  d[2] = static_cast<std::uint8_t>(p & 0xFF);
  d[3] = static_cast<std::uint8_t>(v >> 4);
  d[4] = static_cast<std::uint8_t>(((v & 0xF) << 4) | (t >> 8));
  d[5] = static_cast<std::uint8_t>(t & 0xFF);
  if (len >= 7) d[6] = static_cast<std::uint8_t>(std::clamp(reply.temperature_c, -40, 215) + 40);
  if (len == 8) d[7] = reply.error;
  return clamped ? EncodeStatus::kClamped : EncodeStatus::kOk;
}

std::optional<Reply> decodeReply(const CanFrame& frame, const ActuatorRanges& r) {
  if (frame.len < 6 || frame.len > 8 || frame.remote || frame.error) return std::nullopt;
  const auto& d = frame.data;
  Reply out;
  out.motor_id = d[0];
  out.length = frame.len;
  out.p = fromUint((std::uint32_t{d[1]} << 8) | d[2], r.p, 16);
  out.v = fromUint((std::uint32_t{d[3]} << 4) | (d[4] >> 4), r.v, 12);
  out.t = fromUint(((std::uint32_t{d[4]} & 0xF) << 8) | d[5], r.t, 12);
  if (frame.len >= 7) out.temperature_c = int{d[6]} - 40;
  if (frame.len == 8) out.error = d[7];
  return out;
}

}  // namespace pronk::can::mit
