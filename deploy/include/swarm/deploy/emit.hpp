#pragma once
/// @file Per-host files of a deployment (`swarm deploy FILE --emit DIR`). For every host H,
/// DIR/H/ holds:
///   cyclonedds.xml  Cyclone DDS for that host: only H's `interface`, no multicast (Wi-Fi drops
///                   it), every host's address as a unicast peer, participant index auto with
///                   room for the busiest host's processes, the deployment's lease and SPDP
///                   interval, and optional loss injection. Valid for every domain id, so a
///                   driver's second participant (ROS 2 domain) uses it too.
///   launch.sh       starts H's processes with CYCLONEDDS_URI pointing at that file, logs to
///                   logs/<process>.log, forwards SIGINT/SIGTERM, stops the rest of the host's
///                   processes when one fails, and exits non-zero if any failed. Relocatable:
///                   it finds its files beside itself; SWARM_BIN_DIR overrides bin_dir.
///   systemd/        one unit per process (swarm-NAME-PROCESS.service) and swarm-NAME.target that
///                   starts them all, for install_dir/H.
///   scenario.yaml   on the world's host only (the world publishes it; the others receive it on
///                   the latched swarm/scenario topic), and each process's config file.
///   README.txt      what runs here and how to start it.
///   keys/           secured (`--secure`) only, written by keys.hpp's WriteHostKeys: the host's
///                   DDS Security identities; every process then gets --keys <this dir>/keys
///                   --identity <its ProcessName>. The Cyclone configuration stays the same:
///                   each participant is secured by its own QoS properties (several identities
///                   share one host's file).
/// Paths and arguments are quoted where they land: single quotes in launch.sh, systemd's own
/// quoting in the units (double quotes, '\\' and '"' escaped, '%' and in arguments '$'
/// doubled); comments carry only inert characters. So an emitted script or unit runs exactly
/// the programs it names with exactly the deployment's words (tests/deploy, fuzz/deploy_*).

#include <filesystem>
#include <map>
#include <string>

#include "swarm/deploy/deployment.hpp"

namespace swarm::deploy {

/// The files of one host: path relative to DIR/H -> contents.
using HostFiles = std::map<std::string, std::string>;

/// The secured host's key directory, relative to DIR/H.
inline constexpr const char* kHostKeyDir = "keys";

/// The Cyclone DDS configuration of `host`.
std::string CycloneConfigXml(const Deployment& d, const HostSpec& host);

/// Every file of `host` but its keys; `secured`: its processes join with --keys and --identity.
HostFiles EmitHost(const Deployment& d, const HostSpec& host, bool secured = false);

/// Writes every host's files under `dir` (created; existing files are replaced); launch.sh
/// is made executable. Returns the number of files written.
int EmitAll(const Deployment& d, const std::filesystem::path& dir, bool secured = false);

}  // namespace swarm::deploy
