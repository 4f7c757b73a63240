#include "hardware/bridge/frame_socket.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace arl::hw {
namespace {

int remainingMs(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return static_cast<int>(std::max<long long>(0, left.count()));
}

// Waits for `events` on fd until the deadline; false on timeout.
bool waitFor(int fd, short events, Clock::time_point deadline) {
  for (;;) {
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, remainingMs(deadline));
    if (r > 0) return true;
    if (r == 0) return false;
    if (errno != EINTR) {
      throw BridgeError(BridgeError::Kind::kClosed, std::string("poll: ") + std::strerror(errno));
    }
    if (Clock::now() >= deadline) return false;
  }
}

}  // namespace

FrameSocket& FrameSocket::operator=(FrameSocket&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

void FrameSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

FrameSocket FrameSocket::connect(const std::string& host, int port,
                                 std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string where = host + ":" + std::to_string(port);
  if (const int e = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found)) {
    throw BridgeError(BridgeError::Kind::kRefused, where + ": " + ::gai_strerror(e));
  }
  std::string last = "no address";
  for (addrinfo* a = found; a; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd < 0) continue;
    FrameSocket s(fd);
    if (::connect(fd, a->ai_addr, a->ai_addrlen) != 0 && errno != EINPROGRESS) {
      last = std::strerror(errno);
      continue;
    }
    if (!waitFor(fd, POLLOUT, deadline)) {
      last = "connect timed out";
      continue;
    }
    int error = 0;
    socklen_t len = sizeof(error);
    ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &len);
    if (error != 0) {
      last = std::strerror(error);
      continue;
    }
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));  // small frames, no batching
    ::freeaddrinfo(found);
    return s;
  }
  ::freeaddrinfo(found);
  throw BridgeError(BridgeError::Kind::kRefused, "cannot connect to " + where + ": " + last);
}

void FrameSocket::readExactly(char* data, std::size_t n, Clock::time_point deadline) {
  std::size_t done = 0;
  while (done < n) {
    if (!waitFor(fd_, POLLIN, deadline)) {
      throw BridgeError(BridgeError::Kind::kTimeout, "timed out waiting for the robot");
    }
    const ssize_t r = ::recv(fd_, data + done, n - done, 0);
    if (r == 0) throw BridgeError(BridgeError::Kind::kClosed, "the peer closed the connection");
    if (r < 0) {
      if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) continue;
      throw BridgeError(BridgeError::Kind::kClosed, std::string("recv: ") + std::strerror(errno));
    }
    done += static_cast<std::size_t>(r);
  }
}

void FrameSocket::writeExactly(const char* data, std::size_t n, Clock::time_point deadline) {
  std::size_t done = 0;
  while (done < n) {
    if (!waitFor(fd_, POLLOUT, deadline)) {
      throw BridgeError(BridgeError::Kind::kTimeout, "timed out sending to the robot");
    }
    const ssize_t r = ::send(fd_, data + done, n - done, MSG_NOSIGNAL);
    if (r < 0) {
      if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) continue;
      throw BridgeError(BridgeError::Kind::kClosed, std::string("send: ") + std::strerror(errno));
    }
    done += static_cast<std::size_t>(r);
  }
}

void FrameSocket::send(const pb::BridgeFrame& frame, Clock::time_point deadline) {
  if (fd_ < 0) throw BridgeError(BridgeError::Kind::kClosed, "not connected");
  std::string body;
  if (!frame.SerializeToString(&body)) {
    throw BridgeError(BridgeError::Kind::kProtocol, "cannot serialise a frame");
  }
  if (body.size() > kMaxFrameBytes) {
    throw BridgeError(BridgeError::Kind::kProtocol, "frame of " + std::to_string(body.size()) +
                                                        " bytes exceeds the protocol's maximum");
  }
  const std::uint32_t n = static_cast<std::uint32_t>(body.size());
  const char head[4] = {static_cast<char>(n >> 24), static_cast<char>(n >> 16),
                        static_cast<char>(n >> 8), static_cast<char>(n)};
  std::string wire(head, 4);
  wire += body;
  writeExactly(wire.data(), wire.size(), deadline);
}

pb::BridgeFrame FrameSocket::receive(Clock::time_point deadline) {
  if (fd_ < 0) throw BridgeError(BridgeError::Kind::kClosed, "not connected");
  unsigned char head[4];
  readExactly(reinterpret_cast<char*>(head), 4, deadline);
  const std::uint32_t n = (std::uint32_t{head[0]} << 24) | (std::uint32_t{head[1]} << 16) |
                          (std::uint32_t{head[2]} << 8) | std::uint32_t{head[3]};
  if (n > kMaxFrameBytes) {
    throw BridgeError(BridgeError::Kind::kProtocol, "the peer announced a frame of " +
                                                        std::to_string(n) + " bytes (maximum " +
                                                        std::to_string(kMaxFrameBytes) + ")");
  }
  std::string body(n, '\0');
  readExactly(body.data(), n, deadline);
  pb::BridgeFrame frame;
  if (!frame.ParseFromString(body)) {
    throw BridgeError(BridgeError::Kind::kProtocol,
                      "the peer sent a frame that is not a BridgeFrame");
  }
  return frame;
}

bool FrameSocket::readable(std::chrono::milliseconds timeout) {
  return fd_ >= 0 && waitFor(fd_, POLLIN, Clock::now() + timeout);
}

FrameListener::FrameListener(const std::string& host, int port) {
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) {
    ::close(fd_);
    throw std::runtime_error("listen address must be numeric IPv4, got " + host);
  }
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 || ::listen(fd_, 4) != 0) {
    const std::string e = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) + ": " + e);
  }
  socklen_t len = sizeof(a);
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
}

FrameListener::~FrameListener() {
  if (fd_ >= 0) ::close(fd_);
}

FrameSocket FrameListener::accept(std::chrono::milliseconds timeout) {
  if (!waitFor(fd_, POLLIN, Clock::now() + timeout)) return FrameSocket();
  const int fd = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
  if (fd < 0) return FrameSocket();
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  return FrameSocket(fd);
}

}  // namespace arl::hw
