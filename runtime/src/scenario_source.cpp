#include "swarm/runtime/scenario_source.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "swarm/dds/waitset.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/scenario/load.hpp"

namespace swarm::runtime {

LoadedScenario LoadScenarioDoc(const std::string& path) {
  LoadedScenario out{LoadScenarioFile(path), {}};
  // The loader has read and checked the file; the document is its text, unchanged.
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  out.doc = msg::ScenarioDoc{std::filesystem::path(path).stem().string(), text.str()};
  return out;
}

std::optional<LoadedScenario> ReceiveScenario(Bus& bus, double wait_s, const StopSignals& stop) {
  dds::Reader<swarm_msg_ScenarioDoc> reader(bus.scenario(), topics::LatchedQos());
  dds::WaitSet waitset(bus.participant());
  waitset.attach(reader);
  waitset.attach(stop.guard());
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(wait_s));
  const dds_domainid_t domain = bus.participant().domain_id();
  spdlog::info("waiting for the scenario on {} (domain {})", topics::kScenario, domain);
  while (!stop.Requested()) {
    std::optional<msg::ScenarioDoc> doc;
    reader.take(
        [&](const swarm_msg_ScenarioDoc& d, const dds_sample_info_t&) { doc = msg::FromWire(d); });
    if (doc) {
      spdlog::info("scenario '{}' received", doc->name);
      Scenario scenario =
          LoadScenarioText(doc->yaml, std::string(topics::kScenario) + " '" + doc->name + "'");
      return LoadedScenario{std::move(scenario), std::move(*doc)};
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) {
      spdlog::error("no scenario on {} within {} s; is swarm-simworld running on domain {}?",
                    topics::kScenario, wait_s, domain);
      return std::nullopt;
    }
    waitset.wait(std::chrono::duration_cast<dds::Duration>(deadline - now));
  }
  return std::nullopt;
}

RobotIndex ControlledRobotIndex(const Scenario& scenario, int id,
                                const std::string& scripted_reason) {
  RobotIndex result;
  const auto index = scenario.IndexOf(id);
  if (!index) {
    std::string ids;
    for (const RobotSpec& r : scenario.robots) {
      ids += (ids.empty() ? "" : ", ") + std::to_string(r.id);
    }
    result.error = "robot id " + std::to_string(id) + " is not a robot of scenario '" +
                   scenario.name + "' (its ids: " + ids + ")";
  } else if (scenario.robots[*index].script) {
    result.error = "robot id " + std::to_string(id) + " of scenario '" + scenario.name +
                   "' is a scripted robot: " + scripted_reason;
  } else {
    result.index = index;
  }
  return result;
}

RobotIndices ControlledRobotIndices(const Scenario& scenario, const std::vector<int>& ids,
                                    const std::string& scripted_reason) {
  std::vector<int> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  if (const auto twice = std::adjacent_find(sorted.begin(), sorted.end()); twice != sorted.end()) {
    return {{}, "robot id " + std::to_string(*twice) + " is listed twice"};
  }
  RobotIndices result;
  for (int id : ids) {
    const RobotIndex one = ControlledRobotIndex(scenario, id, scripted_reason);
    if (!one.index) return {{}, one.error};
    result.indices.push_back(*one.index);
  }
  return result;
}

}  // namespace swarm::runtime
