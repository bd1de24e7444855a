// Receiving LCM messages from untrusted senders. Anyone on the multicast group can send any
// bytes on any channel, and lcm-gen's decoders trust them: a string whose length field is 0 or
// negative makes `decode` throw std::length_error, and with LCM's typed subscriptions that
// throw leaves through lcm_handle's C frames, so nothing above can catch it and the process
// aborts. A short or foreign message makes them print one line per datagram.
//
// An LcmInbox subscribes to the raw bytes instead (lcm::LCM::subscribe with an untyped handler)
// and hands them to `receive`, which decodes them itself. A datagram is taken only if it is the
// canonical encoding of one message of the type: it decodes, uses every byte, and encodes back to
// the very same bytes (which refuses short ones, another type's fingerprint, bad lengths, strings
// without their terminator or with one inside, trailing bytes). One that is not, or whose handler
// throws, is counted and logged at most once a second per channel, and nothing escapes. The same
// `receive` is what the fuzz targets call.
#pragma once

#include <climits>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <string>
#include <utility>
#include <vector>

namespace pronk::lcmio {

struct ChannelCounters {
  std::uint64_t received = 0;        // datagrams on the channel
  std::uint64_t undecodable = 0;     // not exactly one whole message of the channel's type
  std::uint64_t handler_errors = 0;  // decoded, but the handler threw
};

class LcmInbox {
 public:
  // process: the name logs begin with; channel: the channel this inbox serves.
  LcmInbox(std::string process, std::string channel);

  // Decodes `size` bytes as a Msg and calls on_message(const Msg&). Never throws.
  template <class Msg, class OnMessage>
  void receive(const void* data, std::size_t size, OnMessage&& on_message) noexcept;

  const ChannelCounters& counters() const { return counters_; }

  // Monotonic seconds between two log lines of this inbox (tests shorten it).
  double log_interval = 1.0;
  // Log lines written (the rest were folded into the next one's count).
  std::uint64_t logLines() const { return log_lines_; }

 private:
  void refuse(std::uint64_t& counter, const char* what, const char* detail, std::size_t size) noexcept;

  std::string process_, channel_;
  ChannelCounters counters_;
  std::vector<std::uint8_t> encoded_;  // the decoded message encoded again, to compare
  double last_log_ = -1e18;
  std::uint64_t unlogged_ = 0, log_lines_ = 0;
};

template <class Msg, class OnMessage>
void LcmInbox::receive(const void* data, std::size_t size, OnMessage&& on_message) noexcept {
  ++counters_.received;
  Msg msg;
  try {
    const int used = size <= static_cast<std::size_t>(INT_MAX) ? msg.decode(data, 0, static_cast<int>(size)) : -1;
    if (used < 0 || static_cast<std::size_t>(used) != size) {
      refuse(counters_.undecodable, "undecodable", used < 0 ? "not a whole message of the type" : "trailing bytes",
             size);
      return;
    }
    encoded_.resize(size);  // grows to the largest message once; not a control-loop thread
    if (msg.encode(encoded_.data(), 0, static_cast<int>(size)) != used ||
        std::memcmp(encoded_.data(), data, size) != 0) {
      refuse(counters_.undecodable, "undecodable", "not the canonical encoding (a string's terminator?)", size);
      return;
    }
  } catch (const std::exception& e) {
    refuse(counters_.undecodable, "undecodable", e.what(), size);
    return;
  } catch (...) {
    refuse(counters_.undecodable, "undecodable", "unknown exception", size);
    return;
  }
  try {
    std::forward<OnMessage>(on_message)(static_cast<const Msg&>(msg));
  } catch (const std::exception& e) {
    refuse(counters_.handler_errors, "handler failed", e.what(), size);
  } catch (...) {
    refuse(counters_.handler_errors, "handler failed", "unknown exception", size);
  }
}

}  // namespace pronk::lcmio
