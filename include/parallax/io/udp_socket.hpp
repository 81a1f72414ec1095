/// @file
/// A POSIX UDP socket, IPv4 and IPv6: RAII, bound (to receive) or connected (to send),
/// non-blocking, with `poll` timeouts, sending from and receiving into the caller's buffers —
/// no allocation per packet. Setting up (resolving, binding, connecting) throws
/// `std::runtime_error` with the errno text and the address; sending and receiving are
/// `noexcept` and return an `IoStatus`. POSIX only (Linux, macOS).
#pragma once

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace parallax::io {

/// The outcome of a send or a receive.
enum class IoStatus : std::uint8_t {
  ok = 0,
  timeout,    ///< nothing arrived (receive) or the socket was not writable (send) in time
  truncated,  ///< a datagram larger than the caller's buffer: its tail was lost, reject it
  error,      ///< the system call failed (`last_errno()` tells why)
};

constexpr const char* to_string(IoStatus s) noexcept {
  switch (s) {
    case IoStatus::ok:
      return "ok";
    case IoStatus::timeout:
      return "timeout";
    case IoStatus::truncated:
      return "truncated";
    case IoStatus::error:
      return "error";
  }
  return "unknown";
}

/// A resolved socket address (IPv4 or IPv6), held by value.
struct Endpoint {
  sockaddr_storage address{};
  socklen_t length = 0;

  /// Resolves a numeric or named host ("127.0.0.1", "::1", "localhost") and a port; throws
  /// `std::runtime_error` naming both when it cannot. `passive` (for binding) makes an empty
  /// host mean every local address.
  static Endpoint resolve(const std::string& host, std::uint16_t port, bool passive = false) {
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_DGRAM;
    hints.ai_protocol = IPPROTO_UDP;
    hints.ai_flags = passive ? AI_PASSIVE : 0;
    addrinfo* result = nullptr;
    const std::string service = std::to_string(port);
    const int rc =
        getaddrinfo(host.empty() ? nullptr : host.c_str(), service.c_str(), &hints, &result);
    if (rc != 0 || result == nullptr)
      throw std::runtime_error("parallax::io: cannot resolve " + describe(host, port) + ": " +
                               gai_strerror(rc));
    Endpoint e;
    std::memcpy(&e.address, result->ai_addr, result->ai_addrlen);
    e.length = static_cast<socklen_t>(result->ai_addrlen);
    freeaddrinfo(result);
    return e;
  }

  int family() const noexcept { return address.ss_family; }

  std::uint16_t port() const noexcept {
    if (family() == AF_INET) return ntohs(reinterpret_cast<const sockaddr_in&>(address).sin_port);
    if (family() == AF_INET6)
      return ntohs(reinterpret_cast<const sockaddr_in6&>(address).sin6_port);
    return 0;
  }

  /// "127.0.0.1:5000" or "[::1]:5000".
  std::string to_string() const {
    char text[INET6_ADDRSTRLEN] = "?";
    if (family() == AF_INET)
      inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in&>(address).sin_addr, text,
                sizeof text);
    else if (family() == AF_INET6)
      inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6&>(address).sin6_addr, text,
                sizeof text);
    return family() == AF_INET6 ? "[" + std::string(text) + "]:" + std::to_string(port())
                                : std::string(text) + ":" + std::to_string(port());
  }

  static std::string describe(const std::string& host, std::uint16_t port) {
    return (host.find(':') != std::string::npos ? "[" + host + "]" : host) + ":" +
           std::to_string(port);
  }
};

