// Malformed LCM datagrams, made from a good message's encoding: each spoils it the way a broken
// or hostile sender would. Shared by the bad-input cases of every LCM boundary.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace pronk::test {

using Bytes = std::vector<std::uint8_t>;

template <class Msg>
Bytes encode(const Msg& m) {
  Bytes b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

inline void putInt32(Bytes& b, std::size_t at, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(u >> (24 - 8 * i));
}

struct BadDatagram {
  std::string what;
  Bytes bytes;
};

// `good` encodes a message whose last field is a string of `tail_string_size` characters (its
// length field then stands 4 + size + 1 bytes before the end).
inline std::vector<BadDatagram> badDatagrams(const Bytes& good, std::size_t tail_string_size, const Bytes& other_type) {
  std::vector<BadDatagram> out;
  if (good.size() < 8 + 4 + 1 + tail_string_size) return out;  // not a message with a string at its end
  const std::size_t len_at = good.size() - tail_string_size - 1 - 4;
  auto with_length = [&](const char* what, std::int32_t n) {
    Bytes b = good;
    putInt32(b, len_at, n);
    out.push_back({what, b});
  };
  with_length("string length 0 (lcm-gen: std::length_error)", 0);
  with_length("string length -1", -1);
  with_length("string length INT32_MIN", INT32_MIN);
  with_length("string length past the end", 1000);
  {
    Bytes b(good.begin(), good.end() - 1);  // the terminator
    b.push_back('x');
    out.push_back({"string without its terminator", b});
  }
  if (tail_string_size >= 2) {
    Bytes b(good.begin(), good.end() - 2);  // the last character
    b.push_back(0);
    b.push_back(0);
    out.push_back({"string with a NUL inside", b});
  }
  {
    Bytes b = good;
    b.push_back(0);
    out.push_back({"one trailing byte", b});
  }
  {
    Bytes b = good;
    b[0] ^= 0x5a;
    out.push_back({"another type's fingerprint", b});
  }
  out.push_back({"a message of another type", other_type});
  out.push_back({"empty", {}});
  for (std::size_t n : {std::size_t{1}, std::size_t{7}, std::size_t{8}, good.size() / 2, good.size() - 1}) {
    out.push_back(
        {"truncated to " + std::to_string(n) + " bytes", Bytes(good.begin(), good.begin() + static_cast<long>(n))});
  }
  {
    Bytes b(1 << 16);
    std::uint32_t x = 12345;
    for (auto& c : b) c = static_cast<std::uint8_t>((x = x * 1103515245u + 12345u) >> 24);
    std::memcpy(b.data(), good.data(), 8);  // the right fingerprint, then noise
    out.push_back({"the fingerprint, then 64 KiB of noise", b});
  }
  return out;
}

}  // namespace pronk::test
