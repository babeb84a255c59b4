#pragma once
/// @file Owned C++ mirrors of the generated C wire types (swarm.h) that carry sequences or
/// strings, and the conversions both ways. The fixed-size types (swarm_msg_RobotPose,
/// swarm_msg_EdgeFactor, swarm_msg_StepScale, swarm_msg_Command, swarm_msg_RunControl) are
/// trivially copyable and are used as they are. Units and frames: see idl/swarm.idl.

#include <cstdint>
#include <string>
#include <vector>

#include "swarm.h"

namespace swarm::msg {

/// Owned copy of swarm_msg_PoseFrame. Copyable and movable.
struct PoseFrame {
  uint64_t tick = 0;
  int64_t stamp_ns = 0;
  std::vector<swarm_msg_RobotPose> poses;
};

/// Owned copy of swarm_msg_Connectivity. Copyable and movable.
struct Connectivity {
  uint64_t tick = 0;
  int64_t pose_stamp_ns = 0;
  bool connected = false;
  double log_det_m = 0.0;
  double lambda2 = 0.0;
  double beta = 0.0;
  double log_det_scale = 0.0;
  swarm_msg_StepScale step{1.0, 1.0, 0, 0, true};  ///< No factor: neither saturation nor guard.
  std::vector<swarm_msg_EdgeFactor> edges;
};

/// Owned copy of swarm_msg_ScenarioDoc. Copyable and movable.
struct ScenarioDoc {
  std::string name;
  std::string yaml;
};

/// Deep copy out of a (typically loaned) wire sample.
inline PoseFrame FromWire(const swarm_msg_PoseFrame& w) {
  PoseFrame m{w.tick, w.stamp_ns, {}};
  m.poses.assign(w.poses._buffer, w.poses._buffer + w.poses._length);
  return m;
}
inline Connectivity FromWire(const swarm_msg_Connectivity& w) {
  Connectivity m{w.tick, w.pose_stamp_ns, w.connected, w.log_det_m, w.lambda2,
                 w.beta, w.log_det_scale, w.step,      {}};
  m.edges.assign(w.edges._buffer, w.edges._buffer + w.edges._length);
  return m;
}
inline ScenarioDoc FromWire(const swarm_msg_ScenarioDoc& w) {
  return ScenarioDoc{w.name ? w.name : "", w.yaml ? w.yaml : ""};
}

/// A wire sample that borrows `m`'s storage (no allocation, `_release = false`), for
/// Writer::write. Valid only while `m` is alive and unmodified; never free it.
inline swarm_msg_PoseFrame WireView(const PoseFrame& m) {
  swarm_msg_PoseFrame w{};
  w.tick = m.tick;
  w.stamp_ns = m.stamp_ns;
  w.poses._maximum = w.poses._length = static_cast<uint32_t>(m.poses.size());
  w.poses._buffer = const_cast<swarm_msg_RobotPose*>(m.poses.data());  // write only reads it
  w.poses._release = false;
  return w;
}
inline swarm_msg_Connectivity WireView(const Connectivity& m) {
  swarm_msg_Connectivity w{};
  w.tick = m.tick;
  w.pose_stamp_ns = m.pose_stamp_ns;
  w.connected = m.connected;
  w.log_det_m = m.log_det_m;
  w.lambda2 = m.lambda2;
  w.beta = m.beta;
  w.log_det_scale = m.log_det_scale;
  w.step = m.step;
  w.edges._maximum = w.edges._length = static_cast<uint32_t>(m.edges.size());
  w.edges._buffer = const_cast<swarm_msg_EdgeFactor*>(m.edges.data());
  w.edges._release = false;
  return w;
}
inline swarm_msg_ScenarioDoc WireView(const ScenarioDoc& m) {
  return swarm_msg_ScenarioDoc{const_cast<char*>(m.name.c_str()),
                               const_cast<char*>(m.yaml.c_str())};
}

}  // namespace swarm::msg
