#pragma once
/// @file DDS Security for a deployment (`swarm deploy FILE --emit DIR --secure`): one identity
/// per process of the deployment in a keystore (security/keystore.hpp), named as the process
/// on its host (ProcessName) with the subject "CN=agent-3,OU=robot3,O=<deployment>" and its
/// role's grants (runtime/access_policy.hpp), and per host a key directory DIR/H/keys in the
/// keystore's own layout, so a process finds its files there exactly as in a keystore:
///
///   keys/identity_ca.pem, keys/permissions_ca.pem    the two CA certificates (no CA key)
///   keys/governance.p7s                              the governance, signed
///   keys/identities/NAME/cert.pem, key.pem (0600)    one per process of this host only
///   keys/identities/NAME/permissions.p7s
///
/// The CA keys stay in the keystore, and no host gets another host's private key.

#include <filesystem>
#include <vector>

#include "swarm/deploy/deployment.hpp"
#include "swarm/runtime/access_policy.hpp"
#include "swarm/security/keystore.hpp"

namespace swarm::deploy {

/// The identity of every process of `d`, host by host, in its role.
std::vector<runtime::ProcessIdentity> DeploymentIdentities(const Deployment& d);

/// The operator's identity (`swarm estop --keys`, `swarm set --keys`), issued with the
/// deployment's but given to no host: it stays in the keystore, on the operator's computer.
runtime::ProcessIdentity OperatorIdentity();

/// What IssueDeploymentKeys did.
struct IssuedKeys {
  bool new_keystore = false;  ///< The CAs were created now (else an existing keystore's).
  std::vector<runtime::ProcessIdentity> identities;  ///< Every process's, then the operator's.
  security::Validity validity;                       ///< Of the identities and permissions.
};

/// Makes `store` hold `d`'s keys: creates the CAs (O=`d.name`) when it has none, otherwise
/// checks they are `d`'s (security::OpenOrInitKeystore: throws SecurityError naming the
/// keystore when not); then writes the governance (`data`) and issues, afresh, every identity
/// of DeploymentIdentities and the operator's, valid `days` days.
IssuedKeys IssueDeploymentKeys(const security::Keystore& store, const Deployment& d,
                               security::DataProtection data, int days);

/// Writes `host`'s key directory `dir` (normally DIR/H/kHostKeyDir) from `store`, after removing
/// what was there (a process moved to another host leaves no key behind). Returns the number
/// of files written.
int WriteHostKeys(const security::Keystore& store, const HostSpec& host,
                  const std::filesystem::path& dir);

}  // namespace swarm::deploy
