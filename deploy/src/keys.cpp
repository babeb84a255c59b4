#include "swarm/deploy/keys.hpp"

namespace swarm::deploy {
namespace {

namespace fs = std::filesystem;
using runtime::Role;
using Kind = ProcessSpec::Kind;

Role RoleOf(Kind kind) {
  switch (kind) {
    case Kind::kCoordinator:
      return Role::kCoordinator;
    case Kind::kSimworld:
    case Kind::kMocap:
      return Role::kWorld;
    case Kind::kRecorder:
      return Role::kRecorder;
    case Kind::kAgent:
      return Role::kAgent;
    case Kind::kDriver:
      return Role::kDriver;
  }
  return Role::kViewer;
}

void CopyFile(const fs::path& from, const fs::path& to, const char* what, bool secret) {
  const std::string text = security::ReadTextFile(from, what);
  if (secret) {
    security::WriteSecretFile(to, text);
  } else {
    security::WritePublicFile(to, text);
  }
}

}  // namespace

std::vector<runtime::ProcessIdentity> DeploymentIdentities(const Deployment& d) {
  std::vector<runtime::ProcessIdentity> ids;
  for (const HostSpec& h : d.hosts) {
    for (const ProcessSpec& p : h.run) {
      ids.push_back({ProcessName(p), RoleOf(p.kind), p.ids, h.name});  // ids: agents, drivers
    }
  }
  return ids;
}

runtime::ProcessIdentity OperatorIdentity() { return {"estop", Role::kEstop}; }

IssuedKeys IssueDeploymentKeys(const security::Keystore& store, const Deployment& d,
                               security::DataProtection data, int days) {
  IssuedKeys issued;
  issued.new_keystore = security::OpenOrInitKeystore(store, d.name, security::kDefaultCaDays);
  issued.identities = DeploymentIdentities(d);
  issued.identities.push_back(OperatorIdentity());
  issued.validity = runtime::IssueKeys(store, issued.identities, d.name, data, days);
  return issued;
}

int WriteHostKeys(const security::Keystore& store, const HostSpec& host, const fs::path& dir) {
  fs::remove_all(dir);
  const security::Keystore out(dir);
  fs::create_directories(out.dir());
  CopyFile(store.identity_ca_cert(), out.identity_ca_cert(), "identity CA certificate", false);
  CopyFile(store.permissions_ca_cert(), out.permissions_ca_cert(), "permissions CA certificate",
           false);
  CopyFile(store.governance(), out.governance(), "governance document", false);
  int written = 3;
  for (const ProcessSpec& p : host.run) {
    const std::string name = ProcessName(p);
    const security::SecurityFiles from = store.files(name);
    const fs::path to = out.identity_dir(name);
    fs::create_directories(to);
    CopyFile(from.certificate, to / "cert.pem", "identity certificate", false);
    CopyFile(from.private_key, to / "key.pem", "private key", true);
    CopyFile(from.permissions, to / "permissions.p7s", "permissions document", false);
    written += 3;
  }
  return written;
}

}  // namespace swarm::deploy
