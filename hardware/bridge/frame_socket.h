// The bridge's wire: protobuf BridgeFrames (idl/arl.proto), each preceded by its length as a
// 4-byte big-endian unsigned integer, on a TCP stream (docs/HARDWARE.md). Every read and write
// has a deadline, so a silent peer ends in a BridgeError, never a hang.
#pragma once

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "arl.pb.h"

namespace arl::hw {

using Clock = std::chrono::steady_clock;

class BridgeError : public std::runtime_error {
 public:
  enum class Kind { kTimeout, kClosed, kProtocol, kRefused };
  BridgeError(Kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

constexpr std::uint32_t kMaxFrameBytes = 64u << 20;  // a frame longer than this is an error

class FrameSocket {
 public:
  FrameSocket() = default;
  explicit FrameSocket(int fd) : fd_(fd) {}
  ~FrameSocket() { close(); }
  FrameSocket(FrameSocket&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  FrameSocket& operator=(FrameSocket&& o) noexcept;
  FrameSocket(const FrameSocket&) = delete;
  FrameSocket& operator=(const FrameSocket&) = delete;

  // Connects to host:port (numeric or a name) within `timeout`; throws BridgeError.
  static FrameSocket connect(const std::string& host, int port, std::chrono::milliseconds timeout);

  bool open() const { return fd_ >= 0; }
  void close();
  void send(const pb::BridgeFrame& frame, Clock::time_point deadline);
  pb::BridgeFrame receive(Clock::time_point deadline);
  // Whether a frame (or EOF) is ready to read within `timeout`.
  bool readable(std::chrono::milliseconds timeout);

 private:
  void readExactly(char* data, std::size_t n, Clock::time_point deadline);
  void writeExactly(const char* data, std::size_t n, Clock::time_point deadline);
  int fd_ = -1;
};

// A listening socket on host:port (port 0: any free port; see port()).
class FrameListener {
 public:
  FrameListener(const std::string& host, int port);
  ~FrameListener();
  FrameListener(const FrameListener&) = delete;
  FrameListener& operator=(const FrameListener&) = delete;
  int port() const { return port_; }
  // Waits up to `timeout` for a connection; an empty socket if none came.
  FrameSocket accept(std::chrono::milliseconds timeout);

 private:
  int fd_ = -1;
  int port_ = 0;
};

}  // namespace arl::hw
