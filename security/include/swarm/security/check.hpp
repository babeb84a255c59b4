#pragma once
/// @file The check a process makes on its DDS Security files before it creates a participant,
/// so that a refusal names the file and the reason (Cyclone's own refusal is a bare
/// "Not Allowed By Security" or a parse error code).

#include <string>

#include "swarm/security/documents.hpp"
#include "swarm/security/pki.hpp"

namespace swarm::security {

/// What a checked configuration is, for the process's first log line.
struct CheckedIdentity {
  std::string subject;          ///< The certificate's subject, "CN=agent-3,O=experiment2".
  std::string data_protection;  ///< The governance's topic data protection: SIGN or ENCRYPT.
};

/// Reads every file of `files` and checks, in this order: each exists and is readable; the
/// certificate is signed by the identity CA and valid at `now`, and the private key is its
/// own; the governance and the permissions are S/MIME documents signed by the permissions CA
/// (not edited since); the permissions' subject_name is the certificate's subject (not another
/// identity's); `now` is inside their validity. Throws SecurityError naming the file and what
/// failed.
CheckedIdentity CheckSecurityFiles(const SecurityFiles& files,
                                   Clock::time_point now = Clock::now());

}  // namespace swarm::security
