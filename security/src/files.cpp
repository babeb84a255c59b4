#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "swarm/security/keystore.hpp"

namespace swarm::security {
namespace fs = std::filesystem;

namespace {

void WriteFile(const fs::path& path, const std::string& text, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0) {
    throw SecurityError("cannot write '" + path.string() + "': " + std::strerror(errno));
  }
  // open's mode applies only to a new file (and the umask): set it on an old one too.
  bool ok = ::fchmod(fd, mode) == 0;
  std::size_t done = 0;
  while (ok && done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) done += static_cast<std::size_t>(n);
  }
  const int saved = errno;
  ::close(fd);
  if (!ok) throw SecurityError("cannot write '" + path.string() + "': " + std::strerror(saved));
}

Credential ReadCredential(const fs::path& cert, const fs::path& key, const char* what) {
  return {ReadTextFile(key, std::string(what) + " key"),
          ReadTextFile(cert, std::string(what) + " certificate")};
}

}  // namespace

SecurityFiles Keystore::files(const std::string& name) const {
  const fs::path root = fs::absolute(dir_);
  const Keystore abs(root);
  const fs::path id = abs.identity_dir(name);
  return {abs.identity_ca_cert().string(), (id / "cert.pem").string(),
          (id / "key.pem").string(),       abs.permissions_ca_cert().string(),
          abs.governance().string(),       (id / "permissions.p7s").string()};
}

std::string ReadTextFile(const fs::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw SecurityError(what + " '" + path.string() + "': cannot read: " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteSecretFile(const fs::path& path, const std::string& text) { WriteFile(path, text, 0600); }

void WritePublicFile(const fs::path& path, const std::string& text) { WriteFile(path, text, 0644); }

void InitKeystore(const Keystore& store, const std::string& organization, int days) {
  for (const fs::path& p : {store.identity_ca_key(), store.permissions_ca_key()}) {
    if (fs::exists(p)) {
      throw SecurityError("'" + p.string() +
                          "' exists: the keystore is already initialised (remove it to start "
                          "over; every identity issued from it must then be re-issued)");
    }
  }
  fs::create_directories(store.dir());
  const Validity validity = ValidFor(days);
  const Credential identity_ca = CreateCa("CN=swarm identity CA,O=" + organization, validity);
  const Credential permissions_ca = CreateCa("CN=swarm permissions CA,O=" + organization, validity);
  WriteSecretFile(store.identity_ca_key(), identity_ca.key_pem);
  WritePublicFile(store.identity_ca_cert(), identity_ca.cert_pem);
  WriteSecretFile(store.permissions_ca_key(), permissions_ca.key_pem);
  WritePublicFile(store.permissions_ca_cert(), permissions_ca.cert_pem);
}

bool OpenOrInitKeystore(const Keystore& store, const std::string& organization, int ca_days) {
  const fs::path certs[] = {store.identity_ca_cert(), store.permissions_ca_cert()};
  const fs::path keys[] = {store.identity_ca_key(), store.permissions_ca_key()};
  const char* names[] = {"identity", "permissions"};
  bool any = false;
  for (int i = 0; i < 2; ++i) any = any || fs::exists(certs[i]) || fs::exists(keys[i]);
  if (!any) {
    InitKeystore(store, organization, ca_days);
    return true;
  }
  const std::string where = "keystore '" + store.dir().string() + "': ";
  for (int i = 0; i < 2; ++i) {
    if (!fs::exists(keys[i])) {
      throw SecurityError(where + "no " + names[i] + " CA key " + keys[i].filename().string() +
                          " (a host's key directory holds only the CA certificates): give the "
                          "keystore that issued it, or a new directory");
    }
    const Credential ca =
        ReadCredential(certs[i], keys[i], (std::string(names[i]) + " CA").c_str());
    const std::string want = "CN=swarm " + std::string(names[i]) + " CA,O=" + organization;
    const std::string subject = CertificateSubject(ca.cert_pem);
    if (subject != want) {
      throw SecurityError(where + "its " + names[i] + " CA is '" + subject + "', not '" + want +
                          "': it belongs to another deployment or scenario; give its own "
                          "keystore, or a new directory");
    }
    try {
      VerifyCertificate(ca.cert_pem, ca.cert_pem, ca.key_pem);
    } catch (const SecurityError& e) {
      throw SecurityError(where + certs[i].string() + ": " + e.what() +
                          " (remove the keystore to start over; every identity must then be "
                          "re-issued)");
    }
  }
  return false;
}

void WriteGovernance(const Keystore& store, DataProtection data) {
  const Credential ca =
      ReadCredential(store.permissions_ca_cert(), store.permissions_ca_key(), "permissions CA");
  const std::string xml = GovernanceXml(data);
  WritePublicFile(store.dir() / "governance.xml", xml);
  WritePublicFile(store.governance(), SignSmime(ca, xml));
}

void IssueIdentity(const Keystore& store, const std::string& name, const std::string& subject,
                   const Grants& grants, const Validity& validity) {
  const Credential identity_ca =
      ReadCredential(store.identity_ca_cert(), store.identity_ca_key(), "identity CA");
  const Credential permissions_ca =
      ReadCredential(store.permissions_ca_cert(), store.permissions_ca_key(), "permissions CA");
  const fs::path dir = store.identity_dir(name);
  fs::create_directories(dir);
  const Credential id = IssueCertificate(identity_ca, subject, validity);
  WriteSecretFile(dir / "key.pem", id.key_pem);
  WritePublicFile(dir / "cert.pem", id.cert_pem);
  const std::string xml = PermissionsXml(name, subject, grants, validity);
  WritePublicFile(dir / "permissions.xml", xml);
  WritePublicFile(dir / "permissions.p7s", SignSmime(permissions_ca, xml));
}

}  // namespace swarm::security
