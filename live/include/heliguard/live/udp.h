// UDP endpoints and sockets for a live link (ADS-B In from a receiver, MAVLink to and from an
// autopilot): IPv4, non-blocking, datagrams into and out of buffers the caller owns.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace heliguard::live {

/// An IPv4 address and port, in host byte order.
struct Endpoint {
  std::uint32_t address = 0;  ///< 0: any (when binding)
  std::uint16_t port = 0;     ///< 0: any free port (when binding)

  /// "A.B.C.D:PORT" (PORT 0..65535). Throws std::invalid_argument naming the text and what is wrong.
  static Endpoint Parse(std::string_view text);
  static Endpoint Loopback(std::uint16_t port) { return {0x7F000001u, port}; }
  std::string ToString() const;
  bool operator==(const Endpoint&) const = default;
};

/// One UDP socket, bound, non-blocking. Move-only; closes its descriptor when destroyed.
class UdpSocket {
 public:
  /// Binds to `local` (address 0 for every interface, port 0 for any free port), alone: a port
  /// another socket holds is an error. With `broadcast` it sends to and receives broadcast
  /// addresses and shares the port with other listeners (SO_REUSEADDR), as a receiver's
  /// broadcast (a Stratux or a ping sends GDL90 to port 4000) is heard by every application.
  /// Throws std::system_error naming the endpoint.
  static UdpSocket Bind(const Endpoint& local, bool broadcast = false);
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket();

  /// The address and port the socket is bound to (the port chosen when it was 0).
  Endpoint local() const;

  struct Received {
    std::size_t size = 0;    ///< bytes written into the buffer
    bool truncated = false;  ///< the datagram was longer than the buffer (the rest is lost)
    Endpoint from;
  };
  /// The next waiting datagram, into `buffer`; empty when none is waiting (never blocks). A
  /// receive error other than "nothing waiting" (an ICMP port-unreachable reported on a later
  /// call, say) is returned as empty and counted in receive_errors().
  std::optional<Received> Receive(std::span<std::uint8_t> buffer);
  /// Sends one datagram; false (counted in send_errors()) when the kernel would block or
  /// refuses it. Never blocks.
  bool SendTo(std::span<const std::uint8_t> bytes, const Endpoint& to);

  long receive_errors() const { return receive_errors_; }
  long send_errors() const { return send_errors_; }
  int descriptor() const { return fd_; }

 private:
  explicit UdpSocket(int fd) : fd_(fd) {}
  int fd_ = -1;
  long receive_errors_ = 0;
  long send_errors_ = 0;
};

/// Waits until any of `sockets` has a datagram waiting or `timeout` has passed (a signal ends the
/// wait early too); sets ready[i] for each readable socket and returns how many are. At most 16
/// sockets (std::invalid_argument beyond, or when the spans differ in size).
int WaitReadable(std::span<UdpSocket* const> sockets, std::chrono::milliseconds timeout, std::span<bool> ready);

}  // namespace heliguard::live
