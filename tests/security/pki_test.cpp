// Certificates and signatures: what verifies, and each way a file can fail to, with its reason.
#include "swarm/security/pki.hpp"

#include <gtest/gtest.h>

#include <string>

namespace swarm::security {
namespace {

using std::chrono::hours;

const Validity kNow = ValidFor(30);

TEST(Pki, IssuedCertificateVerifiesUnderItsCaWithItsKey) {
  const Credential ca = CreateCa("CN=test identity CA,O=exp", kNow);
  const Credential id = IssueCertificate(ca, "CN=agent-3,O=exp", kNow);
  EXPECT_NO_THROW(VerifyCertificate(ca.cert_pem, id.cert_pem, id.key_pem));
  EXPECT_EQ(CertificateSubject(id.cert_pem), "CN=agent-3,O=exp");
  EXPECT_EQ(CertificateSubject(ca.cert_pem), "CN=test identity CA,O=exp");
  EXPECT_NE(id.key_pem.find("PRIVATE KEY"), std::string::npos);
  EXPECT_EQ(id.cert_pem.find("PRIVATE KEY"), std::string::npos);
}

TEST(Pki, EachKeyAndSerialIsNew) {
  const Credential ca = CreateCa("CN=ca,O=exp", kNow);
  const Credential a = IssueCertificate(ca, "CN=a,O=exp", kNow);
  const Credential b = IssueCertificate(ca, "CN=a,O=exp", kNow);
  EXPECT_NE(a.key_pem, b.key_pem);
  EXPECT_NE(a.cert_pem, b.cert_pem);
}

/// The SecurityError message `f` throws ("" if none).
template <class F>
std::string Refusal(F&& f) {
  try {
    f();
  } catch (const SecurityError& e) {
    return e.what();
  }
  return "";
}

TEST(Pki, CertificateOfAnotherCaIsRefused) {
  const Credential ca = CreateCa("CN=ca,O=exp", kNow);
  const Credential other = CreateCa("CN=ca,O=exp", kNow);  // same name, other key
  const Credential id = IssueCertificate(other, "CN=agent-1,O=exp", kNow);
  const std::string why = Refusal([&] { VerifyCertificate(ca.cert_pem, id.cert_pem); });
  EXPECT_NE(why.find("CN=agent-1,O=exp"), std::string::npos) << why;
  EXPECT_NE(why.find("signature failure"), std::string::npos) << why;
}

TEST(Pki, ExpiredAndNotYetValidCertificatesAreRefused) {
  const auto now = Clock::now();
  const Credential ca = CreateCa("CN=ca,O=exp", ValidFor(3650, now - hours(24 * 400)));
  const Credential old = IssueCertificate(ca, "CN=old,O=exp", ValidFor(1, now - hours(24 * 10)));
  EXPECT_NE(Refusal([&] { VerifyCertificate(ca.cert_pem, old.cert_pem); }).find("expired"),
            std::string::npos);
  EXPECT_NO_THROW(VerifyCertificate(ca.cert_pem, old.cert_pem, {}, now - hours(24 * 10)));
  const Credential future = IssueCertificate(ca, "CN=new,O=exp", ValidFor(5, now + hours(48)));
  EXPECT_NE(Refusal([&] { VerifyCertificate(ca.cert_pem, future.cert_pem); }).find("not yet"),
            std::string::npos);
}

TEST(Pki, KeyOfAnotherCertificateIsRefused) {
  const Credential ca = CreateCa("CN=ca,O=exp", kNow);
  const Credential a = IssueCertificate(ca, "CN=a,O=exp", kNow);
  const Credential b = IssueCertificate(ca, "CN=b,O=exp", kNow);
  EXPECT_NE(Refusal([&] {
              VerifyCertificate(ca.cert_pem, a.cert_pem, b.key_pem);
            }).find("does not belong"),
            std::string::npos);
}

TEST(Pki, SignedDocumentVerifiesAndAnyEditOrOtherSignerIsRefused) {
  const Credential ca = CreateCa("CN=permissions CA,O=exp", kNow);
  const std::string doc = "<dds>\n  <permissions>agent-2 publishes robot-2</permissions>\n</dds>\n";
  const std::string signed_doc = SignSmime(ca, doc);
  EXPECT_NE(signed_doc.find("multipart/signed"), std::string::npos);
  EXPECT_EQ(VerifySmime(ca.cert_pem, signed_doc), doc);

  std::string edited = signed_doc;
  edited.replace(edited.find("robot-2"), 7, "robot-1");
  EXPECT_NE(Refusal([&] { VerifySmime(ca.cert_pem, edited); }).find("does not verify"),
            std::string::npos);

  const Credential other = CreateCa("CN=permissions CA,O=exp", kNow);
  EXPECT_NE(
      Refusal([&] { VerifySmime(ca.cert_pem, SignSmime(other, doc)); }).find("does not verify"),
      std::string::npos);
  EXPECT_NE(Refusal([&] { VerifySmime(ca.cert_pem, doc); }).find("not an S/MIME"),
            std::string::npos);
}

TEST(Pki, MalformedSubjectsAreRefusedWithTheSubject) {
  for (const std::string bad : {"agent-1", "CN=", "CN=a,O=b=c", "=x", "CN=a,,O=b", "XX=a"}) {
    const std::string why = Refusal([&] { CreateCa(bad, kNow); });
    EXPECT_NE(why.find("'" + bad + "'"), std::string::npos) << bad << ": " << why;
  }
}

}  // namespace
}  // namespace swarm::security
