#pragma once
// Capturing and resending UDP datagrams on an interface, for the replay test of a secured
// domain (tests/integration/secure_attack_test.cpp): what an attacker on the network records
// and sends back. Both work in the network namespace of the thread that creates them (make them
// inside a NetnsLab::Entered scope: the sockets stay there). Needs root (a packet socket).

#include <arpa/inet.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <netinet/in.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace swarm::testing {

/// One captured UDP datagram: where it went and what it carried.
struct UdpDatagram {
  in_addr dst{};
  std::uint16_t dst_port = 0;  ///< Host order.
  std::string payload;
};

/// Records, on a background thread, every IPv4 UDP datagram sent over `interface` (each once:
/// the outgoing copy, though loopback also shows it incoming), except those from
/// `ignore_src_port` (the test's own resender), until destroyed.
class UdpCapture {
 public:
  UdpCapture(const std::string& interface, std::uint16_t ignore_src_port)
      : ignore_src_port_(ignore_src_port) {
    fd_ = ::socket(AF_PACKET, SOCK_DGRAM, htons(ETH_P_ALL));
    if (fd_ < 0) throw std::runtime_error(std::string("packet socket: ") + std::strerror(errno));
    sockaddr_ll at{};
    at.sll_family = AF_PACKET;
    at.sll_protocol = htons(ETH_P_ALL);
    at.sll_ifindex = static_cast<int>(::if_nametoindex(interface.c_str()));
    const int buffer = 16 << 20;
    const timeval wake{0, 50'000};  // how often the thread looks at stop_
    if (at.sll_ifindex == 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&at), sizeof at) != 0 ||
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &buffer, sizeof buffer) != 0 ||
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &wake, sizeof wake) != 0) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      throw std::runtime_error("capturing on " + interface + ": " + why);
    }
    thread_ = std::thread([this] { Loop(); });
  }
  ~UdpCapture() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
  }
  UdpCapture(const UdpCapture&) = delete;
  UdpCapture& operator=(const UdpCapture&) = delete;

  /// The datagrams captured so far from index `from` on.
  std::vector<UdpDatagram> Since(std::size_t from) const {
    const std::lock_guard lock(mutex_);
    if (from >= packets_.size()) return {};
    return {packets_.begin() + static_cast<std::ptrdiff_t>(from), packets_.end()};
  }
  std::size_t size() const {
    const std::lock_guard lock(mutex_);
    return packets_.size();
  }

 private:
  void Loop() {
    std::vector<unsigned char> buf(1 << 16);
    while (!stop_) {
      sockaddr_ll from{};
      socklen_t len = sizeof from;
      const ssize_t n =
          ::recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n <= 0 || from.sll_pkttype != PACKET_OUTGOING || from.sll_protocol != htons(ETH_P_IP)) {
        continue;
      }
      const auto size = static_cast<std::size_t>(n);
      iphdr ip{};
      if (size < sizeof ip) continue;
      std::memcpy(&ip, buf.data(), sizeof ip);
      const std::size_t header = ip.ihl * 4u;
      udphdr udp{};
      if (ip.protocol != IPPROTO_UDP || size < header + sizeof udp) continue;
      std::memcpy(&udp, buf.data() + header, sizeof udp);
      if (ntohs(udp.source) == ignore_src_port_) continue;
      UdpDatagram d;
      d.dst.s_addr = ip.daddr;
      d.dst_port = ntohs(udp.dest);
      d.payload.assign(reinterpret_cast<const char*>(buf.data() + header + sizeof udp),
                       size - header - sizeof udp);
      const std::lock_guard lock(mutex_);
      packets_.push_back(std::move(d));
    }
  }

  int fd_ = -1;
  std::uint16_t ignore_src_port_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::vector<UdpDatagram> packets_;
  std::thread thread_;
};

/// Sends datagrams to where captured ones went, from one UDP socket on 127.0.0.1 (multicast out
/// of loopback too).
class UdpResender {
 public:
  UdpResender() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in at{};
    at.sin_family = AF_INET;
    at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof at;
    const in_addr lo{htonl(INADDR_LOOPBACK)};
    const unsigned char loop = 1;
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&at), sizeof at) != 0 ||
        ::getsockname(fd_, reinterpret_cast<sockaddr*>(&at), &len) != 0 ||
        ::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_IF, &lo, sizeof lo) != 0 ||
        ::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop) != 0) {
      const std::string why = std::strerror(errno);
      if (fd_ >= 0) ::close(fd_);
      throw std::runtime_error("resender socket: " + why);
    }
    port_ = ntohs(at.sin_port);
  }
  ~UdpResender() { ::close(fd_); }
  UdpResender(const UdpResender&) = delete;
  UdpResender& operator=(const UdpResender&) = delete;

  /// The source port of everything it sends (give it to UdpCapture to ignore).
  std::uint16_t port() const { return port_; }

  /// Sends `d` again; false when the kernel refused it.
  bool Send(const UdpDatagram& d) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr = d.dst;
    to.sin_port = htons(d.dst_port);
    return ::sendto(fd_, d.payload.data(), d.payload.size(), 0, reinterpret_cast<sockaddr*>(&to),
                    sizeof to) == static_cast<ssize_t>(d.payload.size());
  }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

}  // namespace swarm::testing