/// A non-blocking UDP socket. Move-only; closes on destruction.
class UdpSocket {
 public:
  /// Bound to `host:port` to receive (port 0: any free port, see `local_port`). Throws
  /// `std::runtime_error` with the errno text and the address.
  static UdpSocket bind(const std::string& host, std::uint16_t port) {
    const Endpoint e = Endpoint::resolve(host, port, true);
    UdpSocket s(e.family(), Endpoint::describe(host, port));
    const int on = 1;
    (void)setsockopt(s.fd_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
    if (::bind(s.fd_, reinterpret_cast<const sockaddr*>(&e.address), e.length) != 0)
      s.fail("bind to " + Endpoint::describe(host, port));
    return s;
  }

  /// Connected to `host:port` to send (and to receive its replies only). Throws like `bind`.
  static UdpSocket connect(const std::string& host, std::uint16_t port) {
    const Endpoint e = Endpoint::resolve(host, port);
    UdpSocket s(e.family(), Endpoint::describe(host, port));
    if (::connect(s.fd_, reinterpret_cast<const sockaddr*>(&e.address), e.length) != 0)
      s.fail("connect to " + Endpoint::describe(host, port));
    return s;
  }

  /// No socket: every send and receive fails with `error` (EBADF). For a writer whose caller
  /// sends the positions itself (the b-CAP session).
  UdpSocket() noexcept = default;
  UdpSocket(UdpSocket&& o) noexcept : fd_(o.fd_), errno_(o.errno_) { o.fd_ = -1; }
  UdpSocket& operator=(UdpSocket&& o) noexcept {
    if (this != &o) {
      close();
      fd_ = o.fd_;
      errno_ = o.errno_;
      o.fd_ = -1;
    }
    return *this;
  }
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket() { close(); }

  int fd() const noexcept { return fd_; }
  /// errno of the last failed send or receive.
  int last_errno() const noexcept { return errno_; }

  /// The local port (after binding to port 0, the one the system chose).
  std::uint16_t local_port() const noexcept {
    Endpoint e;
    e.length = sizeof e.address;
    if (getsockname(fd_, reinterpret_cast<sockaddr*>(&e.address), &e.length) != 0) return 0;
    return e.port();
  }

  /// Sends one datagram on a connected socket, waiting at most `timeout_ms` for room.
  IoStatus send(const std::uint8_t* data, std::size_t size, int timeout_ms = 0) noexcept {
    return send_impl(data, size, nullptr, timeout_ms);
  }

  /// Sends one datagram to `to`.
  IoStatus send_to(const Endpoint& to, const std::uint8_t* data, std::size_t size,
                   int timeout_ms = 0) noexcept {
    return send_impl(data, size, &to, timeout_ms);
  }

  /// Receives one datagram into `buffer` (capacity `capacity`), waiting at most `timeout_ms`
  /// (0: do not wait, < 0: forever). `*size` gets its length; `from` (optional) its sender.
  /// A datagram longer than `capacity` is consumed and reported `truncated`.
  IoStatus receive(std::uint8_t* buffer, std::size_t capacity, std::size_t* size, int timeout_ms,
                   Endpoint* from = nullptr) noexcept {
    *size = 0;
    for (;;) {
      sockaddr_storage addr{};
      socklen_t len = sizeof addr;
      const ssize_t n =
          ::recvfrom(fd_, buffer, capacity, MSG_TRUNC, reinterpret_cast<sockaddr*>(&addr), &len);
      if (n >= 0) {
        if (from) {
          std::memcpy(&from->address, &addr, sizeof addr);
          from->length = len;
        }
        if (static_cast<std::size_t>(n) > capacity) {
          *size = capacity;
          return IoStatus::truncated;
        }
        *size = static_cast<std::size_t>(n);
        return IoStatus::ok;
      }
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) return failed();
      const IoStatus w = wait(POLLIN, timeout_ms);
      if (w != IoStatus::ok) return w;
      timeout_ms = 0;  // readable now: one more try without waiting
    }
  }

 private:
  UdpSocket(int family, const std::string& what) {
    fd_ = ::socket(family, SOCK_DGRAM, IPPROTO_UDP);
    if (fd_ < 0) fail("socket for " + what);
    const int flags = fcntl(fd_, F_GETFL, 0);
    if (flags < 0 || fcntl(fd_, F_SETFL, flags | O_NONBLOCK) != 0)
      fail("non-blocking mode for " + what);
  }

  [[noreturn]] void fail(const std::string& what) {
    const int e = errno;
    close();
    throw std::runtime_error("parallax::io: " + what + ": " + std::strerror(e));
  }

  void close() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  IoStatus failed() noexcept {
    errno_ = errno;
    return IoStatus::error;
  }

  IoStatus wait(short events, int timeout_ms) noexcept {
    pollfd p{fd_, events, 0};
    for (;;) {
      const int rc = ::poll(&p, 1, timeout_ms);
      if (rc > 0) return IoStatus::ok;  // readable/writable, or an error the next call reports
      if (rc == 0) return IoStatus::timeout;
      if (errno != EINTR) return failed();
    }
  }

  IoStatus send_impl(const std::uint8_t* data, std::size_t size, const Endpoint* to,
                     int timeout_ms) noexcept {
    for (;;) {
      const ssize_t n = to ? ::sendto(fd_, data, size, MSG_NOSIGNAL,
                                      reinterpret_cast<const sockaddr*>(&to->address), to->length)
                           : ::send(fd_, data, size, MSG_NOSIGNAL);
      if (n >= 0) return static_cast<std::size_t>(n) == size ? IoStatus::ok : failed();
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) return failed();
      const IoStatus w = wait(POLLOUT, timeout_ms);
      if (w != IoStatus::ok) return w;
      timeout_ms = 0;
    }
  }

  int fd_ = -1;
  int errno_ = 0;
};

}  // namespace parallax::io
