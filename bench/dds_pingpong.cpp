// swarm_bench_ddsping: a plain DDS round trip with the runtime's own DDS layer, QoS and
// configuration, for comparison with the control-loop latency (bench/runtime_bench.sh,
// docs/benchmarks.md "Distributed runtime").
//
//   swarm_bench_ddsping pong --domain D [--duration S] [--mode waitset|listener]
//   swarm_bench_ddsping ping --domain D [--rate HZ] [--duration S] [--out FILE] [--mode ...]
//
// Two processes, as the runtime's are. ping writes swarm_msg_Command{id 0, tick i} on
// "bench/ping" at HZ (default 100, as the control loop), pong writes the same sample back on
// "bench/pong"; ping measures from just before dds_write to the moment it has taken the echo
// (monotonic clock) and prints (and writes to FILE) a JSON object with count/p50/p90/p99/max
// in ns. Both topics use runtime::topics::CommandQos(1) (reliable, transient-local, keep-last 1),
// the QoS of swarm/command; the participant uses swarm::dds::DefaultConfig() (CYCLONEDDS_URI
// if set, else loopback only). pong exits when ping sends tick = UINT64_MAX, or after S
// seconds (default 120). --qos (default command) changes the QoS of both topics, to measure
// what each choice costs when nothing is lost: command (as above), volatile (the same,
// volatile durability), best-effort (best effort, volatile, keep-last 1), depth16 (as command
// with keep-last 16: kTickWriterDepth, the lockstep writers' depth). --mode (default waitset):
// how each side receives. waitset: its own
// thread waits in a WaitSet and takes (two wake-ups per hop); listener: a data-available
// listener (swarm::dds::DataAvailable) on Cyclone's receive thread echoes (pong) or takes the
// time of arrival (ping), as the coordinator and the agents take their samples (one wake-up per
// hop), and as ddsperf's "listener" mode.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "swarm.h"
#include "swarm/dds/dds.hpp"
#include "swarm/dds/listener.hpp"
#include "swarm/runtime/topics.hpp"

