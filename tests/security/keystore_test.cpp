// The keystore directory: modes, refusal to re-initialise, and issued files that verify.
#include "swarm/security/keystore.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <tuple>

#include "support/files.hpp"

namespace swarm::security {
namespace {
namespace fs = std::filesystem;

mode_t Mode(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 0777;
}

TEST(Keystore, InitWritesCaKeysOwnerOnlyAndRefusesASecondInit) {
  const Keystore store(testing::TestDir("keystore_init") / "keys");
  InitKeystore(store, "lab", 10);
  EXPECT_EQ(Mode(store.identity_ca_key()), 0600u);
  EXPECT_EQ(Mode(store.permissions_ca_key()), 0600u);
  EXPECT_EQ(Mode(store.identity_ca_cert()), 0644u);
  const std::string ca = ReadTextFile(store.identity_ca_cert(), "identity CA");
  EXPECT_EQ(CertificateSubject(ca), "CN=swarm identity CA,O=lab");
  EXPECT_THROW(InitKeystore(store, "lab", 10), SecurityError);
  EXPECT_EQ(ReadTextFile(store.identity_ca_cert(), "identity CA"), ca);  // untouched
}

TEST(Keystore, IssuedIdentityVerifiesAndItsPermissionsAreSignedByThePermissionsCa) {
  const Keystore store(testing::TestDir("keystore_issue"));
  InitKeystore(store, "lab", 10);
  WriteGovernance(store, DataProtection::kEncrypt);
  const Grants grants{{{{"swarm/command"}, {"robot-3"}}}, {{{"swarm/pose"}, {"*"}}}};
  IssueIdentity(store, "agent-3", "CN=agent-3,O=exp", grants, ValidFor(5));
  const SecurityFiles f = store.files("agent-3");
  EXPECT_TRUE(fs::path(f.certificate).is_absolute());
  EXPECT_EQ(Mode(f.private_key), 0600u);
  const auto read = [](const std::string& p) { return ReadTextFile(p, "file"); };
  EXPECT_NO_THROW(VerifyCertificate(read(f.identity_ca), read(f.certificate), read(f.private_key)));
  const std::string permissions = VerifySmime(read(f.permissions_ca), read(f.permissions));
  EXPECT_NE(permissions.find("<subject_name>CN=agent-3,O=exp</subject_name>"), std::string::npos);
  EXPECT_NE(permissions.find("<partition>robot-3</partition>"), std::string::npos);
  EXPECT_NE(
      VerifySmime(read(f.permissions_ca), read(f.governance)).find("ENCRYPT</data_protection"),
      std::string::npos);
  // The permissions CA signs documents; the identity CA does not.
  EXPECT_THROW(VerifySmime(read(f.identity_ca), read(f.permissions)), SecurityError);
}

TEST(Keystore, ReissueReplacesKeyAndKeepsTheModeOwnerOnly) {
  const Keystore store(testing::TestDir("keystore_reissue"));
  InitKeystore(store, "lab", 10);
  IssueIdentity(store, "coordinator", "CN=coordinator,O=exp", {}, ValidFor(5));
  const fs::path key = store.files("coordinator").private_key;
  const std::string first = ReadTextFile(key, "key");
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write | fs::perms::others_read);
  IssueIdentity(store, "coordinator", "CN=coordinator,O=exp", {}, ValidFor(5));
  EXPECT_NE(ReadTextFile(key, "key"), first);
  EXPECT_EQ(Mode(key), 0600u);
}

TEST(Keystore, IssueWithoutCaNamesTheMissingFile) {
  const Keystore store(testing::TestDir("keystore_missing"));
  try {
    IssueIdentity(store, "x", "CN=x,O=y", {}, ValidFor(1));
    FAIL() << "issued without a CA";
  } catch (const SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("identity_ca"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot read"), std::string::npos) << e.what();
  }
}

/// What OpenOrInitKeystore throws, or "" if it returns; `created` gets its result.
std::string OpenOrInitError(const Keystore& store, const std::string& organization,
                            bool* created = nullptr) {
  try {
    const bool c = OpenOrInitKeystore(store, organization, 10);
    if (created != nullptr) *created = c;
    return "";
  } catch (const SecurityError& e) {
    return e.what();
  }
}

TEST(Keystore, OpenOrInitCreatesOnceThenKeepsTheCasOfTheSameOrganisationOnly) {
  const Keystore store(testing::TestDir("keystore_open") / "keys");
  bool created = false;
  EXPECT_EQ(OpenOrInitError(store, "lab", &created), "");
  EXPECT_TRUE(created);
  const std::string ca = ReadTextFile(store.identity_ca_cert(), "identity CA");
  EXPECT_EQ(OpenOrInitError(store, "lab", &created), "");
  EXPECT_FALSE(created);
  EXPECT_EQ(ReadTextFile(store.identity_ca_cert(), "identity CA"), ca);  // kept
  const std::string other = OpenOrInitError(store, "field");
  EXPECT_NE(other.find("keystore '" + store.dir().string() + "'"), std::string::npos) << other;
  EXPECT_NE(other.find("'CN=swarm identity CA,O=lab', not 'CN=swarm identity CA,O=field'"),
            std::string::npos)
      << other;
  // A copy with the certificates only (a host's key directory) is refused, and left so.
  fs::remove(store.permissions_ca_key());
  const std::string half = OpenOrInitError(store, "lab");
  EXPECT_NE(half.find("no permissions CA key permissions_ca.key"), std::string::npos) << half;
  EXPECT_FALSE(fs::exists(store.permissions_ca_key()));
}

TEST(Keystore, OpenOrInitRefusesExpiredCas) {
  const Keystore store(testing::TestDir("keystore_expired"));
  const auto now = Clock::now();
  const Validity past{now - std::chrono::hours(48), now - std::chrono::hours(24)};
  for (const auto& [cert, key, name] :
       {std::tuple{store.identity_ca_cert(), store.identity_ca_key(), "identity"},
        std::tuple{store.permissions_ca_cert(), store.permissions_ca_key(), "permissions"}}) {
    const Credential ca = CreateCa(std::string("CN=swarm ") + name + " CA,O=lab", past);
    WriteSecretFile(key, ca.key_pem);
    WritePublicFile(cert, ca.cert_pem);
  }
  const std::string error = OpenOrInitError(store, "lab");
  EXPECT_NE(error.find(store.identity_ca_cert().string()), std::string::npos) << error;
  EXPECT_NE(error.find("expired"), std::string::npos) << error;
}

}  // namespace
}  // namespace swarm::security
