#pragma once
// Test hosts in network namespaces: one namespace per host, each with `net0` (10.77.0.N/24)
// on a veth pair whose other end sits on a bridge in a switch namespace of its own. Nothing is
// added to the test's own namespace, so no traffic can leave the lab, and the destructor kills
// every process left in the namespaces and deletes them (their veths go with them).
// Needs root (CAP_SYS_ADMIN, CAP_NET_ADMIN) and iproute2; Unavailable() says why not.
// Used by the multi-host tests and by bench/estop_latency.cpp (--mode netns).

#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#include <cassert>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/child.hpp"
#include "support/process.hpp"

namespace swarm::testing {

class NetnsLab {
 public:
  /// Why namespaces cannot be made here, or nullopt when they can.
  static std::optional<std::string> Unavailable() {
    if (geteuid() != 0) return "network namespaces need root";
    const std::string probe = "swprobe" + std::to_string(getpid());
    // Everything the lab uses: a namespace, a bridge and a veth pair in it.
    const auto r = RunCommand("ip netns add " + probe + " && ip -n " + probe +
                              " link add b0 type bridge && ip -n " + probe +
                              " link add v0 type veth peer name v1");
    RunCommand("ip netns del " + probe);
    if (r.exit_code != 0) return "network namespaces with veth and bridge: " + r.output;
    return std::nullopt;
  }

  /// Makes the switch and one namespace per host; host i (0-based) gets 10.77.0.(i+1).
  explicit NetnsLab(const std::vector<std::string>& hosts)
      : prefix_("sw" + std::to_string(getpid()) + "-") {
    try {
      Run("ip netns add " + prefix_ + "switch");
      made_.push_back(prefix_ + "switch");
      Run("ip -n " + prefix_ + "switch link add br0 type bridge");
      Run("ip -n " + prefix_ + "switch link set br0 up");
      for (std::size_t i = 0; i < hosts.size(); ++i) {
        const std::string ns = prefix_ + hosts[i];
        Run("ip netns add " + ns);
        made_.push_back(ns);
        address_[hosts[i]] = "10.77.0." + std::to_string(i + 1);
        const std::string port = "p" + std::to_string(i + 1);
        Run("ip -n " + ns + " link set lo up");
        Run("ip -n " + prefix_ + "switch link add " + port + " type veth peer name net0 netns " +
            ns);
        Run("ip -n " + prefix_ + "switch link set " + port + " master br0 up");
        Run("ip -n " + ns + " addr add " + address_[hosts[i]] + "/24 dev net0");
        Run("ip -n " + ns + " link set net0 up");
      }
    } catch (...) {
      Remove();
      throw;
    }
  }
  ~NetnsLab() { Remove(); }
  NetnsLab(const NetnsLab&) = delete;
  NetnsLab& operator=(const NetnsLab&) = delete;

  std::string Namespace(const std::string& host) const { return prefix_ + host; }
  const std::string& Address(const std::string& host) const { return address_.at(host); }

  /// The calling thread inside a host's namespace while it lives, back in its own after: what
  /// the thread creates meanwhile (a DDS domain's sockets and threads) is on that host. Drop it
  /// before the lab, whose removal kills every process left in the namespaces.
  class Entered {
   public:
    explicit Entered(const std::string& ns) : home_(open("/proc/thread-self/ns/net", O_RDONLY)) {
      const int target = open(("/run/netns/" + ns).c_str(), O_RDONLY);
      const bool entered = home_ >= 0 && target >= 0 && setns(target, CLONE_NEWNET) == 0;
      const std::string why = std::strerror(errno);
      if (target >= 0) close(target);
      if (!entered) {
        if (home_ >= 0) close(home_);
        throw std::runtime_error("entering network namespace " + ns + ": " + why);
      }
    }
    ~Entered() {
      [[maybe_unused]] const int back = setns(home_, CLONE_NEWNET);
      assert(back == 0);
      close(home_);
    }
    Entered(const Entered&) = delete;
    Entered& operator=(const Entered&) = delete;

   private:
    int home_;
  };
  /// Enters the host's namespace (see Entered).
  Entered Enter(const std::string& host) const { return Entered(Namespace(host)); }

  /// `ip link set net0 down|up` inside the host.
  void LinkDown(const std::string& host) {
    Run("ip -n " + Namespace(host) + " link set net0 down");
  }
  void LinkUp(const std::string& host) { Run("ip -n " + Namespace(host) + " link set net0 up"); }
  /// Token-bucket rate limit on the host's outgoing traffic; the error (e.g. a kernel without
  /// sch_tbf) or nullopt.
  std::optional<std::string> RateLimit(const std::string& host, const std::string& rate) {
    const auto r =
        RunCommand("ip netns exec " + Namespace(host) + " tc qdisc add dev net0 root tbf rate " +
                   rate + " burst 32kbit latency 200ms");
    if (r.exit_code == 0) return std::nullopt;
    return "tc qdisc add ... tbf failed: " + r.output;
  }

  /// Bytes the host has sent on net0 so far.
  long long TxBytes(const std::string& host) const {
    const auto r = RunCommand("ip netns exec " + Namespace(host) +
                              " cat /sys/class/net/net0/statistics/tx_bytes");
    return r.exit_code == 0 ? std::stoll(r.output) : -1;
  }

  /// Starts `argv` inside the host's namespace, output to `log`.
  Child Start(const std::string& host, const std::string& name, std::vector<std::string> argv,
              const std::filesystem::path& log) const {
    argv.insert(argv.begin(), {"/sbin/ip", "netns", "exec", Namespace(host)});
    return Child(name, argv, log);
  }

 private:
  static void Run(const std::string& command) {
    const auto r = RunCommand(command);
    if (r.exit_code != 0) throw std::runtime_error(command + ": " + r.output);
  }
  void Remove() noexcept {
    for (const std::string& ns : made_) {
      RunCommand("ip netns pids " + ns + " | xargs -r kill -9");
    }
    for (const std::string& ns : made_) RunCommand("ip netns del " + ns);
    made_.clear();
  }

  std::string prefix_;
  std::vector<std::string> made_;
  std::map<std::string, std::string> address_;
};

}  // namespace swarm::testing