namespace {

namespace d = swarm::dds;
using Clock = std::chrono::steady_clock;
constexpr std::uint64_t kStopTick = UINT64_MAX;
constexpr dds_attach_t kTokenData = 1;

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

struct Args {
  std::string mode;
  int domain = 0;
  double rate_hz = 100.0;
  double duration_s = -1.0;
  std::string out;
  bool listener = false;  ///< --mode listener
  std::string qos = "command";
};

/// The QoS of --qos, or nullopt for an unknown name.
std::optional<d::Qos> QosNamed(const std::string& name) {
  namespace t = swarm::runtime::topics;
  if (name == "command") return t::CommandQos(1);
  if (name == "volatile") return d::Qos(t::CommandQos(1)).volatile_durability();
  if (name == "best-effort") return d::Qos(t::CommandQos(1)).best_effort().volatile_durability();
  if (name == "depth16") return t::CommandQos(t::kTickWriterDepth);
  return std::nullopt;
}

int Usage() {
  std::fprintf(
      stderr,
      "usage: swarm_bench_ddsping ping|pong --domain D [--rate HZ] [--duration S] "
      "[--out FILE] [--mode waitset|listener] [--qos command|volatile|best-effort|depth16]\n");
  return 2;
}

int Pong(const Args& a) {
  d::Participant p(a.domain);
  d::Topic<swarm_msg_Command> ping_t(p, "bench/ping", &swarm_msg_Command_desc);
  d::Topic<swarm_msg_Command> pong_t(p, "bench/pong", &swarm_msg_Command_desc);
  const d::Qos qos = *QosNamed(a.qos);
  d::Reader<swarm_msg_Command> reader(ping_t, qos);
  d::Writer<swarm_msg_Command> writer(pong_t, qos);
  d::WaitSet ws(p);
  // The listener's stop wakes this thread; a waitset with nothing attached would not block.
  d::GuardCondition stopped(p);
  ws.attach(stopped);
  const auto until =
      Clock::now() + std::chrono::duration<double>(a.duration_s > 0 ? a.duration_s : 120.0);
  std::atomic<bool> stop{false};
  const auto echo = [&] {
    reader.take([&](const swarm_msg_Command& s, const dds_sample_info_t&) {
      if (s.tick == kStopTick) {
        stop = true;
        stopped.trigger();
        return;
      }
      writer.write(s);
    });
  };
  std::optional<d::DataAvailable> listener;
  if (a.listener) {
    listener.emplace(reader, echo);
  } else {
    ws.attach(reader, kTokenData);
  }
  while (!stop && Clock::now() < until) {
    ws.wait(std::chrono::milliseconds(100));  // listener: only the stop and the timeout
    if (listener) {
      listener->Rethrow();
    } else {
      echo();
    }
  }
  return 0;
}

int Ping(const Args& a) {
  d::Participant p(a.domain);
  d::Topic<swarm_msg_Command> ping_t(p, "bench/ping", &swarm_msg_Command_desc);
  d::Topic<swarm_msg_Command> pong_t(p, "bench/pong", &swarm_msg_Command_desc);
  const d::Qos qos = *QosNamed(a.qos);
  d::Writer<swarm_msg_Command> writer(ping_t, qos);
  d::Reader<swarm_msg_Command> reader(pong_t, qos);
  d::WaitSet ws(p);
  // Listener: the echo's arrival is timed on the receive thread and handed over here.
  std::mutex mu;
  std::condition_variable arrived;
  std::uint64_t expected = kStopTick;  // guarded by mu, as the two below
  std::int64_t sent_ns = 0;
  std::optional<std::int64_t> rtt_ns;
  std::optional<d::DataAvailable> listener;
  if (a.listener) {
    listener.emplace(reader, [&] {
      reader.take([&](const swarm_msg_Command& s, const dds_sample_info_t&) {
        const std::int64_t now = NowNs();
        const std::lock_guard lock(mu);
        if (s.tick != expected || rtt_ns) return;
        rtt_ns = now - sent_ns;
        arrived.notify_one();
      });
    });
  } else {
    ws.attach(reader, kTokenData);
  }
  if (!writer.wait_for_subscriptions(1, std::chrono::seconds(10)) ||
      !reader.wait_for_publications(1, std::chrono::seconds(10))) {
    std::fprintf(stderr, "swarm_bench_ddsping: no pong matched within 10 s\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let discovery settle
  const double duration = a.duration_s > 0 ? a.duration_s : 10.0;
  const auto n = static_cast<std::size_t>(std::llround(duration * a.rate_hz));
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / a.rate_hz));
  std::vector<std::int64_t> rtt;
  rtt.reserve(n);
  std::size_t lost = 0;
  auto next = Clock::now();
  for (std::size_t i = 0; i < n; ++i) {
    swarm_msg_Command c{};
    c.robot_id = 0;
    c.tick = i;
    std::optional<std::int64_t> measured;
    const auto deadline = Clock::now() + std::chrono::seconds(1);
    if (listener) {
      std::unique_lock lock(mu);
      expected = i;
      rtt_ns.reset();
      sent_ns = NowNs();
      lock.unlock();  // the echo may arrive (locally: be delivered) within write()
      writer.write(c);
      lock.lock();
      arrived.wait_until(lock, deadline, [&] { return rtt_ns.has_value(); });
      measured = rtt_ns;
      listener->Rethrow();
    } else {
      const std::int64_t t0 = NowNs();
      writer.write(c);
      bool got = false;
      while (!got && Clock::now() < deadline) {
        reader.take([&](const swarm_msg_Command& s, const dds_sample_info_t&) {
          if (s.tick == i) got = true;
        });
        if (!got) ws.wait(deadline - Clock::now());
      }
      if (got) measured = NowNs() - t0;
    }
    if (measured) {
      rtt.push_back(*measured);
    } else {
      ++lost;
    }
    next += period;
    std::this_thread::sleep_until(next);
  }
  swarm_msg_Command stop{};
  stop.tick = kStopTick;
  writer.write(stop);
  dds_wait_for_acks(writer.handle(), DDS_MSECS(500));

  std::vector<std::int64_t> v = rtt;
  std::sort(v.begin(), v.end());
  auto rank = [&](double q) -> std::int64_t {
    if (v.empty()) return 0;
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
  };
  double sum = 0;
  for (auto x : v) sum += static_cast<double>(x);
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "{\"what\": \"dds round trip\", \"qos\": \"%s\", \"rate_hz\": %g, \"unit\": "
                "\"ns\", \"count\": %zu, "
                "\"lost\": %zu, \"p50\": %lld, \"p90\": %lld, \"p99\": %lld, \"max\": %lld, "
                "\"min\": %lld, \"mean\": %.0f}\n",
                a.qos.c_str(), a.rate_hz, v.size(), lost, static_cast<long long>(rank(0.5)),
                static_cast<long long>(rank(0.9)), static_cast<long long>(rank(0.99)),
                static_cast<long long>(v.empty() ? 0 : v.back()),
                static_cast<long long>(v.empty() ? 0 : v.front()),
                v.empty() ? 0.0 : sum / static_cast<double>(v.size()));
  std::fputs(buf, stdout);
  if (!a.out.empty()) {
    std::ofstream out(a.out);
    out << buf;
    if (!out) {
      std::fprintf(stderr, "swarm_bench_ddsping: cannot write %s\n", a.out.c_str());
      return 1;
    }
  }
  return v.empty() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (argc < 2) return Usage();
  a.mode = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) return Usage();
    const char* v = argv[++i];
    if (k == "--domain") {
      a.domain = std::atoi(v);
    } else if (k == "--rate") {
      a.rate_hz = std::atof(v);
    } else if (k == "--duration") {
      a.duration_s = std::atof(v);
    } else if (k == "--out") {
      a.out = v;
    } else if (k == "--mode" &&
               (std::strcmp(v, "listener") == 0 || std::strcmp(v, "waitset") == 0)) {
      a.listener = std::strcmp(v, "listener") == 0;
    } else if (k == "--qos" && QosNamed(v)) {
      a.qos = v;
    } else {
      return Usage();
    }
  }
  if (a.rate_hz <= 0 || a.domain < 0 || a.domain > 232) return Usage();
  try {
    if (a.mode == "ping") return Ping(a);
    if (a.mode == "pong") return Pong(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarm_bench_ddsping: %s\n", e.what());
    return 1;
  }
  return Usage();
}
