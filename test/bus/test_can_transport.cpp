// The same conformance cases on every CAN transport, chosen by PRONK_TEST_BUS (a base spec:
// `udp:GROUP:PORT` for the userspace bus, run inside test/support/in-netns; `vcan0` for
// SocketCAN, run where vcan0 and vcan1 exist), then the cases that belong to one transport.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <netinet/in.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>
#include <cstdlib>

#include "firmware_if/bus_factory.hpp"
#include "firmware_if/mit_protocol.hpp"
#include "firmware_if/socketcan_bus.hpp"
#include "firmware_if/udp_multicast_bus.hpp"
#include "test/support/child_process.hpp"

namespace pronk::can {
namespace {

std::string baseSpec() {
  const char* s = std::getenv("PRONK_TEST_BUS");
  return s != nullptr ? s : "udp:239.74.163.2:23200";
}
bool isUdp() {
  return baseSpec().rfind("udp", 0) == 0;
}

std::int64_t in(double seconds) {
  return monotonicNs() + static_cast<std::int64_t>(seconds * 1e9);
}

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  for (std::uint8_t b : bytes) f.data[f.len++] = b;
  return f;
}

TEST(CanTransport, TwoNodesOnOneWireExchangeFramesAndNeverHearThemselves) {
  auto a = openBus(busSpec(baseSpec(), 0));
  auto b = openBus(busSpec(baseSpec(), 0));
  CanFrame got;
  ASSERT_TRUE(a->send(frame(0x123, {1, 2, 3, 4, 5, 6, 7, 8})));
  ASSERT_TRUE(b->receive(got, in(2.0)));
  EXPECT_EQ(got.id, 0x123u);
  EXPECT_EQ(got.len, 8);
  EXPECT_EQ(got.data[7], 8);
  EXPECT_NEAR(static_cast<double>(got.timestamp_ns), static_cast<double>(realtimeNs()), 5e9);
  EXPECT_FALSE(a->receive(got, in(0.05))) << "a node received its own frame";
  // Extended, remote and empty frames keep their kind.
  CanFrame ext = frame(0x1ABCDEF, {9});
  ext.extended = true;
  CanFrame rtr = frame(0x55, {});
  rtr.remote = true;
  rtr.len = 4;
  ASSERT_TRUE(b->send(ext));
  ASSERT_TRUE(b->send(rtr));
  ASSERT_TRUE(b->send(frame(0x7FF, {})));
  ASSERT_TRUE(a->receive(got, in(2.0)));
  EXPECT_TRUE(got.extended);
  EXPECT_EQ(got.id, 0x1ABCDEFu);
  ASSERT_TRUE(a->receive(got, in(2.0)));
  EXPECT_TRUE(got.remote);
  EXPECT_EQ(got.len, 4);
  ASSERT_TRUE(a->receive(got, in(2.0)));
  EXPECT_EQ(got.id, 0x7FFu);
  EXPECT_EQ(got.len, 0);
  EXPECT_EQ(a->stats().tx, 1u);
  EXPECT_EQ(a->stats().rx, 3u);
  EXPECT_EQ(b->stats().tx, 3u);
}

TEST(CanTransport, InvalidFramesAreRefusedAndCounted) {
  auto a = openBus(busSpec(baseSpec(), 0));
  CanFrame bad = frame(0x800, {1});  // 12 bits without the extended flag
  EXPECT_FALSE(a->send(bad));
  bad = frame(0x10, {});
  bad.len = 9;
  EXPECT_FALSE(a->send(bad));
  EXPECT_EQ(a->stats().malformed, 2u);
  EXPECT_EQ(a->stats().tx, 0u);
}

TEST(CanTransport, FiltersPassOnlyMatchingIds) {
  auto a = openBus(busSpec(baseSpec(), 0));
  auto b = openBus(busSpec(baseSpec(), 0));
  const CanFilter filters[] = {{0x000, 0x7FF}, {0x080, 0x7FC}};  // id 0, and 0x080..0x083
  b->setFilters(filters);
  for (std::uint32_t id : {0x001u, 0x000u, 0x07Fu, 0x081u, 0x084u, 0x083u}) ASSERT_TRUE(a->send(frame(id, {0})));
  std::vector<std::uint32_t> seen;
  CanFrame got;
  while (b->receive(got, in(0.3))) seen.push_back(got.id);
  EXPECT_EQ(seen, (std::vector<std::uint32_t>{0x000, 0x081, 0x083}));
  b->setFilters({});
  ASSERT_TRUE(a->send(frame(0x123, {0})));
  ASSERT_TRUE(b->receive(got, in(2.0)));
  EXPECT_EQ(got.id, 0x123u);
}

TEST(CanTransport, BusesAreSeparateWires) {
  auto leg0 = openBus(busSpec(baseSpec(), 0));
  auto leg1 = openBus(busSpec(baseSpec(), 1));
  auto leg1_peer = openBus(busSpec(baseSpec(), 1));
  ASSERT_TRUE(leg0->send(frame(0x1, {0})));
  ASSERT_TRUE(leg1_peer->send(frame(0x2, {0})));
  CanFrame got;
  ASSERT_TRUE(leg1->receive(got, in(2.0)));
  EXPECT_EQ(got.id, 0x2u);
  EXPECT_FALSE(leg1->receive(got, in(0.1)));
}

TEST(CanTransport, ReceiveWaitsUntilTheDeadlineAndNoLonger) {
  auto a = openBus(busSpec(baseSpec(), 0));
  CanFrame got;
  const std::int64_t t0 = monotonicNs();
  EXPECT_FALSE(a->receive(got, t0 + 50000000));
  const std::int64_t waited = monotonicNs() - t0;
  EXPECT_GE(waited, 50000000);
  EXPECT_LT(waited, 5000000000);     // a sanity bound only; latency is bench_can's business
  EXPECT_FALSE(a->receive(got, 0));  // a past deadline polls once
  EXPECT_EQ(a->drain([](const CanFrame&) {}), 0);
}

// A stub MIT driver in another process answers every command; each reply carries the command.
TEST(CanTransport, RoundTripsWithADriverInAnotherProcess) {
  const std::string spec = busSpec(baseSpec(), 2);
  test::ChildProcess node({test::helperPath("can_echo_node"), spec, "--model", "ak80-9", "--seconds", "60"});
  ASSERT_EQ(node.readLine().rfind("ready", 0), 0u);
  auto bus = openBus(spec);
  const mit::ActuatorRanges& r = *mit::findActuator("ak80-9");
  CanFrame cmd, got;
  bus->send(mit::specialFrame(mit::Special::kEnterMotorMode, 3));
  ASSERT_TRUE(bus->receive(got, in(5.0)));
  EXPECT_EQ(got.id, 0u);
  EXPECT_EQ(got.data[0], 3);
  int answered = 0;
  for (int k = 0; k < 500; ++k) {
    const mit::Command c{-3.0 + 0.01 * k, 1.5, 20.0, 0.5, -2.0 + 0.005 * k};
    ASSERT_EQ(mit::encodeCommand(c, r, 1 + k % 3, cmd), mit::EncodeStatus::kOk);
    ASSERT_TRUE(bus->send(cmd));
    if (!bus->receive(got, in(5.0))) continue;
    const auto reply = mit::decodeReply(got, r);
    ASSERT_TRUE(reply);
    EXPECT_EQ(reply->motor_id, 1 + k % 3);
    EXPECT_NEAR(reply->p, c.p_des, 2 * mit::halfStep(r.p, 16));
    EXPECT_NEAR(reply->v, c.v_des, 2 * mit::halfStep(r.v, 12));
    EXPECT_NEAR(reply->t, c.t_ff, 2 * mit::halfStep(r.t, 12));
    ++answered;
  }
  EXPECT_EQ(answered, 500);
  EXPECT_EQ(node.stop(), 0);
}

// --- The userspace bus only. ---

TEST(UdpBus, ForeignMalformedDatagramsAreCountedAndSkipped) {
  if (!isUdp()) GTEST_SKIP() << "userspace bus only";
  const std::string spec = busSpec(baseSpec(), 3);
  auto bus = openBus(spec);
  auto peer = openBus(spec);
  const int s = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(std::stoi(spec.substr(spec.rfind(':') + 1))));
  inet_pton(AF_INET, "239.74.163.2", &to.sin_addr);
  const char junk[] = "\x8b\xa9timestamp not msgpack";
  ASSERT_GT(sendto(s, junk, sizeof junk, 0, reinterpret_cast<sockaddr*>(&to), sizeof to), 0);
  close(s);
  ASSERT_TRUE(peer->send(frame(0x42, {1})));
  CanFrame got;
  ASSERT_TRUE(bus->receive(got, in(2.0)));
  EXPECT_EQ(got.id, 0x42u);
  EXPECT_EQ(bus->stats().malformed, 1u);
}

