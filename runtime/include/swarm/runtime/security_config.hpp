#pragma once
/// @file How a runtime process joins a secured domain: its DDS Security files as participant
/// QoS properties.

#include "swarm/dds/qos.hpp"
#include "swarm/security/documents.hpp"

namespace swarm::runtime {

/// `qos` plus the DDS Security properties of `files` (builtin plugins from the default plugin
/// directory): the participant is then secured whatever the domain's configuration says.
dds::Qos WithSecurity(dds::Qos qos, const security::SecurityFiles& files);

}  // namespace swarm::runtime
