#include <gtest/gtest.h>

#include <random>

#include "firmware_if/imu_protocol.hpp"

namespace pronk::can::imu {
namespace {

TEST(ImuProtocol, HandComputedFrames) {
  Sample s;
  s.q_WB = Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0);  // 180° about x: largest is x (index 0), rest 0
  s.omega_B = {0.001, -0.002, 1.0};                 // 1, −2, 1000 LSB
  s.f_B = {0.0, 0.0, 9.81};                         // 4905 LSB = 0x1329
  s.sequence = 42;
  const auto f = encode(s);
  EXPECT_EQ(f[0].id, 0x080u);
  EXPECT_EQ(f[2].id, 0x082u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f[0].data[i], 0x00) << i;
  // 120° about z: z = sin 60° is largest (index 2); w = 0.5 -> 0.5·√2·16383 = 11584.53 -> 11585
  // = 0x2D41 in bits 32-46, i.e. bytes 4, 5 = 41 2D; x, y = 0.
  Sample t;
  t.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(2 * M_PI / 3, Eigen::Vector3d::UnitZ()));
  const auto g = encode(t);
  EXPECT_EQ(g[0].data[0], 0x02);
  EXPECT_EQ(g[0].data[4], 0x41);
  EXPECT_EQ(g[0].data[5], 0x2D);
  EXPECT_EQ(f[1].data[0], 0x01);
  EXPECT_EQ(f[1].data[2], 0xFE);  // −2 little-endian: FE FF
  EXPECT_EQ(f[1].data[3], 0xFF);
  EXPECT_EQ(f[1].data[4], 0xE8);  // 1000 = 0x03E8
  EXPECT_EQ(f[1].data[5], 0x03);
  EXPECT_EQ(f[2].data[4], 0x29);
  EXPECT_EQ(f[2].data[5], 0x13);
  for (const CanFrame& fr : f) {
    EXPECT_EQ(fr.len, 8);
    EXPECT_EQ(fr.data[6], 42);
    EXPECT_EQ(fr.data[7], kValid);
  }
}

TEST(ImuProtocol, RoundTripAnyOrderOfFrames) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Assembler a;
  for (int k = 0; k < 2000; ++k) {
    Sample s;
    s.q_WB = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    s.omega_B = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 30.0;
    s.f_B = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 60.0;
    s.sequence = static_cast<std::uint8_t>(k);
    auto f = encode(s);
    std::shuffle(f.begin(), f.end(), rng);
    for (const CanFrame& fr : f) EXPECT_TRUE(a.add(fr));
    const auto got = a.take();
    ASSERT_TRUE(got);
    EXPECT_LT(got->q_WB.angularDistance(s.q_WB), 2e-4);  // w ≥ 0 representative, same rotation
    EXPECT_LT((got->omega_B - s.omega_B).cwiseAbs().maxCoeff(), 0.5 * kRateScale + 1e-12);
    EXPECT_LT((got->f_B - s.f_B).cwiseAbs().maxCoeff(), 0.5 * kAccelScale + 1e-12);
    EXPECT_EQ(got->sequence, s.sequence);
    EXPECT_FALSE(a.take());
  }
}

TEST(ImuProtocol, MixedSequencesSaturationFaultsAndForeignFrames) {
  Assembler a;
  Sample s1, s2;
  s1.sequence = 1;
  s2.sequence = 2;
  const auto f1 = encode(s1), f2 = encode(s2);
  a.add(f1[0]);
  a.add(f1[1]);
  a.add(f2[2]);  // a frame of another sample: nothing completes
  EXPECT_FALSE(a.take());
  a.add(f2[0]);
  a.add(f2[1]);
  EXPECT_EQ(a.take()->sequence, 2);

  Sample fast;
  fast.omega_B = {50.0, 0, 0};
  const auto sat = encode(fast);
  EXPECT_TRUE(sat[1].data[7] & kRateSaturated);
  Sample nan;
  nan.f_B.x() = std::nan("");
  EXPECT_EQ(encode(nan)[0].data[7], kFault);

  CanFrame other;
  other.id = 0x001;
  other.len = 8;
  EXPECT_FALSE(a.add(other));
  CanFrame short_frame = f1[0];
  short_frame.len = 4;
  EXPECT_TRUE(a.add(short_frame));
  EXPECT_EQ(a.malformed(), 1u);
  // −32768 is outside the symmetric range: a corrupted frame, found by fuzz_imu_protocol.
  auto low = encode(s1);
  low[1].data[0] = 0x00;
  low[1].data[1] = 0x80;
  for (const CanFrame& fr : low) a.add(fr);
  EXPECT_FALSE(a.take());
  EXPECT_EQ(a.malformed(), 2u);
  // Three components at full scale square to 1.5 > 1: no unit quaternion, refused.
  auto bad = encode(s1);
  const std::uint64_t full = 0x3FFFull;  // +16383 in each 15-bit field
  const std::uint64_t bits = 3 | (full << 2) | (full << 17) | (full << 32);
  for (int i = 0; i < 6; ++i) bad[0].data[i] = static_cast<std::uint8_t>(bits >> (8 * i));
  for (const CanFrame& fr : bad) a.add(fr);
  EXPECT_FALSE(a.take());
  EXPECT_EQ(a.malformed(), 3u);
}

}  // namespace
}  // namespace pronk::can::imu
