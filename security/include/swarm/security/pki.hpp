#pragma once
/// @file Certificates and signatures for DDS Security, over OpenSSL's libcrypto: a CA, an
/// identity certificate issued by it, an S/MIME signature of a document, and the checks a
/// process makes on its own files before it joins a secured domain.
///
/// Keys are ECDSA P-256 (Cyclone's DDS:Auth:PKI-DH accepts it and RSA-2048), signatures
/// SHA-256. Subjects are written "CN=agent-3,O=experiment2" (attribute=value, comma
/// separated; the order is kept in the certificate).

#include <chrono>
#include <stdexcept>
#include <string>

namespace swarm::security {

/// Bad key material or a failed check: what and, where known, which file.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Clock = std::chrono::system_clock;

/// The interval a certificate or a permissions grant is valid in.
struct Validity {
  Clock::time_point not_before;
  Clock::time_point not_after;
};

/// Validity from `now` for `days` days (not_before is backdated an hour, for clock skew).
Validity ValidFor(int days, Clock::time_point now = Clock::now());

/// A private key and its certificate, both PEM. The key is secret: never log it.
struct Credential {
  std::string key_pem;
  std::string cert_pem;
};

/// A new self-signed CA certificate (basicConstraints CA:TRUE, keyCertSign) for `subject`.
/// Throws SecurityError on a malformed subject.
Credential CreateCa(const std::string& subject, const Validity& validity);

/// A new key and an end-entity certificate for `subject` signed by `ca`.
Credential IssueCertificate(const Credential& ca, const std::string& subject,
                            const Validity& validity);

/// `document` signed by `signer` as a clear-text S/MIME message (multipart/signed, text
/// mode): the form DDS Security reads governance and permissions documents in.
std::string SignSmime(const Credential& signer, const std::string& document);

/// The signed text of an S/MIME `message` if its signature verifies against the CA
/// certificate `ca_pem`; otherwise throws SecurityError saying why.
std::string VerifySmime(const std::string& ca_pem, const std::string& message);

/// Checks that `cert_pem` is signed by `ca_pem` and valid at `now`, and, when `key_pem` is
/// not empty, that the key belongs to it; throws SecurityError saying why not.
void VerifyCertificate(const std::string& ca_pem, const std::string& cert_pem,
                       const std::string& key_pem = {}, Clock::time_point now = Clock::now());

/// The subject of a PEM certificate, as "CN=agent-3,O=experiment2".
std::string CertificateSubject(const std::string& cert_pem);

}  // namespace swarm::security
