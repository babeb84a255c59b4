#include "swarm/runtime/peer_watch.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "swarm/runtime/clock.hpp"

namespace swarm::runtime {
namespace {

std::string Hex(const dds_guid_t& guid) {
  static const char* kDigits = "0123456789abcdef";
  std::string s;
  for (unsigned char b : guid.v) {
    s += kDigits[b >> 4];
    s += kDigits[b & 15];
  }
  return s;
}

std::string UserData(const dds_qos_t* qos) {
  void* data = nullptr;
  size_t size = 0;
  if (qos == nullptr || !dds_qget_userdata(qos, &data, &size) || data == nullptr) return "";
  std::string s(static_cast<const char*>(data), size);
  dds_free(data);
  return s;
}

}  // namespace

std::string PeerIdentity(const std::string& process_name, int argc, char** argv) {
  std::string args;
  for (int i = 1; i < argc; ++i) args += std::string(" ") + argv[i];
  if (args.size() > 160) args = args.substr(0, 157) + "...";
  std::string host;
  if (const char* env = std::getenv("SWARM_HOST"); env != nullptr && *env != '\0') {
    host = env;
  } else {
    char name[256] = {};
    host = gethostname(name, sizeof name - 1) == 0 ? name : "?";
  }
  return process_name + args + " on " + host + " (pid " + std::to_string(getpid()) + ")";
}

PeerWatch::PeerWatch(const dds::Participant& participant) {
  dds::Check(dds_get_guid(participant.handle(), &self_), "dds_get_guid");
  const dds::Qos qos = dds::Qos().reliable().keep_last(1);
  reader_ = dds::Entity(dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT,
                                          qos.get(), nullptr),
                        "dds_create_reader", "DCPSParticipant");
  listener_.emplace(reader_, [this] { Drain(); });
  listener_->Drain();  // peers discovered before the listener was attached
}

// The listener goes first (declared last), so no callback runs into a half-destroyed object.
PeerWatch::~PeerWatch() = default;

void PeerWatch::Drain() {
  const dds_entity_t reader = reader_.handle();
  constexpr int kMax = 16;
  void* samples[kMax] = {};
  dds_sample_info_t infos[kMax];
  for (;;) {
    const dds_return_t n = dds_take(reader, samples, infos, kMax, kMax);
    if (n <= 0) return;
    const std::int64_t now = MonotonicNs();
    std::lock_guard lock(mutex_);
    for (int i = 0; i < n; ++i) {
      const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
      if (std::memcmp(p->key.v, self_.v, sizeof self_.v) == 0) continue;
      const std::string key = Hex(p->key);
      const bool alive = infos[i].instance_state == DDS_IST_ALIVE;
      if (alive && infos[i].valid_data) {
        std::string who = UserData(p->qos);
        if (who.empty()) who = "participant " + key;
        if (present_.emplace(key, who).second) {
          Record(now, true, who);
          spdlog::info("peer joined: {}", who);
        }
      } else if (!alive) {
        const auto it = present_.find(key);
        if (it == present_.end()) continue;
        Record(now, false, it->second);
        spdlog::warn(
            "peer {}: {}",
            infos[i].instance_state == DDS_IST_NOT_ALIVE_DISPOSED ? "left or lost" : "lost",
            it->second);
        present_.erase(it);
      }
    }
    dds_return_loan(reader, samples, n);
  }
}

void PeerWatch::Record(std::int64_t now, bool joined, const std::string& who) {
  events_.push_back({now, joined, who});
  if (events_.size() > kKeptEvents) events_.pop_front();
  ++total_events_;
}

std::vector<PeerWatch::Event> PeerWatch::events() const {
  std::lock_guard lock(mutex_);
  return {events_.begin(), events_.end()};
}

std::uint64_t PeerWatch::total_events() const {
  std::lock_guard lock(mutex_);
  return total_events_;
}

std::size_t PeerWatch::present() const {
  std::lock_guard lock(mutex_);
  return present_.size();
}

std::string PeerWatch::IdentityOf(const dds_guid_t& participant) const {
  std::lock_guard lock(mutex_);
  const auto it = present_.find(Hex(participant));
  return it == present_.end() ? "" : it->second;
}

}  // namespace swarm::runtime