// The kernel picks a bus's send port from the ephemeral range, where the buses' own ports are:
// a bus opened later on that very port must still come up, and carry its traffic to its peers
// and not into the other bus's send socket.
TEST(UdpBus, ABusOnAnotherBussSendPortStillWorks) {
  if (!isUdp()) GTEST_SKIP() << "userspace bus only";
  UdpBusOptions o;
  o.group = "239.74.163.2";
  o.port = 43990;
  UdpMulticastBus first(o);
  UdpBusOptions on_its_port = o;
  on_its_port.group = "239.74.163.3";
  on_its_port.port = first.sendPort();
  std::unique_ptr<UdpMulticastBus> a, b;
  ASSERT_NO_THROW(a = std::make_unique<UdpMulticastBus>(on_its_port));
  ASSERT_NO_THROW(b = std::make_unique<UdpMulticastBus>(on_its_port));
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(a->send(frame(0x10 + static_cast<std::uint32_t>(i % 8), {1})));
  CanFrame got;
  int n = 0;
  while (b->receive(got, in(0.2))) ++n;
  EXPECT_EQ(n, 50);
  // The first bus's send socket took none of it: its own wire still works, nothing queued.
  UdpMulticastBus peer(o);
  ASSERT_TRUE(peer.send(frame(0x7, {2})));
  ASSERT_TRUE(first.receive(got, in(2.0)));
  EXPECT_EQ(got.id, 0x7u);
  int queued = -1;
  ASSERT_EQ(ioctl(first.sendFd(), FIONREAD, &queued), 0);
  EXPECT_EQ(queued, 0);
}

