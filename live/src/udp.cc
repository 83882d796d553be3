// POSIX UDP sockets behind heliguard::live::UdpSocket.
#include <heliguard/live/udp.h>

#include <arpa/inet.h>
#include <cerrno>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdexcept>
#include <sys/socket.h>
#include <system_error>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <string>
#include <utility>

namespace heliguard::live {
namespace {

sockaddr_in ToSockaddr(const Endpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(e.address);
  a.sin_port = htons(e.port);
  return a;
}

Endpoint FromSockaddr(const sockaddr_in& a) { return {ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)}; }

// Throws the error of the call just made (errno, read before anything else can change it).
[[noreturn]] void Fail(const char* what, const Endpoint& e) {
  const int error = errno;
  throw std::system_error(error, std::generic_category(), std::string("UDP ") + what + " " + e.ToString());
}

bool WouldBlock(int error) { return error == EAGAIN || error == EWOULDBLOCK || error == EINTR; }

}  // namespace

Endpoint Endpoint::Parse(std::string_view text) {
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("endpoint '" + std::string(text) + "': " + why + " (expected A.B.C.D:PORT)");
  };
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos) throw bad("no ':PORT'");
  const std::string host(text.substr(0, colon));
  in_addr address{};
  if (inet_pton(AF_INET, host.c_str(), &address) != 1) throw bad("'" + host + "' is not an IPv4 address");
  const std::string_view port_text = text.substr(colon + 1);
  unsigned port = 0;
  const auto [end, error] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (port_text.empty() || error != std::errc() || end != port_text.data() + port_text.size() || port > 65535) {
    throw bad("port '" + std::string(port_text) + "' is not a number from 0 to 65535");
  }
  return {ntohl(address.s_addr), static_cast<std::uint16_t>(port)};
}

std::string Endpoint::ToString() const {
  return std::to_string(address >> 24) + "." + std::to_string((address >> 16) & 0xFF) + "." +
         std::to_string((address >> 8) & 0xFF) + "." + std::to_string(address & 0xFF) + ":" + std::to_string(port);
}

UdpSocket UdpSocket::Bind(const Endpoint& local, bool broadcast) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) Fail("socket for", local);
  UdpSocket s(fd);  // closes fd if a step below throws
  const int on = 1;
  if (broadcast) {
    if (::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on) != 0) Fail("SO_REUSEADDR on", local);
    if (::setsockopt(fd, SOL_SOCKET, SO_BROADCAST, &on, sizeof on) != 0) Fail("SO_BROADCAST on", local);
  }
  const sockaddr_in a = ToSockaddr(local);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) Fail("bind to", local);
  return s;
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), receive_errors_(other.receive_errors_), send_errors_(other.send_errors_) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    receive_errors_ = other.receive_errors_;
    send_errors_ = other.send_errors_;
  }
  return *this;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

Endpoint UdpSocket::local() const {
  sockaddr_in a{};
  socklen_t n = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n) != 0) Fail("getsockname of", Endpoint{});
  return FromSockaddr(a);
}

std::optional<UdpSocket::Received> UdpSocket::Receive(std::span<std::uint8_t> buffer) {
  sockaddr_in from{};
  socklen_t n = sizeof from;
  // MSG_TRUNC: the datagram's real length is returned even when the buffer is shorter (Linux).
  const ssize_t got =
      ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &n);
  if (got < 0) {
    if (!WouldBlock(errno)) ++receive_errors_;
    return std::nullopt;
  }
  const auto size = static_cast<std::size_t>(got);
  return Received{std::min(size, buffer.size()), size > buffer.size(), FromSockaddr(from)};
}

bool UdpSocket::SendTo(std::span<const std::uint8_t> bytes, const Endpoint& to) {
  const sockaddr_in a = ToSockaddr(to);
  const ssize_t sent = ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  if (sent != static_cast<ssize_t>(bytes.size())) {
    ++send_errors_;
    return false;
  }
  return true;
}

int WaitReadable(std::span<UdpSocket* const> sockets, std::chrono::milliseconds timeout, std::span<bool> ready) {
  constexpr std::size_t kMax = 16;
  if (sockets.size() > kMax || ready.size() != sockets.size()) {
    throw std::invalid_argument("WaitReadable: " + std::to_string(sockets.size()) + " sockets and " +
                                std::to_string(ready.size()) + " flags (at most 16, as many flags as sockets)");
  }
  std::array<pollfd, kMax> fds{};
  for (std::size_t i = 0; i < sockets.size(); ++i) fds[i] = {sockets[i]->descriptor(), POLLIN, 0};
  const int millis = static_cast<int>(std::max<std::chrono::milliseconds::rep>(0, timeout.count()));
  const int n = ::poll(fds.data(), static_cast<nfds_t>(sockets.size()), millis);
  int readable = 0;
  for (std::size_t i = 0; i < sockets.size(); ++i) {
    ready[i] = n > 0 && (fds[i].revents & (POLLIN | POLLERR)) != 0;
    readable += ready[i] ? 1 : 0;
  }
  return readable;
}

}  // namespace heliguard::live
