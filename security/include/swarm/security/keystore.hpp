#pragma once
/// @file A keystore directory (what `swarm keys` writes) and its files:
///
///   DIR/identity_ca.pem, DIR/identity_ca.key        identity CA (key 0600, stays here)
///   DIR/permissions_ca.pem, DIR/permissions_ca.key  permissions CA (key 0600, stays here)
///   DIR/governance.xml, DIR/governance.p7s          governance, signed by the permissions CA
///   DIR/identities/NAME/cert.pem, key.pem           one identity (key 0600)
///   DIR/identities/NAME/permissions.xml, .p7s       its permissions, signed by the permissions CA
///
/// Private keys are written with mode 0600 and never printed.

#include <filesystem>
#include <string>

#include "swarm/security/documents.hpp"
#include "swarm/security/pki.hpp"

namespace swarm::security {

/// Default validity: CAs outlive the identities they issue, so re-issuing (rotation) needs no
/// new CA.
inline constexpr int kDefaultCaDays = 3650;
inline constexpr int kDefaultIdentityDays = 365;

/// Paths in a keystore directory.
class Keystore {
 public:
  explicit Keystore(std::filesystem::path dir) : dir_(std::move(dir)) {}
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path identity_ca_cert() const { return dir_ / "identity_ca.pem"; }
  std::filesystem::path identity_ca_key() const { return dir_ / "identity_ca.key"; }
  std::filesystem::path permissions_ca_cert() const { return dir_ / "permissions_ca.pem"; }
  std::filesystem::path permissions_ca_key() const { return dir_ / "permissions_ca.key"; }
  std::filesystem::path governance() const { return dir_ / "governance.p7s"; }
  std::filesystem::path identity_dir(const std::string& name) const {
    return dir_ / "identities" / name;
  }
  /// The files a participant with identity `name` is configured with (absolute paths).
  SecurityFiles files(const std::string& name) const;

 private:
  std::filesystem::path dir_;
};

/// Creates `dir` (if needed) with a new identity CA and permissions CA whose subjects are
/// "CN=swarm identity CA,O=`organization`" and "CN=swarm permissions CA,O=...". Refuses
/// (SecurityError) when a CA is already there: re-running must not orphan issued identities.
void InitKeystore(const Keystore& store, const std::string& organization, int days);

/// Initialises `store` like InitKeystore when it holds no CA; otherwise checks that it is a
/// whole keystore of `organization` that can still issue: both CA keys there (not a host's copy
/// without them), both CA subjects "CN=swarm ... CA,O=`organization`", both CAs valid now.
/// Returns true when it created the CAs; throws SecurityError naming the keystore and what does
/// not fit.
bool OpenOrInitKeystore(const Keystore& store, const std::string& organization, int ca_days);

/// Writes governance.xml and its signature governance.p7s (replacing them).
void WriteGovernance(const Keystore& store, DataProtection data);

/// Issues identity `name` (a new key and a certificate for `subject` from the identity CA)
/// and its permissions document signed by the permissions CA, replacing an older one.
void IssueIdentity(const Keystore& store, const std::string& name, const std::string& subject,
                   const Grants& grants, const Validity& validity);

/// The contents of `path`; throws SecurityError naming `what` and the path when it cannot be
/// read (missing, unreadable).
std::string ReadTextFile(const std::filesystem::path& path, const std::string& what);

/// Writes `text` to `path` with mode 0600 (an existing file's mode is reset too).
void WriteSecretFile(const std::filesystem::path& path, const std::string& text);

/// Writes `text` to `path` with mode 0644.
void WritePublicFile(const std::filesystem::path& path, const std::string& text);

}  // namespace swarm::security
