// Bad input at the controller's LCM boundary (PRONK_COMMAND): every malformed datagram is counted
// as undecodable and changes nothing; none escapes as an exception (one used to abort the
// controller: a string length of 0 made lcm-gen's decoder throw inside lcm_handle); logging is
// rate-limited; a good command after all of them is still taken.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/runtime/operator_command.hpp"
#include "pronk_lcm/plan_t.hpp"
#include "pronk_lcm/sim_command_t.hpp"
#include "test/bad_input/lcm_datagrams.hpp"

namespace pronk::runtime {
namespace {

constexpr std::int64_t kNow = 1'700'000'000'000'000;

pronk_lcm::command_t stand(std::int64_t seq, const char* gait = "trot") {
  pronk_lcm::command_t m{};
  m.utime = kNow - 1000;
  m.sequence = seq;
  m.mode = 1;
  m.gait = gait;
  return m;
}

TEST(BadLcmCommand, TheDatagramThatKilledTheControllerIsCounted) {
  // A command_t with an empty gait whose length field says 0 instead of 1 (63 bytes before the
  // sender id and the period it names were added, 79 now); the length field stands 5 bytes before the end.
  test::Bytes b = test::encode(stand(1, ""));
  ASSERT_EQ(b.size(), 79u);
  test::putInt32(b, b.size() - 5, 0);
  CommandReceiver rx({}, {"trot"});
  rx.inbox().log_interval = 1e9;
  EXPECT_NO_THROW(rx.receive(b.data(), b.size(), kNow));
  EXPECT_EQ(rx.counters().received, 1u);
  EXPECT_EQ(rx.counters().undecodable, 1u);
  ReceivedCommand rc;
  EXPECT_FALSE(rx.take(rc));
}

// The decoders lcm-gen writes are hardened at build time (cmake/HardenLcmDecoders.cmake): a bad
// length is a short message (-1) before anything is allocated or copied. As generated, INT32_MIN
// made assign() copy 2 GiB out of a 63-byte datagram.
TEST(BadLcmCommand, TheGeneratedDecodersRefuseBadLengthsThemselves) {
  for (std::int32_t n : {0, -1, -1000, INT32_MIN}) {
    test::Bytes b = test::encode(stand(1, ""));
    test::putInt32(b, b.size() - 5, n);
    pronk_lcm::command_t m;
    EXPECT_EQ(m.decode(b.data(), 0, static_cast<int>(b.size())), -1) << n;
  }
  // An array size beyond the bytes left (plan_t.num_samples: after the fingerprint, utime,
  // solve_ms, ok, iterations, three doubles and two 3-vectors).
  pronk_lcm::plan_t p{};
  test::Bytes b = test::encode(p);
  const std::size_t at = 8 + 8 + 8 + 1 + 4 + 3 * 8 + 6 * 8;
  for (std::int32_t n : {-1, INT32_MIN, INT32_MAX, static_cast<std::int32_t>(b.size())}) {
    test::putInt32(b, at, n);
    pronk_lcm::plan_t q;
    EXPECT_EQ(q.decode(b.data(), 0, static_cast<int>(b.size())), -1) << n;
  }
  test::putInt32(b, at, 0);
  pronk_lcm::plan_t q;
  EXPECT_EQ(q.decode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
}

TEST(BadLcmCommand, EveryMalformedDatagramIsCountedAndChangesNothing) {
  const test::Bytes good = test::encode(stand(5));
  pronk_lcm::sim_command_t other{};
  other.action = "push";
  const auto cases = test::badDatagrams(good, 4, test::encode(other));
  CommandReceiver rx({}, {"trot"});
  rx.inbox().log_interval = 1e9;
  std::uint64_t n = 0;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    EXPECT_NO_THROW(rx.receive(c.bytes.data(), c.bytes.size(), kNow));
    EXPECT_EQ(rx.counters().undecodable, ++n);
  }
  EXPECT_EQ(rx.validator().accepted() + rx.validator().rejectedTotal(), 0u);
  ReceivedCommand rc;
  EXPECT_FALSE(rx.take(rc));
  // One log line for the whole flood; the rest are folded into its count.
  EXPECT_EQ(rx.inbox().logLines(), 1u);
  // The receiver still works: the good message is taken.
  rx.receive(good.data(), good.size(), kNow);
  ASSERT_TRUE(rx.take(rc));
  EXPECT_TRUE(rc.accepted);
  EXPECT_EQ(rc.command.mode, CommandMode::kStand);
  EXPECT_EQ(rx.counters().received, n + 1);
}

TEST(BadLcmCommand, AnEstopInAMalformedDatagramCannotBeTrusted) {
  // An e-stop is honoured in any message that decodes, even a rejected one; bytes that do not
  // decode say nothing at all, so they stop nothing and start nothing.
  pronk_lcm::command_t m = stand(1, "");
  m.estop = true;
  test::Bytes b = test::encode(m);
  test::putInt32(b, b.size() - 5, -7);
  CommandReceiver rx({}, {"trot"});
  rx.inbox().log_interval = 1e9;
  rx.receive(b.data(), b.size(), kNow);
  ReceivedCommand rc;
  EXPECT_FALSE(rx.take(rc));
  m.v_x = std::nan("");  // rejected, but the e-stop in it is taken
  b = test::encode(m);
  rx.receive(b.data(), b.size(), kNow);
  ASSERT_TRUE(rx.take(rc));
  EXPECT_FALSE(rc.accepted);
  EXPECT_TRUE(rc.estop);
}

TEST(BadLcmCommand, AHandlerThatThrowsIsCountedNotPropagated) {
  lcmio::LcmInbox inbox("test", "PRONK_COMMAND");
  inbox.log_interval = 1e9;
  const test::Bytes good = test::encode(stand(1));
  EXPECT_NO_THROW(inbox.receive<pronk_lcm::command_t>(
      good.data(), good.size(), [](const pronk_lcm::command_t&) { throw std::runtime_error("boom"); }));
  EXPECT_EQ(inbox.counters().handler_errors, 1u);
  EXPECT_EQ(inbox.counters().undecodable, 0u);
}

pronk_lcm::command_t from(std::int64_t sender, std::int64_t seq, std::int64_t utime, int mode = 0) {
  pronk_lcm::command_t m{};
  m.utime = utime;
  m.sender = sender;
  m.sequence = seq;
  m.mode = static_cast<std::int8_t>(mode);
  return m;
}

// A valid command with sequence INT64_MAX used to make every later command "not newer", forever:
// after an e-stop no reset was ever accepted again. Now it blocks only its own sender id, and only
// for the freshness window.
TEST(BadLcmCommand, ASequenceOfInt64MaxLocksNobodyOut) {
  const CommandLimits lim;
  CommandValidator v(lim, {});
  OperatorCommand out;
  bool estop = false;
  ASSERT_TRUE(v.validate(from(1, INT64_MAX, kNow), kNow, out, estop));
  // Its own sender, within the window: not newer.
  EXPECT_FALSE(v.validate(from(1, 5, kNow + 1000), kNow + 1000, out, estop));
  EXPECT_EQ(v.rejected(Rejection::kReordered), 1u);
  // Another sender (a new pronkctl, the operator's reset) at once.
  ASSERT_TRUE(v.validate(from(2, 1, kNow + 2000, 3), kNow + 2000, out, estop));
  EXPECT_EQ(out.mode, CommandMode::kReset);
  // The same sender once the window has passed: the INT64_MAX message is stale by then, so its
  // sequence is no longer held against anyone.
  const std::int64_t later = kNow + static_cast<std::int64_t>((lim.max_age + lim.max_future) * 1e6) + 1000;
  EXPECT_TRUE(v.validate(from(1, 6, later), later, out, estop));
}

TEST(BadLcmCommand, AReplayIsRefusedInsideTheWindowAndStaleAfterIt) {
  CommandValidator v({}, {});
  OperatorCommand out;
  bool estop = false;
  const pronk_lcm::command_t m = from(9, 100, kNow, 1);
  ASSERT_TRUE(v.validate(m, kNow, out, estop));
  EXPECT_FALSE(v.validate(m, kNow + 100000, out, estop));  // 0.1 s later: reordered
  EXPECT_EQ(v.rejected(Rejection::kReordered), 1u);
  EXPECT_FALSE(v.validate(m, kNow + 400000, out, estop));  // 0.4 s later: stale
  EXPECT_EQ(v.rejected(Rejection::kStale), 1u);
}

// receipt − utime used to be computed in int64 (undefined for INT64_MIN): extreme timestamps are
// stale or from the future, nothing else.
TEST(BadLcmCommand, ExtremeTimestampsAreStaleOrFromTheFuture) {
  CommandValidator v({}, {});
  OperatorCommand out;
  bool estop = false;
  EXPECT_FALSE(v.validate(from(1, 1, INT64_MIN), kNow, out, estop));
  EXPECT_FALSE(v.validate(from(1, 2, INT64_MAX), kNow, out, estop));
  EXPECT_FALSE(v.validate(from(1, 3, kNow), INT64_MIN, out, estop));
  EXPECT_EQ(v.rejected(Rejection::kStale), 1u);
  EXPECT_EQ(v.rejected(Rejection::kFuture), 2u);
}

// More senders than the table holds: the one heard from longest ago makes way, and a sender just
// heard from keeps its replay protection.
TEST(BadLcmCommand, ManySendersAtOnce) {
  CommandValidator v({}, {});
  OperatorCommand out;
  bool estop = false;
  for (int s = 0; s < 40; ++s) ASSERT_TRUE(v.validate(from(s, 10, kNow + s), kNow + s, out, estop)) << s;
  EXPECT_FALSE(v.validate(from(39, 10, kNow + 50), kNow + 50, out, estop));  // the newest is still held
  EXPECT_EQ(v.accepted(), 40u);
}

}  // namespace
}  // namespace pronk::runtime
