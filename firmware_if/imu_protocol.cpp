#include "firmware_if/imu_protocol.hpp"

#include <algorithm>
#include <climits>
#include <cmath>

namespace pronk::can::imu {
namespace {

// Round half away from zero, inline: std::round is a call into libm on x86-64's baseline, and
// it was a third of the codec's time. It differs from std::round only within an ulp below a half
// (which rounds up here), far below a quantization step. |x| is at most 32767.5 here.
std::int32_t roundToInt(double x) {
  return static_cast<std::int32_t>(x + std::copysign(0.5, x));
}

std::int16_t quantize(double x, double per_step, bool& saturated) {
  const double n = x * per_step;
  if (!(n > -32767.5 && n < 32767.5)) {
    saturated = true;
    return n > 0 ? 32767 : -32767;
  }
  return static_cast<std::int16_t>(roundToInt(n));
}

void put(CanFrame& f, int slot, std::int16_t v) {
  const auto u = static_cast<std::uint16_t>(v);
  f.data[2 * slot] = static_cast<std::uint8_t>(u & 0xFF);
  f.data[2 * slot + 1] = static_cast<std::uint8_t>(u >> 8);
}

// Smallest-three packing of a unit quaternion (coefficients x y z w) into 47 bits.
std::uint64_t packQuaternion(Eigen::Vector4d q) {
  int big = 0;
  q.cwiseAbs().maxCoeff(&big);
  if (q[big] < 0) q = -q;
  std::uint64_t bits = static_cast<std::uint64_t>(big);
  int shift = 2;
  for (int i = 0; i < 4; ++i) {
    if (i == big) continue;
    // |q[i]| ≤ 1/√2 for all but the largest: within ±16383.5 steps, and clamped against rounding.
    const std::int32_t n = std::clamp(roundToInt(q[i] * (1.0 / kQuatScale)), -16383, 16383);
    bits |= (static_cast<std::uint64_t>(n) & 0x7FFF) << shift;
    shift += 15;
  }
  return bits;
}

// False if the three small components cannot belong to a unit quaternion.
bool unpackQuaternion(std::uint64_t bits, Eigen::Quaterniond& out) {
  const int big = static_cast<int>(bits & 0x3);
  Eigen::Vector4d q;
  int shift = 2;
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (i == big) continue;
    std::int32_t n = static_cast<std::int32_t>((bits >> shift) & 0x7FFF);
    if (n & 0x4000) n -= 0x8000;  // sign-extend 15 bits
    q[i] = n * kQuatScale;
    sum += q[i] * q[i];
    shift += 15;
  }
  if (sum > 1.0 + 1e-3) return false;
  // The largest component completes a unit quaternion; only three small ones just past 1 (the
  // quantization's slack) need the norm divided out.
  q[big] = std::sqrt(std::max(0.0, 1.0 - sum));
  if (sum > 1.0) q /= std::sqrt(sum);
  out = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
  return true;
}

std::int16_t get(const CanFrame& f, int slot) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(f.data[2 * slot] | (f.data[2 * slot + 1] << 8)));
}

}  // namespace

std::array<CanFrame, 3> encode(const Sample& s, std::uint32_t base_id) {
  std::array<CanFrame, 3> frames{};
  Eigen::Vector4d q = s.q_WB.coeffs();  // x y z w
  std::uint8_t status = s.status;
  const bool finite = q.allFinite() && s.omega_B.allFinite() && s.f_B.allFinite() && q.norm() > 0.5;
  Eigen::Matrix<double, 6, 1> values = Eigen::Matrix<double, 6, 1>::Zero();
  if (finite) {
    values << s.omega_B, s.f_B;
  } else {
    q = Eigen::Vector4d(0, 0, 0, 1);
    status = kFault;
  }
  const std::uint64_t packed = packQuaternion(q.normalized());
  for (int k = 0; k < 3; ++k) {
    frames[k].id = base_id + static_cast<std::uint32_t>(k);
    frames[k].len = 8;
  }
  for (int i = 0; i < 6; ++i) frames[0].data[i] = static_cast<std::uint8_t>(packed >> (8 * i));
  bool sat_w = false, sat_a = false;
  for (int i = 0; i < 3; ++i) {
    put(frames[1], i, quantize(values[i], 1.0 / kRateScale, sat_w));
    put(frames[2], i, quantize(values[3 + i], 1.0 / kAccelScale, sat_a));
  }
  if (sat_w) status |= kRateSaturated;
  if (sat_a) status |= kAccelSaturated;
  for (CanFrame& f : frames) {
    f.data[6] = s.sequence;
    f.data[7] = status;
  }
  return frames;
}

bool Assembler::add(const CanFrame& frame) {
  if (frame.extended || frame.id < base_ || frame.id > base_ + 2) return false;
  if (frame.len != 8 || frame.remote || frame.error) {
    ++malformed_;
    return true;
  }
  const int k = static_cast<int>(frame.id - base_);
  if (k == 0) {
    quat_bits_ = 0;
    for (int i = 0; i < 6; ++i) quat_bits_ |= static_cast<std::uint64_t>(frame.data[i]) << (8 * i);
  } else {
    for (int i = 0; i < 3; ++i) {
      const std::int16_t x = get(frame, i);
      if (x == INT16_MIN) {  // never encoded (the range is symmetric): a corrupted frame
        ++malformed_;
        seq_[k] = -1;
        return true;
      }
      v_[3 * (k - 1) + i] = x;
    }
  }
  seq_[k] = frame.data[6];
  status_ = static_cast<std::uint8_t>(k == 0 ? frame.data[7] : status_ | frame.data[7]);
  if (seq_[0] >= 0 && seq_[0] == seq_[1] && seq_[1] == seq_[2]) {
    Sample s;
    if (!unpackQuaternion(quat_bits_, s.q_WB)) {  // not a unit quaternion: a corrupted frame
      ++malformed_;
      seq_ = {-1, -1, -1};
      return true;
    }
    s.omega_B = Eigen::Vector3d(v_[0], v_[1], v_[2]) * kRateScale;
    s.f_B = Eigen::Vector3d(v_[3], v_[4], v_[5]) * kAccelScale;
    s.sequence = static_cast<std::uint8_t>(seq_[0]);
    s.status = status_;
    ready_ = s;
    seq_ = {-1, -1, -1};
  }
  return true;
}

std::optional<Sample> Assembler::take() {
  std::optional<Sample> s = ready_;
  ready_.reset();
  return s;
}

}  // namespace pronk::can::imu
