#pragma once
/// @file Who else is on the bus: every runtime process announces itself in its participant's
/// USER_DATA (PeerIdentity), and PeerWatch logs when a peer joins and when it leaves or is lost
/// (its participant lease expired: a dead process, a host whose link went down). With the
/// deployment's 1 s lease (deploy/) a lost robot computer is noticed within a second.

#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "swarm/dds/dds.hpp"
#include "swarm/dds/listener.hpp"

namespace swarm::runtime {

/// "PROCESS ARGS on HOST (pid N)": HOST is $SWARM_HOST (set by deployment launch scripts) or
/// the host name. ARGS are the command-line arguments, shortened to 160 characters.
std::string PeerIdentity(const std::string& process_name, int argc, char** argv);

/// Logs other participants of the domain joining and leaving (spdlog, from a DDS listener
/// thread). Not copyable or movable (the listener points at it).
class PeerWatch {
 public:
  struct Event {
    std::int64_t mono_ns;  ///< MonotonicNs() when it was seen.
    bool joined;           ///< false: left or lost.
    std::string identity;  ///< The peer's USER_DATA, or its GUID when it has none.
  };

  explicit PeerWatch(const dds::Participant& participant);
  ~PeerWatch();
  PeerWatch(const PeerWatch&) = delete;
  PeerWatch& operator=(const PeerWatch&) = delete;

  /// The newest events (at most kKeptEvents), oldest first. Bounded so that a process whose
  /// peers come and go for days (a robot's Wi-Fi flapping, restarts) does not grow.
  std::vector<Event> events() const;
  /// Every event so far, including those no longer kept.
  std::uint64_t total_events() const;
  static constexpr std::size_t kKeptEvents = 256;
  /// Peers currently present (excluding this participant).
  std::size_t present() const;
  /// The identity of the present participant with this GUID ("" when unknown).
  std::string IdentityOf(const dds_guid_t& participant) const;

 private:
  void Drain();
  void Record(std::int64_t now, bool joined, const std::string& who);  // mutex_ held

  dds_guid_t self_{};
  mutable std::mutex mutex_;
  std::map<std::string, std::string> present_;  // GUID hex -> identity
  std::deque<Event> events_;                    // the newest kKeptEvents
  std::uint64_t total_events_ = 0;
  dds::Entity reader_;
  std::optional<dds::DataAvailable> listener_;  // last: removed before the rest is destroyed
};

}  // namespace swarm::runtime
