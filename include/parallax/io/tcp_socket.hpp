/// @file
/// A POSIX TCP stream (IPv4 and IPv6) for protocols that run over TCP, as b-CAP may: RAII,
/// non-blocking with `poll` timeouts, sending and receiving exactly the caller's byte counts
/// into the caller's buffers. `connect` and `TcpListener::bind` throw `std::runtime_error`
/// with the errno text and the address; `send_all`, `receive_exact` and `accept` are
/// noexcept and allocation-free, and report an `IoStatus`. A peer that closes the connection
/// makes the next receive `IoStatus::error` with `last_errno()` = ECONNRESET.
#pragma once

#include <netinet/tcp.h>

#include <chrono>
#include <optional>

#include "parallax/io/udp_socket.hpp"

namespace parallax::io {

class TcpStream {
 public:
  TcpStream() = default;
  TcpStream(TcpStream&& o) noexcept : fd_(o.fd_), err_(o.err_), peer_(std::move(o.peer_)) {
    o.fd_ = -1;
  }
  TcpStream& operator=(TcpStream&& o) noexcept {
    if (this != &o) {
      close();
      fd_ = o.fd_;
      err_ = o.err_;
      peer_ = std::move(o.peer_);
      o.fd_ = -1;
    }
    return *this;
  }
  TcpStream(const TcpStream&) = delete;
  TcpStream& operator=(const TcpStream&) = delete;
  ~TcpStream() { close(); }

  /// Connected to `host:port` within `timeout_ms`. Throws `std::runtime_error` naming the
  /// address and the reason (refused, unreachable, timed out).
  static TcpStream connect(const std::string& host, std::uint16_t port, int timeout_ms = 2000) {
    const Endpoint e = Endpoint::resolve(host, port);
    TcpStream s;
    s.peer_ = Endpoint::describe(host, port);
    s.fd_ = ::socket(e.family(), SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, IPPROTO_TCP);
    if (s.fd_ < 0) s.fail("create a TCP socket for " + s.peer_);
    if (::connect(s.fd_, reinterpret_cast<const sockaddr*>(&e.address), e.length) != 0) {
      if (errno != EINPROGRESS) s.fail("connect to " + s.peer_);
      pollfd p{s.fd_, POLLOUT, 0};
      const int rc = ::poll(&p, 1, timeout_ms);
      if (rc == 0) {
        errno = ETIMEDOUT;
        s.fail("connect to " + s.peer_ + " (no answer in " + std::to_string(timeout_ms) + " ms)");
      }
      int err = 0;
      socklen_t len = sizeof err;
      (void)getsockopt(s.fd_, SOL_SOCKET, SO_ERROR, &err, &len);
      if (rc < 0 || err != 0) {
        errno = rc < 0 ? errno : err;
        s.fail("connect to " + s.peer_);
      }
    }
    s.no_delay();
    return s;
  }

  bool is_open() const noexcept { return fd_ >= 0; }
  int last_errno() const noexcept { return err_; }
  /// "host:port" of the other end, for messages.
  const std::string& peer() const noexcept { return peer_; }

  /// Sends all `n` bytes within `timeout_ms` in total.
  IoStatus send_all(const std::uint8_t* p, std::size_t n, int timeout_ms) noexcept {
    const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
    std::size_t done = 0;
    while (done < n) {
      const ssize_t k = ::send(fd_, p + done, n - done, MSG_NOSIGNAL);
      if (k > 0) {
        done += static_cast<std::size_t>(k);
        continue;
      }
      if (k < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
        err_ = errno;
        return IoStatus::error;
      }
      const IoStatus w = wait(POLLOUT, deadline);
      if (w != IoStatus::ok) return w;
    }
    return IoStatus::ok;
  }

