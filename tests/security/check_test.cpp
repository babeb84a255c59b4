// The start-up check of a process's security files: a valid identity passes; each way to get
// in with the wrong files is refused, naming the file and the reason.
#include "swarm/security/check.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/files.hpp"
#include "swarm/security/keystore.hpp"

namespace swarm::security {
namespace {
namespace fs = std::filesystem;
using std::chrono::hours;

const Grants kAgent2{{{{"swarm/command"}, {"robot-2"}}}, {}};
const Grants kAgent1{{{{"swarm/command"}, {"robot-1"}}}, {}};

Keystore MakeStore(const std::string& name, const Validity& validity = ValidFor(5)) {
  Keystore store(testing::TestDir(name));
  InitKeystore(store, "lab", 10);
  WriteGovernance(store, DataProtection::kSign);
  IssueIdentity(store, "agent-1", "CN=agent-1,O=exp", kAgent1, ValidFor(5));
  IssueIdentity(store, "agent-2", "CN=agent-2,O=exp", kAgent2, validity);
  return store;
}

std::string Refusal(const SecurityFiles& f) {
  try {
    CheckSecurityFiles(f);
  } catch (const SecurityError& e) {
    return e.what();
  }
  return "";
}

void ExpectRefused(const SecurityFiles& f, const std::string& file, const std::string& reason) {
  const std::string why = Refusal(f);
  EXPECT_NE(why.find(file), std::string::npos) << why;
  EXPECT_NE(why.find(reason), std::string::npos) << why;
}

TEST(SecurityCheck, IssuedIdentityPassesAndSaysWhoItIs) {
  const Keystore store = MakeStore("check_valid");
  const CheckedIdentity id = CheckSecurityFiles(store.files("agent-2"));
  EXPECT_EQ(id.subject, "CN=agent-2,O=exp");
  EXPECT_EQ(id.data_protection, "SIGN");
}

TEST(SecurityCheck, MissingFileIsNamed) {
  const Keystore store = MakeStore("check_missing");
  SecurityFiles f = store.files("agent-2");
  fs::remove(f.governance);
  ExpectRefused(f, f.governance, "governance document");
  ExpectRefused(f, f.governance, "cannot read");
}

TEST(SecurityCheck, CertificateOfAnotherCaIsRefused) {
  const Keystore store = MakeStore("check_ca");
  const Keystore other = MakeStore("check_ca_other");
  SecurityFiles f = store.files("agent-2");
  const SecurityFiles foreign = other.files("agent-2");
  f.certificate = foreign.certificate;
  f.private_key = foreign.private_key;
  ExpectRefused(f, foreign.certificate, "not valid under CA");
}

TEST(SecurityCheck, ExpiredCertificateIsRefused) {
  const Keystore store = MakeStore("check_expired", ValidFor(1, Clock::now() - hours(24 * 10)));
  const SecurityFiles f = store.files("agent-2");
  ExpectRefused(f, f.certificate, "expired");
}

TEST(SecurityCheck, PermissionsEditedAfterSigningAreRefused) {
  const Keystore store = MakeStore("check_edited");
  const SecurityFiles f = store.files("agent-2");
  std::string text = ReadTextFile(f.permissions, "permissions");
  text.replace(text.find("robot-2"), 7, "robot-1");
  WritePublicFile(f.permissions, text);
  ExpectRefused(f, f.permissions, "does not verify");
}

TEST(SecurityCheck, PermissionsOfAnotherIdentityAreRefused) {
  const Keystore store = MakeStore("check_other_identity");
  SecurityFiles f = store.files("agent-2");
  f.permissions = store.files("agent-1").permissions;
  ExpectRefused(f, f.permissions, "is for 'CN=agent-1,O=exp', not for this certificate's subject");
}

TEST(SecurityCheck, PermissionsSignedByTheIdentityCaAreRefused) {
  const Keystore store = MakeStore("check_wrong_signer");
  SecurityFiles f = store.files("agent-2");
  f.permissions_ca = f.identity_ca;  // the documents were signed by the permissions CA
  ExpectRefused(f, f.governance, "does not verify");
}

}  // namespace
}  // namespace swarm::security
