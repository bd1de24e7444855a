#include "firmware_if/udp_frame_codec.hpp"

#include <cstring>
#include <string_view>

namespace pronk::can::udp {
namespace {

class Writer {
 public:
  explicit Writer(std::span<std::uint8_t, kMaxDatagram> out) : out_(out) {}
  void byte(std::uint8_t b) { out_[n_++] = b; }
  void str(std::string_view s) {  // keys are all shorter than 32: fixstr
    byte(static_cast<std::uint8_t>(0xA0 | s.size()));
    for (char c : s) byte(static_cast<std::uint8_t>(c));
  }
  void boolean(bool b) { byte(b ? 0xC3 : 0xC2); }
  void uint(std::uint32_t v) {
    if (v < 0x80) {
      byte(static_cast<std::uint8_t>(v));
    } else if (v <= 0xFF) {
      byte(0xCC);
      byte(static_cast<std::uint8_t>(v));
    } else if (v <= 0xFFFF) {
      byte(0xCD);
      be(v, 2);
    } else {
      byte(0xCE);
      be(v, 4);
    }
  }
  void float64(double d) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, 8);
    byte(0xCB);
    be(bits, 8);
  }
  void bin(const std::uint8_t* data, std::size_t n) {
    byte(0xC4);
    byte(static_cast<std::uint8_t>(n));
    for (std::size_t i = 0; i < n; ++i) byte(data[i]);
  }
  std::size_t size() const { return n_; }