  /// Receives exactly `n` bytes within `timeout_ms` in total. A timeout may leave part of
  /// them read: the stream is then out of step, and the caller should close it.
  IoStatus receive_exact(std::uint8_t* p, std::size_t n, int timeout_ms) noexcept {
    const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
    std::size_t done = 0;
    while (done < n) {
      const ssize_t k = ::recv(fd_, p + done, n - done, 0);
      if (k > 0) {
        done += static_cast<std::size_t>(k);
        continue;
      }
      if (k == 0) {  // the peer closed the connection
        err_ = ECONNRESET;
        return IoStatus::error;
      }
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
        err_ = errno;
        return IoStatus::error;
      }
      const IoStatus w = wait(POLLIN, deadline);
      if (w != IoStatus::ok) return w;
    }
    return IoStatus::ok;
  }

  void close() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  friend class TcpListener;
  using Clock = std::chrono::steady_clock;

  IoStatus wait(short events, Clock::time_point deadline) noexcept {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left < 0) return IoStatus::timeout;
    pollfd p{fd_, events, 0};
    const int rc = ::poll(&p, 1, static_cast<int>(left) + 1);
    if (rc == 0) return IoStatus::timeout;
    if (rc < 0) {
      if (errno == EINTR) return IoStatus::ok;  // try again
      err_ = errno;
      return IoStatus::error;
    }
    return IoStatus::ok;
  }
  void no_delay() noexcept {
    const int on = 1;  // small request / reply packets: no Nagle delay
    (void)setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
  }
  [[noreturn]] void fail(const std::string& what) {
    const int e = errno;
    close();
    throw std::runtime_error("parallax::io: cannot " + what + ": " + std::strerror(e));
  }

  int fd_ = -1;
  int err_ = 0;
  std::string peer_;
};

/// A listening TCP socket that hands out one `TcpStream` per accepted connection.
class TcpListener {
 public:
  /// Listening on `host:port` (port 0: any free port, see `local_port`). Throws
  /// `std::runtime_error` with the errno text and the address.
  static TcpListener bind(const std::string& host, std::uint16_t port) {
    const Endpoint e = Endpoint::resolve(host, port, true);
    TcpListener l;
    l.where_ = Endpoint::describe(host, port);
    l.fd_ = ::socket(e.family(), SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, IPPROTO_TCP);
    if (l.fd_ < 0) l.fail("create a TCP socket for " + l.where_);
    const int on = 1;
    (void)setsockopt(l.fd_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
    if (::bind(l.fd_, reinterpret_cast<const sockaddr*>(&e.address), e.length) != 0)
      l.fail("bind to " + l.where_);
    if (::listen(l.fd_, 4) != 0) l.fail("listen on " + l.where_);
    return l;
  }

  TcpListener() = default;
  TcpListener(TcpListener&& o) noexcept : fd_(o.fd_), where_(std::move(o.where_)) { o.fd_ = -1; }
  TcpListener& operator=(TcpListener&& o) noexcept {
    if (this != &o) {
      if (fd_ >= 0) ::close(fd_);
      fd_ = o.fd_;
      where_ = std::move(o.where_);
      o.fd_ = -1;
    }
    return *this;
  }
  TcpListener(const TcpListener&) = delete;
  TcpListener& operator=(const TcpListener&) = delete;
  ~TcpListener() {
    if (fd_ >= 0) ::close(fd_);
  }

  /// The port it listens on (the one the system chose for port 0).
  std::uint16_t local_port() const noexcept {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    if (getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return 0;
    Endpoint e;
    e.address = a;
    e.length = len;
    return e.port();
  }

  /// The next connection within `timeout_ms`, or none.
  std::optional<TcpStream> accept(int timeout_ms) noexcept {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return std::nullopt;
    const int fd = ::accept4(fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return std::nullopt;
    TcpStream s;
    s.fd_ = fd;
    s.no_delay();
    return std::optional<TcpStream>(std::move(s));
  }

 private:
  [[noreturn]] void fail(const std::string& what) {
    const int e = errno;
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("parallax::io: cannot " + what + ": " + std::strerror(e));
  }

  int fd_ = -1;
  std::string where_;
};

}  // namespace parallax::io
