#pragma once
/// @file The runtime's topic names and QoS profiles; idl/TOPICS.md explains each choice.
/// Writers and readers of one topic use the same profile function, so their QoS always match.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm/dds/qos.hpp"

namespace swarm::runtime::topics {

using dds::Duration;
using dds::Qos;

inline constexpr const char* kPose = "swarm/pose";                     ///< swarm_msg_PoseFrame
inline constexpr const char* kConnectivity = "swarm/connectivity";     ///< swarm_msg_Connectivity
inline constexpr const char* kCommand = "swarm/command";               ///< swarm_msg_Command
inline constexpr const char* kScenario = "swarm/scenario";             ///< swarm_msg_ScenarioDoc
inline constexpr const char* kRunControl = "swarm/run_control";        ///< swarm_msg_RunControl
inline constexpr const char* kReady = "swarm/ready";                   ///< swarm_msg_Ready
inline constexpr const char* kEStop = "swarm/estop";                   ///< swarm_msg_EmergencyStop
inline constexpr const char* kUpdateRequest = "swarm/update_request";  ///< swarm_msg_UpdateRequest
inline constexpr const char* kUpdate = "swarm/update";                 ///< swarm_msg_Update
inline constexpr const char* kUpdateStatus = "swarm/update_status";    ///< swarm_msg_UpdateVerdict

/// The partition robot `robot_id`'s commands travel in on swarm/command ("robot-K"): DDS
/// access control grants publishing per topic and partition, so agent K's permissions allow
/// this partition alone (idl/TOPICS.md, "Per-robot command partitions").
std::string CommandPartition(int robot_id);
/// The reader pattern that matches every robot's command partition.
inline constexpr const char* kAllCommandPartitions = "robot-*";

/// Writer history depth of the per-tick topics: how many ticks a slow reliable reader may lag
/// before it loses frames.
inline constexpr int32_t kTickWriterDepth = 16;

/// swarm/pose. Reliable, transient-local (a reader matched late still gets the writer's
/// recent history), keep-last `depth` (writer: kTickWriterDepth; control
/// readers: 1, newest frame wins; recorder: deep). `deadline` (real-time runs only) is the
/// longest acceptable gap between frames; it is request-offered, so pass the same value to
/// the writer's and the readers' profiles (a writer without one never matches a reader with
/// one).
Qos PoseQos(int32_t depth, std::optional<Duration> deadline = std::nullopt);

/// swarm/connectivity. As PoseQos plus EXCLUSIVE ownership and automatic liveliness with
/// `lease`, so a dead primary coordinator hands over to the standby within the lease.
/// Writers add ownership_strength(s).
Qos ConnectivityQos(int32_t depth, Duration lease = std::chrono::milliseconds(500),
                    std::optional<Duration> deadline = std::nullopt);

/// swarm/command (keyed by robot_id: depth is per robot). Reliable, transient-local, keep-last,
/// optional per-robot deadline (drivers stop a robot whose commands stop).
Qos CommandQos(int32_t depth, std::optional<Duration> deadline = std::nullopt);

/// CommandQos for agent `robot_id`'s writer: writer depth, in CommandPartition(robot_id) only.
Qos CommandWriterQos(int robot_id, std::optional<Duration> deadline = std::nullopt);
/// The same for a writer that commands each of `robot_ids` (tests that play every agent).
Qos CommandWriterQos(const std::vector<int>& robot_ids,
                     std::optional<Duration> deadline = std::nullopt);

/// CommandQos for a command reader: robot `robot_id`'s partition only (a driver), or every
/// robot's (kAllCommandPartitions: simworld, recorder, view). Pair it with a CommandOrigin
/// (command_origin.hpp), which drops a command whose robot_id is not its partition's robot.
Qos CommandReaderQos(int32_t depth, std::optional<int> robot_id = std::nullopt,
                     std::optional<Duration> deadline = std::nullopt);

/// CommandReaderQos for a reader of every robot's partition that must not lose a command
/// (simworld, recorder): keep-all. A reader's history is per instance (robot_id) whatever the
/// writer, so with keep-last a writer permitted in robot 2's partition putting robot 1's id in
/// its samples (dropped by CommandOrigin, but only once taken) pushes robot 1's genuine command
/// out before it is taken (idl/TOPICS.md, "The payload cannot lie"). Take everything each time.
Qos EveryRobotCommandReaderQos();

/// swarm/scenario, swarm/run_control, swarm/ready (keyed: per process) and the three live
/// update topics (keyed per request or update, so each is kept): reliable,
/// transient-local, keep-last 1, so a process that joins late still receives the current
/// scenario, the run's end and who is ready.
Qos LatchedQos();

/// swarm/estop writers (every holder's, `swarm estop`'s): LatchedQos (reliable,
/// transient-local, keep-last 1: the writer's one sample is its current stop state). Liveliness
/// is the participant's: a killed holder stops counting as matched after the participant lease
/// (Cyclone's 10 s on one host, the deployment's `lease` across hosts). A shorter writer lease
/// would make every holder's participant assert liveliness to every other participant that
/// often: N² messages, which alone took a core at 64 agents (docs/runtime.md, "Many processes
/// on one host").
Qos EStopWriterQos();
/// swarm/estop readers: as the writers but keep-all. The topic is keyless and every holder
/// writes it, so with keep-last 1 a late joiner receiving every holder's state at once would keep
/// only the last to arrive, which may be an older one.
Qos EStopReaderQos();

}  // namespace swarm::runtime::topics
