#pragma once
/// @file The channels swarm view serves (JSON, with JSON Schemas) and their messages, built from
/// the ViewModel:
///   /swarm/scene     foxglove.SceneUpdate    robots (arrow, disc, id), goals, edges coloured by
///                                            weight (transition edges thicker): Foxglove's 3D
///                                            panel
///   /swarm/poses     foxglove.PosesInFrame   every robot's pose in frame "world"
///   /swarm/metrics   swarm.view.Metrics      lambda2, det M, log det M, beta, min pair distance,
///                                            with alpha, alpha_bar and r beside them: plots
///   /swarm/robots    swarm.view.Robots       each robot's pose, v and omega: plots
///   /swarm/run       swarm.view.Run          tick, state, achieved rate (latched)
///   /swarm/scenario  swarm.view.Scenario     parameters, robots, goals, arena (latched)
///   /swarm/frame     swarm.view.Frame        compact robots and edges for the web page (N = 256)
/// Foxglove's JSON conventions: time is {sec, nsec}, colours {r, g, b, a} in [0, 1].

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/view/model.hpp"
#include "swarm/view/protocol.hpp"

namespace swarm::view {

/// Channel indices into ViewChannels() (channel id = index + 1).
enum Channel : std::size_t {
  kSceneChannel,
  kPosesChannel,
  kMetricsChannel,
  kRobotsChannel,
  kRunChannel,
  kScenarioChannel,
  kFrameChannel,
  kChannelCount
};

/// Every channel, in Channel order.
std::vector<ChannelSpec> ViewChannels();

/// False for the channels that show robot state (scene, poses, metrics, robots, frame) until
/// the model has a frame: before it they would show the scenario's starts as tick 0, which no
/// robot has reported (a command or sample can arrive before the first frame). Run status and
/// scenario are always ready.
bool ChannelReady(Channel c, const ViewModel& model);

/// The message of channel `c` for the model's current state; `stamp_ns` (wall clock of the
/// newest frame, ns since the epoch) is the Foxglove timestamp; `now_mono_ns` dates the run
/// status.
std::string ChannelMessage(Channel c, const ViewModel& model, std::int64_t stamp_ns,
                           std::int64_t now_mono_ns);

}  // namespace swarm::view