TEST(UdpBus, BadSpecsGiveOneClearError) {
  if (!isUdp()) GTEST_SKIP() << "userspace bus only";
  EXPECT_THROW(openBus("udp:10.1.2.3:43113"), BusError);
  EXPECT_THROW(openBus("udp:239.74.163.2:99999"), BusError);
  try {
    openBus("udp:not-an-address");
    FAIL();
  } catch (const BusError& e) {
    EXPECT_NE(std::string(e.what()).find("not an IPv4 multicast address"), std::string::npos) << e.what();
  }
}

// --- SocketCAN only. ---

// Where the kernel has no AF_CAN (this project's build machines), one error says what to do.
TEST(SocketCan, NoKernelSupportIsOneClearError) {
  if (SocketCanBus::kernelHasCan()) GTEST_SKIP() << "this kernel has SocketCAN";
  try {
    SocketCanBus bus("vcan0");
    FAIL();
  } catch (const BusError& e) {
    EXPECT_NE(std::string(e.what()).find("this kernel has no SocketCAN"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--bus udp"), std::string::npos) << e.what();
  }
}

TEST(SocketCan, MissingInterfaceSaysHowToCreateOne) {
  if (isUdp()) GTEST_SKIP() << "SocketCAN only";
  try {
    SocketCanBus bus("vcan97");
    FAIL();
  } catch (const BusError& e) {
    EXPECT_NE(std::string(e.what()).find("vcan97: no such CAN interface"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tools/vcan-up"), std::string::npos) << e.what();
  }
}

// Every frame a sender got out is either read by the slow receiver or counted as a kernel drop.
TEST(SocketCan, KernelDropsAreCountedExactly) {
  if (isUdp()) GTEST_SKIP() << "SocketCAN only";
  SocketCanBus tx(busSpec(baseSpec(), 1));
  SocketCanBus rx(busSpec(baseSpec(), 1));
  int rcvbuf = 4096;  // a small queue, so that it overflows
  setsockopt(rx.fd(), SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  for (int k = 0; k < 3000; ++k) tx.send(frame(0x10, {static_cast<std::uint8_t>(k)}));
  const std::uint64_t sent = tx.stats().tx;
  EXPECT_EQ(sent + tx.stats().tx_dropped, 3000u);  // a full queue is a counted drop, not a retry
  CanFrame got;
  std::uint64_t read = 0;
  while (rx.receive(got, in(0.2))) ++read;
  // The drop count rides on the next frame read; one more frame brings the last drops in.
  tx.send(frame(0x11, {0}));
  if (rx.receive(got, in(1.0))) ++read;
  EXPECT_GT(rx.stats().rx_dropped, 0u);
  EXPECT_EQ(read + rx.stats().rx_dropped, sent + 1);
}

// Error frames, injected with a raw socket, drive the bus state and never reach the caller.
TEST(SocketCan, ErrorFramesSetTheBusState) {
  if (isUdp()) GTEST_SKIP() << "SocketCAN only";
  const std::string name = busSpec(baseSpec(), 0);
  SocketCanBus bus(name);
  const int raw = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(name.c_str()));
  ASSERT_EQ(bind(raw, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  auto inject = [&](std::uint32_t cls, std::uint8_t ctrl) {
    can_frame e{};
    e.can_id = CAN_ERR_FLAG | cls;
    e.can_dlc = 8;
    e.data[1] = ctrl;
    return write(raw, &e, sizeof e) == static_cast<ssize_t>(sizeof e);
  };
  if (!inject(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE)) {
    close(raw);
    GTEST_SKIP() << "this kernel does not let userspace send error frames";
  }
  CanFrame got;
  EXPECT_FALSE(bus.receive(got, in(0.2)));
  EXPECT_EQ(bus.state(), BusState::kErrorPassive);
  inject(CAN_ERR_BUSOFF, 0);
  EXPECT_FALSE(bus.receive(got, in(0.2)));
  EXPECT_EQ(bus.state(), BusState::kBusOff);
  EXPECT_EQ(bus.stats().bus_off, 1u);
  inject(CAN_ERR_RESTARTED, 0);
  EXPECT_FALSE(bus.receive(got, in(0.2)));
  EXPECT_EQ(bus.state(), BusState::kActive);
  EXPECT_EQ(bus.stats().errors, 3u);
  EXPECT_EQ(bus.stats().rx, 0u);
  close(raw);
}

}  // namespace
}  // namespace pronk::can
