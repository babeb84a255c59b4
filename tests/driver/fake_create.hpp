#pragma once
// A fake iRobot Create on a pseudo-terminal: the driver opens the slave side as its serial port;
// a thread reads the master side and decodes every byte as the Open Interface would
// (driver::oi::Decoder). Only the opcodes the driver may send are known (Start 128, Safe 131,
// Full 132, Drive Direct 145 with four data bytes in -500..500 mm/s); anything else is recorded
// as an error.

#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "swarm/driver/oi.hpp"

namespace swarm::testing {

/// One decoded Open Interface command.
struct OiEvent {
  enum Op { kStart, kSafe, kFull, kDriveDirect };
  Op op = kStart;
  driver::oi::WheelSpeeds wheels;              ///< kDriveDirect only.
  std::chrono::steady_clock::time_point time;  ///< When its last byte was read.
  bool Is(Op o) const { return op == o; }
  bool IsDrive(driver::oi::WheelSpeeds w) const { return op == kDriveDirect && wheels == w; }
  std::string Describe() const {
    switch (op) {
      case kStart:
        return "Start";
      case kSafe:
        return "Safe";
      case kFull:
        return "Full";
      case kDriveDirect:
        return "DriveDirect(" + std::to_string(wheels.right_mmps) + ", " +
               std::to_string(wheels.left_mmps) + ")";
    }
    return "?";
  }
};

class FakeCreate {
 public:
  using Events = std::vector<OiEvent>;

  FakeCreate() {
    char name[256] = {};
    if (openpty(&master_, &slave_, name, nullptr, nullptr) != 0) {
      throw std::runtime_error("openpty failed");
    }
    path_ = name;
    reader_ = std::thread([this] { Read(); });
  }
  ~FakeCreate() {
    stop_ = true;
    reader_.join();
    ::close(master_);
    ::close(slave_);  // held open so the master never sees a hang-up between the driver's opens
  }
  FakeCreate(const FakeCreate&) = delete;
  FakeCreate& operator=(const FakeCreate&) = delete;

  /// The serial port path for the driver's config.
  const std::string& path() const { return path_; }
  /// Our own descriptor of the slave: its termios are the port's, as the driver set them.
  int slave_fd() const { return slave_; }

  Events events() const {
    std::lock_guard lock(mutex_);
    return events_;
  }
  /// Bytes that were no Open Interface command the driver may send.
  std::vector<std::string> errors() const {
    std::lock_guard lock(mutex_);
    return errors_;
  }

  /// Polls until `done(events)`; false after `timeout`.
  bool WaitUntil(const std::function<bool(const Events&)>& done,
                 std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (done(events())) return true;
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  /// The first event from index `from` on that satisfies `pred`, waiting up to `timeout`.
  std::optional<OiEvent> WaitFor(const std::function<bool(const OiEvent&)>& pred, std::size_t from,
                                 std::chrono::milliseconds timeout) const {
    std::optional<OiEvent> hit;
    WaitUntil(
        [&](const Events& ev) {
          for (std::size_t i = from; i < ev.size(); ++i) {
            if (pred(ev[i])) {
              hit = ev[i];
              return true;
            }
          }
          return false;
        },
        timeout);
    return hit;
  }

 private:
  void Read() {
    std::uint8_t buf[256];
    while (!stop_) {
      pollfd p{master_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0 || !(p.revents & POLLIN)) continue;
      const ssize_t n = ::read(master_, buf, sizeof buf);
      for (ssize_t i = 0; i < n; ++i) Decode(buf[i]);
    }
  }

  void Decode(std::uint8_t b) {
    using Kind = driver::oi::Decoder::Step::Kind;
    using Op = driver::oi::Received::Op;
    std::lock_guard lock(mutex_);
    const auto step = decoder_.Feed(b);
    if (step.kind == Kind::kNeedMore) return;
    if (step.kind == Kind::kUnknownOpcode) {
      char text[64];
      std::snprintf(text, sizeof text, "unknown byte 0x%02X after %zu commands", step.byte,
                    events_.size());
      errors_.push_back(text);
      return;
    }
    static_assert(static_cast<int>(Op::kStart) == OiEvent::kStart &&
                  static_cast<int>(Op::kSafe) == OiEvent::kSafe &&
                  static_cast<int>(Op::kFull) == OiEvent::kFull &&
                  static_cast<int>(Op::kDriveDirect) == OiEvent::kDriveDirect);
    const OiEvent e{static_cast<OiEvent::Op>(step.command.op), step.command.wheels,
                    std::chrono::steady_clock::now()};
    const int limit = driver::oi::kMaxWheelSpeedMmps;
    if (e.op == OiEvent::kDriveDirect &&
        (std::abs(e.wheels.right_mmps) > limit || std::abs(e.wheels.left_mmps) > limit)) {
      errors_.push_back(e.Describe() + " outside -500..500 mm/s");
    }
    events_.push_back(e);
  }

  int master_ = -1;
  int slave_ = -1;
  std::string path_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  Events events_;
  std::vector<std::string> errors_;
  driver::oi::Decoder decoder_;
  std::thread reader_;
};

}  // namespace swarm::testing