 private:
  void be(std::uint64_t v, int bytes) {
    for (int i = bytes - 1; i >= 0; --i) byte(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::span<std::uint8_t, kMaxDatagram> out_;
  std::size_t n_ = 0;
};

// A msgpack value of the kinds python-can's map holds.
struct Value {
  enum Kind { kNil, kBool, kInt, kFloat, kBytes, kString, kOther } kind = kOther;
  bool b = false;
  std::int64_t i = 0;
  double f = 0.0;
  const std::uint8_t* ptr = nullptr;
  std::size_t len = 0;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  bool ok() const { return ok_; }
  bool atEnd() const { return pos_ == in_.size(); }

  std::uint64_t be(int bytes) {
    if (!need(static_cast<std::size_t>(bytes))) return 0;
    std::uint64_t v = 0;
    for (int k = 0; k < bytes; ++k) v = (v << 8) | in_[pos_++];
    return v;
  }

  // Reads one value; arrays and maps (which the frame map never nests) are skipped, bounded.
  Value value(int depth = 0) {
    Value v;
    if (!need(1)) return v;
    const std::uint8_t t = in_[pos_++];
    if (t <= 0x7F) return integer(t);
    if (t >= 0xE0) return integer(static_cast<std::int8_t>(t));
    if ((t & 0xE0) == 0xA0) return bytes(Value::kString, t & 0x1F);
    if ((t & 0xF0) == 0x90) return skip(t & 0x0F, depth, 1);
    if ((t & 0xF0) == 0x80) return skip(t & 0x0F, depth, 2);
    switch (t) {
      case 0xC0:
        v.kind = Value::kNil;
        return v;
      case 0xC2:
      case 0xC3:
        v.kind = Value::kBool;
        v.b = t == 0xC3;
        return v;
      case 0xCC:
        return integer(static_cast<std::int64_t>(be(1)));
      case 0xCD:
        return integer(static_cast<std::int64_t>(be(2)));
      case 0xCE:
        return integer(static_cast<std::int64_t>(be(4)));
      case 0xCF:
        return integer(static_cast<std::int64_t>(be(8)));
      case 0xD0:
        return integer(static_cast<std::int8_t>(be(1)));
      case 0xD1:
        return integer(static_cast<std::int16_t>(be(2)));
      case 0xD2:
        return integer(static_cast<std::int32_t>(be(4)));
      case 0xD3:
        return integer(static_cast<std::int64_t>(be(8)));
      case 0xCA: {
        const auto bits = static_cast<std::uint32_t>(be(4));
        float x;
        std::memcpy(&x, &bits, 4);
        v.kind = Value::kFloat;
        v.f = x;
        return v;
      }
      case 0xCB: {
        const std::uint64_t bits = be(8);
        std::memcpy(&v.f, &bits, 8);
        v.kind = Value::kFloat;
        return v;
      }
      case 0xC4:
        return bytes(Value::kBytes, be(1));
      case 0xC5:
        return bytes(Value::kBytes, be(2));
      case 0xC6:
        return bytes(Value::kBytes, be(4));
      case 0xD9:
        return bytes(Value::kString, be(1));
      case 0xDA:
        return bytes(Value::kString, be(2));
      case 0xDB:
        return bytes(Value::kString, be(4));
      case 0xDC:
        return skip(be(2), depth, 1);
      case 0xDD:
        return skip(be(4), depth, 1);
      case 0xDE:
        return skip(be(2), depth, 2);
      case 0xDF:
        return skip(be(4), depth, 2);
      default:
        ok_ = false;
        return v;  // ext types and reserved bytes: not from python-can
    }
  }

  // A map header; -1 if the next value is not a map.
  long mapSize() {
    if (!need(1)) return -1;
    const std::uint8_t t = in_[pos_++];
    if ((t & 0xF0) == 0x80) return t & 0x0F;
    if (t == 0xDE) return static_cast<long>(be(2));
    if (t == 0xDF) return static_cast<long>(be(4));
    ok_ = false;
    return -1;
  }

 private:
  bool need(std::size_t n) {
    if (!ok_ || in_.size() - pos_ < n) ok_ = false;
    return ok_;
  }
  static Value integer(std::int64_t i) {
    Value v;
    v.kind = Value::kInt;
    v.i = i;
    return v;
  }
  Value bytes(Value::Kind kind, std::uint64_t n) {
    Value v;
    if (!need(n)) return v;
    v.kind = kind;
    v.ptr = in_.data() + pos_;
    v.len = n;
    pos_ += n;
    return v;
  }
  Value skip(std::uint64_t n, int depth, int per_entry) {
    if (depth > 4 || n > in_.size()) ok_ = false;
    for (std::uint64_t k = 0; ok_ && k < n * static_cast<std::uint64_t>(per_entry); ++k) value(depth + 1);
    return Value{};
  }

  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

bool is(const Value& key, std::string_view name) {
  return key.kind == Value::kString && key.len == name.size() && std::memcmp(key.ptr, name.data(), key.len) == 0;
}

}  // namespace

std::size_t encodeFrame(const CanFrame& f, double timestamp_s, std::span<std::uint8_t, kMaxDatagram> out) {
  Writer w(out);
  w.byte(0x80 | 11);
  w.str("timestamp");
  w.float64(timestamp_s);
  w.str("arbitration_id");
  w.uint(f.id);
  w.str("is_extended_id");
  w.boolean(f.extended);
  w.str("is_remote_frame");
  w.boolean(f.remote);
  w.str("is_error_frame");
  w.boolean(f.error);
  w.str("channel");
  w.byte(0xC0);
  w.str("dlc");
  w.uint(f.len);
  w.str("data");
  w.bin(f.data.data(), f.remote ? 0 : std::min<std::size_t>(f.len, 8));
  w.str("is_fd");
  w.boolean(false);
  w.str("bitrate_switch");
  w.boolean(false);
  w.str("error_state_indicator");
  w.boolean(false);
  return w.size();
}

bool decodeFrame(std::span<const std::uint8_t> datagram, CanFrame& frame) {
  Reader r(datagram);
  const long n = r.mapSize();
  if (n < 0 || n > 64) return false;
  CanFrame f;
  bool have_id = false, have_data = false;
  long dlc = -1;
  for (long k = 0; k < n && r.ok(); ++k) {
    const Value key = r.value();
    const Value v = r.value();
    if (!r.ok()) return false;
    if (is(key, "arbitration_id")) {
      if (v.kind != Value::kInt || v.i < 0 || v.i > kMaxExtendedId) return false;
      f.id = static_cast<std::uint32_t>(v.i);
      have_id = true;
    } else if (is(key, "is_extended_id") || is(key, "is_remote_frame") || is(key, "is_error_frame") ||
               is(key, "is_fd")) {
      if (v.kind != Value::kBool) return false;
      if (is(key, "is_extended_id")) f.extended = v.b;
      if (is(key, "is_remote_frame")) f.remote = v.b;
      if (is(key, "is_error_frame")) f.error = v.b;
      if (is(key, "is_fd") && v.b) return false;  // classic CAN only
    } else if (is(key, "dlc")) {
      if (v.kind != Value::kInt || v.i < 0 || v.i > 8) return false;
      dlc = v.i;
    } else if (is(key, "data")) {
      if (v.kind != Value::kBytes || v.len > 8) return false;
      std::memcpy(f.data.data(), v.ptr, v.len);
      f.len = static_cast<std::uint8_t>(v.len);
      have_data = true;
    }
    // timestamp (the receiver stamps its own), channel, bitrate_switch, error_state_indicator and
    // unknown keys: read and ignored.
  }
  if (!r.ok() || !r.atEnd() || !have_id) return false;
  if (f.remote) {
    if (dlc < 0) return false;
    f.len = static_cast<std::uint8_t>(dlc);
  } else if (!have_data || (dlc >= 0 && dlc != f.len)) {
    return false;
  }
  if (!isValid(f)) return false;
  frame = f;
  return true;
}

}  // namespace pronk::can::udp
