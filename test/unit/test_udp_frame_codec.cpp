// The userspace bus's datagram: python-can's msgpack map, byte for byte, and a decoder that
// takes what python-can (or anyone) might send and refuses everything else.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "firmware_if/udp_frame_codec.hpp"

namespace pronk::can::udp {
namespace {

std::vector<std::uint8_t> str(const char* s) {
  const std::size_t n = std::strlen(s);
  std::vector<std::uint8_t> v(1 + n);
  v[0] = static_cast<std::uint8_t>(0xA0 | n);
  std::memcpy(v.data() + 1, s, n);
  return v;
}

void append(std::vector<std::uint8_t>& out, std::initializer_list<std::vector<std::uint8_t>> parts) {
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
}

// The map python-can's pack_message builds, written out by hand from the msgpack spec.
std::vector<std::uint8_t> pythonCanDatagram(std::uint8_t id, std::vector<std::uint8_t> data) {
  std::vector<std::uint8_t> d{0x8B};
  std::vector<std::uint8_t> bin{0xC4, static_cast<std::uint8_t>(data.size())};
  bin.insert(bin.end(), data.begin(), data.end());
  append(d, {str("timestamp"),
             {0xCB, 0x41, 0xD9, 0, 0, 0, 0, 0, 0},
             str("arbitration_id"),
             {id},
             str("is_extended_id"),
             {0xC2},
             str("is_remote_frame"),
             {0xC2},
             str("is_error_frame"),
             {0xC2},
             str("channel"),
             {0xC0},
             str("dlc"),
             {static_cast<std::uint8_t>(data.size())},
             str("data"),
             bin,
             str("is_fd"),
             {0xC2},
             str("bitrate_switch"),
             {0xC2},
             str("error_state_indicator"),
             {0xC2}});
  return d;
}

TEST(UdpFrameCodec, EncodesPythonCansMapByteForByte) {
  CanFrame f;
  f.id = 0x12;
  f.len = 3;
  f.data = {1, 2, 3};
  std::array<std::uint8_t, kMaxDatagram> buf{};
  const std::size_t n = encodeFrame(f, 1677721600.0, buf);  // 2^24·100 = 0x41D9000000000000
  const auto expected = pythonCanDatagram(0x12, {1, 2, 3});
  ASSERT_EQ(n, expected.size());
  EXPECT_TRUE(std::equal(expected.begin(), expected.end(), buf.begin()));
}

TEST(UdpFrameCodec, RoundTripsEveryKindOfClassicFrame) {
  std::mt19937 rng(4);
  std::array<std::uint8_t, kMaxDatagram> buf{};
  for (int k = 0; k < 5000; ++k) {
    CanFrame f;
    f.extended = k % 2 == 0;
    f.id = static_cast<std::uint32_t>(rng()) & (f.extended ? kMaxExtendedId : kMaxStandardId);
    f.remote = k % 7 == 0;
    f.len = static_cast<std::uint8_t>(rng() % 9);
    if (!f.remote) {
      for (int i = 0; i < f.len; ++i) f.data[i] = static_cast<std::uint8_t>(rng());
    }
    CanFrame g;
    ASSERT_TRUE(decodeFrame(std::span(buf.data(), encodeFrame(f, 1.5, buf)), g));
    EXPECT_EQ(g.id, f.id);
    EXPECT_EQ(g.extended, f.extended);
    EXPECT_EQ(g.remote, f.remote);
    EXPECT_EQ(g.len, f.len);
    if (!f.remote) {
      EXPECT_TRUE(std::equal(f.data.begin(), f.data.begin() + f.len, g.data.begin()));
    }
  }
}

TEST(UdpFrameCodec, AcceptsOtherKeyOrdersWidthsAndExtraKeys) {
  // {data: bin, channel: "vcan0", arbitration_id: uint16 0x0123, extra: [1, {}], dlc: 2}
  std::vector<std::uint8_t> d{0x85};
  append(d, {str("data"),
             {0xC4, 2, 0xAA, 0xBB},
             str("channel"),
             str("vcan0"),
             str("arbitration_id"),
             {0xCD, 0x01, 0x23},
             str("extra"),
             {0x92, 0x01, 0x80},
             str("dlc"),
             {0x02}});
  CanFrame f;
  ASSERT_TRUE(decodeFrame(d, f));
  EXPECT_EQ(f.id, 0x123u);
  EXPECT_EQ(f.len, 2);
  EXPECT_EQ(f.data[1], 0xBB);
}

TEST(UdpFrameCodec, RefusesWhatIsNotOneClassicFrame) {
  const auto good = pythonCanDatagram(0x10, {1, 2});
  CanFrame f;
  ASSERT_TRUE(decodeFrame(good, f));
  for (std::size_t cut = 0; cut < good.size(); ++cut) {
    EXPECT_FALSE(decodeFrame(std::span(good.data(), cut), f)) << "truncated at " << cut;
  }
  auto trailing = good;
  trailing.push_back(0x00);
  EXPECT_FALSE(decodeFrame(trailing, f));
  EXPECT_FALSE(decodeFrame(std::vector<std::uint8_t>{0x91, 0x01}, f));  // an array, not a map
  // dlc that disagrees with the data length
  std::vector<std::uint8_t> d{0x83};
  append(d, {str("arbitration_id"), {0x05}, str("dlc"), {0x03}, str("data"), {0xC4, 2, 1, 2}});
  EXPECT_FALSE(decodeFrame(d, f));
  // 9 data bytes, an FD frame, an id over 11 bits without the extended flag
  d = {0x82};
  append(d, {str("arbitration_id"), {0x05}, str("data"), {0xC4, 9, 1, 2, 3, 4, 5, 6, 7, 8, 9}});
  EXPECT_FALSE(decodeFrame(d, f));
  d = {0x83};
  append(d, {str("arbitration_id"), {0x05}, str("data"), {0xC4, 1, 1}, str("is_fd"), {0xC3}});
  EXPECT_FALSE(decodeFrame(d, f));
  d = {0x82};
  append(d, {str("arbitration_id"), {0xCD, 0x08, 0x00}, str("data"), {0xC4, 1, 1}});
  EXPECT_FALSE(decodeFrame(d, f));
  // A map that claims more entries than the datagram holds.
  d = {0xDF, 0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_FALSE(decodeFrame(d, f));
}

}  // namespace
}  // namespace pronk::can::udp
