#pragma once
/// @file What the bridge's TCP connections need of POSIX sockets: a file descriptor with one
/// owner, and a send that says how far it got.

#include <cstddef>
#include <cstdint>
#include <span>

namespace swarm::mocap {

/// A file descriptor with exactly one owner: move-only, closed when the owner is destroyed or
/// reset. -1 is "none".
class UniqueFd {
 public:
  UniqueFd() = default;
  /// Takes ownership of `fd` (-1: none).
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd() { reset(); }
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept {
    if (this != &other) reset(other.release());
    return *this;
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;

  /// The descriptor, still owned by this (-1: none).
  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  /// Closes the descriptor held, if any, and takes `fd` instead.
  void reset(int fd = -1);
  /// Gives the descriptor up without closing it; this holds none afterwards.
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_ = -1;
};

/// How far a SendAvailable got.
struct SendResult {
  std::size_t sent = 0;  ///< Bytes the socket took, from the front.
  int error = 0;         ///< 0, or the errno that stopped it (never EAGAIN or EINTR).
};

/// Sends as much of `bytes` as the socket takes without blocking (a non-blocking socket) or
/// until all is sent (a blocking one): partial writes are continued, EINTR retried, EAGAIN ends
/// it with error 0 and the rest unsent. Never raises SIGPIPE (a closed peer is error EPIPE).
SendResult SendAvailable(const UniqueFd& fd, std::span<const std::uint8_t> bytes);

}  // namespace swarm::mocap
