// UDP on loopback only: endpoints parsed with clear errors, datagrams in and out of caller
// buffers without blocking, a datagram longer than the buffer reported as truncated, a held port
// refused, and the wait for a readable socket bounded by its timeout.
#include <heliguard/live/udp.h>

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace heliguard::live {
namespace {

using namespace std::chrono_literals;

TEST(EndpointTest, ParsesAddressAndPortAndNamesWhatIsWrong) {
  EXPECT_EQ(Endpoint::Parse("127.0.0.1:14550"), (Endpoint{0x7F000001u, 14550}));
  EXPECT_EQ(Endpoint::Parse("0.0.0.0:4000"), (Endpoint{0u, 4000}));
  EXPECT_EQ(Endpoint::Parse("192.168.10.255:0").ToString(), "192.168.10.255:0");
  for (const char* bad : {"127.0.0.1", "localhost:14550", "127.0.0.1:", "127.0.0.1:65536", "127.0.0.1:-1",
                          "127.0.0.1:14x", "300.0.0.1:1", ":14550"}) {
    try {
      Endpoint::Parse(bad);
      ADD_FAILURE() << bad << " parsed";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(UdpSocketTest, DatagramsGoBothWaysOnLoopbackWithoutBlocking) {
  UdpSocket a = UdpSocket::Bind(Endpoint::Loopback(0));
  UdpSocket b = UdpSocket::Bind(Endpoint::Loopback(0));
  ASSERT_NE(a.local().port, 0);
  ASSERT_NE(a.local().port, b.local().port);
  std::array<std::uint8_t, 512> buffer{};
  EXPECT_FALSE(b.Receive(buffer).has_value());  // nothing waiting: returns at once

  // 200 datagrams of different sizes, received whole and in order (loopback drops nothing at
  // this rate: the socket buffer holds them all).
  for (int i = 0; i < 200; ++i) {
    std::vector<std::uint8_t> d(static_cast<std::size_t>(1 + i % 280), static_cast<std::uint8_t>(i));
    ASSERT_TRUE(a.SendTo(d, b.local()));
  }
  for (int i = 0; i < 200; ++i) {
    std::array<UdpSocket*, 1> sockets{&b};
    std::array<bool, 1> ready{};
    ASSERT_EQ(WaitReadable(sockets, 1000ms, ready), 1);
    const std::optional<UdpSocket::Received> r = b.Receive(buffer);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->size, static_cast<std::size_t>(1 + i % 280));
    EXPECT_FALSE(r->truncated);
    EXPECT_EQ(buffer[0], static_cast<std::uint8_t>(i));
    EXPECT_EQ(r->from, a.local());
  }
  EXPECT_FALSE(b.Receive(buffer).has_value());

  // The answer goes back to where the datagram came from.
  const std::array<std::uint8_t, 3> reply{1, 2, 3};
  ASSERT_TRUE(b.SendTo(reply, a.local()));
  std::array<UdpSocket*, 2> both{&a, &b};
  std::array<bool, 2> ready{};
  EXPECT_EQ(WaitReadable(both, 1000ms, ready), 1);
  EXPECT_TRUE(ready[0]);
  EXPECT_FALSE(ready[1]);
  EXPECT_EQ(a.Receive(buffer)->size, 3u);
}

TEST(UdpSocketTest, ADatagramLongerThanTheBufferIsReportedTruncated) {
  UdpSocket a = UdpSocket::Bind(Endpoint::Loopback(0));
  UdpSocket b = UdpSocket::Bind(Endpoint::Loopback(0));
  const std::vector<std::uint8_t> big(600, 0x5A);
  ASSERT_TRUE(a.SendTo(big, b.local()));
  std::array<UdpSocket*, 1> sockets{&b};
  std::array<bool, 1> ready{};
  ASSERT_EQ(WaitReadable(sockets, 1000ms, ready), 1);
  std::array<std::uint8_t, 100> small{};
  const std::optional<UdpSocket::Received> r = b.Receive(small);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->size, 100u);
  EXPECT_TRUE(r->truncated);
  EXPECT_EQ(small[99], 0x5A);
  EXPECT_FALSE(b.Receive(small).has_value());  // the rest of it is gone, not a second datagram
}

TEST(UdpSocketTest, AHeldPortIsRefusedWithTheEndpointNamed) {
  UdpSocket a = UdpSocket::Bind(Endpoint::Loopback(0));
  const Endpoint held = a.local();
  try {
    UdpSocket::Bind(held);
    ADD_FAILURE() << "bound twice";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code(), std::errc::address_in_use);
    EXPECT_NE(std::string(e.what()).find(held.ToString()), std::string::npos) << e.what();
  }
  // A moved-from socket is empty; the moved-to one still holds the port.
  UdpSocket moved = std::move(a);
  EXPECT_EQ(moved.local(), held);
  EXPECT_THROW(UdpSocket::Bind(held), std::system_error);
}

TEST(UdpSocketTest, TheWaitEndsAtItsTimeoutWhenNothingComes) {
  UdpSocket a = UdpSocket::Bind(Endpoint::Loopback(0));
  std::array<UdpSocket*, 1> sockets{&a};
  std::array<bool, 1> ready{true};
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(WaitReadable(sockets, 50ms, ready), 0);
  EXPECT_FALSE(ready[0]);
  EXPECT_GE(std::chrono::steady_clock::now() - start, 45ms);  // poll's clock may round down by a tick
  std::array<bool, 2> wrong{};
  EXPECT_THROW(WaitReadable(sockets, 0ms, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::live
