#pragma once
/// @file The XML documents of DDS Security (OMG DDS-Security 1.1, as Cyclone DDS 0.10 reads
/// them): governance, permissions, and the Cyclone configuration fragment that loads the
/// builtin plugins with a process's files. Signing is pki.hpp's SignSmime.

#include <string>
#include <utility>
#include <vector>

#include "swarm/security/pki.hpp"

namespace swarm::security {

/// How topic data (the serialized payload) is protected on the wire.
enum class DataProtection {
  kSign,     ///< AES-GMAC: authenticated, readable by an eavesdropper.
  kEncrypt,  ///< AES-GCM: authenticated and confidential.
};

/// "SIGN" or "ENCRYPT"; ParseDataProtection is its inverse (throws SecurityError otherwise).
const char* ToString(DataProtection protection);
DataProtection ParseDataProtection(const std::string& text);

/// Domain ids a governance or permissions document covers (Cyclone refuses a range past 230).
inline constexpr int kMaxSecuredDomain = 230;

/// The governance document: unauthenticated participants refused, join, read and write
/// access control on every topic, discovery and liveliness encrypted, every RTPS message
/// signed (AES-GMAC: integrity and replay protection of the whole message), topic data
/// signed or encrypted per `data`.
std::string GovernanceXml(DataProtection data);

/// Topics one may publish or subscribe to, in the given partitions (DDS glob patterns; the
/// default partition "" is matched by "*").
struct TopicGrant {
  std::vector<std::string> topics;
  std::vector<std::string> partitions;
};

/// What one identity may do: every grant is an allow rule; anything else is denied.
struct Grants {
  std::vector<TopicGrant> publish;
  std::vector<TopicGrant> subscribe;
};

/// The permissions document of `subject` (grant `name`) in domains 0..kMaxSecuredDomain,
/// valid over `validity`, default DENY.
std::string PermissionsXml(const std::string& name, const std::string& subject,
                           const Grants& grants, const Validity& validity);

/// Paths of the files a secured participant is configured with.
struct SecurityFiles {
  std::string identity_ca;     ///< PEM certificate of the identity CA.
  std::string certificate;     ///< PEM identity certificate.
  std::string private_key;     ///< PEM private key of the certificate (mode 0600).
  std::string permissions_ca;  ///< PEM certificate of the permissions CA.
  std::string governance;      ///< S/MIME governance document.
  std::string permissions;     ///< S/MIME permissions document.
};

/// The `<CycloneDDS><Domain id="any"><Security>` fragment for `files` (absolute paths), with
/// the builtin plugins loaded from `plugin_dir`. Cyclone merges it with other fragments of a
/// configuration list ("A,B").
std::string CycloneSecurityXml(const SecurityFiles& files, const std::string& plugin_dir);

/// The same settings as DDS Security participant properties (dds.sec.auth.*, dds.sec.access.*,
/// dds.sec.crypto.*), name and value, for a participant's QoS: one process can then hold
/// participants of different identities in one domain.
std::vector<std::pair<std::string, std::string>> ParticipantProperties(
    const SecurityFiles& files, const std::string& plugin_dir);

/// The directory of Debian's Cyclone DDS Security plugins (libdds_security_*.so), which is not
/// on the library search path.
std::string DefaultPluginDir();

}  // namespace swarm::security
