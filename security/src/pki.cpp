#include "swarm/security/pki.hpp"

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <memory>
#include <vector>

namespace swarm::security {
namespace {

template <auto Free>
struct Deleter {
  template <class T>
  void operator()(T* p) const noexcept {
    Free(p);
  }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO_free_all>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509_free>>;
using Name = std::unique_ptr<X509_NAME, Deleter<X509_NAME_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7_free>>;
using Bignum = std::unique_ptr<BIGNUM, Deleter<BN_free>>;
using Ext = std::unique_ptr<X509_EXTENSION, Deleter<X509_EXTENSION_free>>;

/// `what` and OpenSSL's newest queued error, which is then cleared.
[[noreturn]] void Fail(const std::string& what) {
  const unsigned long code = ERR_get_error();
  std::string detail;
  if (code != 0) {
    char buf[256];
    ERR_error_string_n(code, buf, sizeof buf);
    detail = std::string(": ") + buf;
  }
  ERR_clear_error();
  throw SecurityError(what + detail);
}

template <class T>
T* Must(T* p, const char* what) {
  if (p == nullptr) Fail(what);
  return p;
}

void Must(int ok, const char* what) {
  if (ok <= 0) Fail(what);
}

Bio MemoryBio(const std::string& text) {
  return Bio(Must(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())), "BIO_new_mem_buf"));
}

std::string Drain(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<std::size_t>(n));
}

Key NewKey() { return Key(Must(EVP_EC_gen("P-256"), "generating a P-256 key")); }

Key ReadKey(const std::string& pem) {
  Bio bio = MemoryBio(pem);
  return Key(
      Must(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr), "not a PEM private key"));
}

Cert ReadCert(const std::string& pem, const char* what) {
  Bio bio = MemoryBio(pem);
  X509* cert = PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr);
  if (cert == nullptr) Fail(std::string(what) + " is not a PEM certificate");
  return Cert(cert);
}

std::string KeyPem(EVP_PKEY* key) {
  Bio bio(Must(BIO_new(BIO_s_mem()), "BIO_new"));
  Must(PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr),
       "PEM_write_bio_PrivateKey");
  return Drain(bio.get());
}

std::string CertPem(X509* cert) {
  Bio bio(Must(BIO_new(BIO_s_mem()), "BIO_new"));
  Must(PEM_write_bio_X509(bio.get(), cert), "PEM_write_bio_X509");
  return Drain(bio.get());
}

/// "CN=a,O=b" as an X509_NAME, entries in order. Values may not contain ',' '=' or quotes:
/// DDS Security compares subjects as such strings.
Name ParseSubject(const std::string& subject) {
  Name name(Must(X509_NAME_new(), "X509_NAME_new"));
  std::size_t start = 0;
  while (start <= subject.size()) {
    const std::size_t end = std::min(subject.find(',', start), subject.size());
    const std::string part = subject.substr(start, end - start);
    const std::size_t eq = part.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == part.size() ||
        part.find_first_of("=\"\\+;<>", eq + 1) != std::string::npos) {
      throw SecurityError("subject '" + subject + "': '" + part +
                          "' is not ATTRIBUTE=VALUE (values without , = \" \\ + ; < >)");
    }
    const std::string value = part.substr(eq + 1);
    if (X509_NAME_add_entry_by_txt(name.get(), part.substr(0, eq).c_str(), MBSTRING_UTF8,
                                   reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1,
                                   0) != 1) {
      Fail("subject '" + subject + "': unknown attribute '" + part.substr(0, eq) + "'");
    }
    start = end + 1;
  }
  return name;
}

void AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  Ext ext(Must(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value), "X509V3_EXT_conf_nid"));
  Must(X509_add_ext(cert, ext.get(), -1), "X509_add_ext");
}

/// A certificate for `key` and `subject`, issued by `issuer` (null: self-signed) and signed
/// with `issuer_key`.
Cert MakeCert(EVP_PKEY* key, const std::string& subject, X509* issuer, EVP_PKEY* issuer_key,
              const Validity& v, bool ca) {
  Cert cert(Must(X509_new(), "X509_new"));
  Must(X509_set_version(cert.get(), X509_VERSION_3), "X509_set_version");
  unsigned char serial[16];
  Must(RAND_bytes(serial, sizeof serial), "RAND_bytes");
  serial[0] &= 0x7f;  // positive
  Bignum bn(Must(BN_bin2bn(serial, sizeof serial, nullptr), "BN_bin2bn"));
  Must(BN_to_ASN1_INTEGER(bn.get(), X509_get_serialNumber(cert.get())) != nullptr ? 1 : 0,
       "BN_to_ASN1_INTEGER");
  Must(ASN1_TIME_set(X509_getm_notBefore(cert.get()), Clock::to_time_t(v.not_before)) != nullptr
           ? 1
           : 0,
       "ASN1_TIME_set");
  Must(ASN1_TIME_set(X509_getm_notAfter(cert.get()), Clock::to_time_t(v.not_after)) != nullptr ? 1
                                                                                               : 0,
       "ASN1_TIME_set");
  const Name name = ParseSubject(subject);
  Must(X509_set_subject_name(cert.get(), name.get()), "X509_set_subject_name");
  X509* const signer = issuer != nullptr ? issuer : cert.get();
  Must(X509_set_issuer_name(cert.get(), X509_get_subject_name(signer)), "X509_set_issuer_name");
  Must(X509_set_pubkey(cert.get(), key), "X509_set_pubkey");
  if (ca) {
    AddExtension(cert.get(), signer, NID_basic_constraints, "critical,CA:TRUE");
    AddExtension(cert.get(), signer, NID_key_usage,
                 "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    AddExtension(cert.get(), signer, NID_basic_constraints, "critical,CA:FALSE");
    AddExtension(cert.get(), signer, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  AddExtension(cert.get(), signer, NID_subject_key_identifier, "hash");
  Must(X509_sign(cert.get(), issuer_key, EVP_sha256()), "X509_sign");
  return cert;
}

std::string Describe(int x509_error) { return X509_verify_cert_error_string(x509_error); }

}  // namespace

Validity ValidFor(int days, Clock::time_point now) {
  return {now - std::chrono::hours(1), now + std::chrono::hours(24) * days};
}

Credential CreateCa(const std::string& subject, const Validity& validity) {
  Key key = NewKey();
  Cert cert = MakeCert(key.get(), subject, nullptr, key.get(), validity, true);
  return {KeyPem(key.get()), CertPem(cert.get())};
}

Credential IssueCertificate(const Credential& ca, const std::string& subject,
                            const Validity& validity) {
  Key ca_key = ReadKey(ca.key_pem);
  Cert ca_cert = ReadCert(ca.cert_pem, "the CA certificate");
  Key key = NewKey();
  Cert cert = MakeCert(key.get(), subject, ca_cert.get(), ca_key.get(), validity, false);
  return {KeyPem(key.get()), CertPem(cert.get())};
}

std::string SignSmime(const Credential& signer, const std::string& document) {
  Key key = ReadKey(signer.key_pem);
  Cert cert = ReadCert(signer.cert_pem, "the signer's certificate");
  constexpr int kFlags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Bio in = MemoryBio(document);
  Pkcs7 p7(Must(PKCS7_sign(cert.get(), key.get(), nullptr, in.get(), kFlags), "PKCS7_sign"));
  Bio out(Must(BIO_new(BIO_s_mem()), "BIO_new"));
  Bio data = MemoryBio(document);
  Must(SMIME_write_PKCS7(out.get(), p7.get(), data.get(), kFlags), "SMIME_write_PKCS7");
  return Drain(out.get());
}

std::string VerifySmime(const std::string& ca_pem, const std::string& message) {
  Cert ca = ReadCert(ca_pem, "the CA certificate");
  Bio in = MemoryBio(message);
  BIO* content_raw = nullptr;
  PKCS7* raw = SMIME_read_PKCS7(in.get(), &content_raw);
  if (raw == nullptr) Fail("not an S/MIME signed document");
  Pkcs7 p7(raw);
  Bio content(content_raw);
  Store store(Must(X509_STORE_new(), "X509_STORE_new"));
  Must(X509_STORE_add_cert(store.get(), ca.get()), "X509_STORE_add_cert");
  Bio out(Must(BIO_new(BIO_s_mem()), "BIO_new"));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    Fail(
        "its signature does not verify against the CA certificate (edited after signing, or "
        "signed by another CA)");
  }
  // Text mode canonicalises line ends to CRLF; give the document back as it was written.
  std::string text = Drain(out.get());
  std::string::size_type at = 0;
  while ((at = text.find("\r\n", at)) != std::string::npos) text.erase(at, 1);
  return text;
}

void VerifyCertificate(const std::string& ca_pem, const std::string& cert_pem,
                       const std::string& key_pem, Clock::time_point now) {
  Cert ca = ReadCert(ca_pem, "the CA certificate");
  Cert cert = ReadCert(cert_pem, "the identity certificate");
  Store store(Must(X509_STORE_new(), "X509_STORE_new"));
  Must(X509_STORE_add_cert(store.get(), ca.get()), "X509_STORE_add_cert");
  StoreCtx ctx(Must(X509_STORE_CTX_new(), "X509_STORE_CTX_new"));
  Must(X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr), "X509_STORE_CTX_init");
  X509_STORE_CTX_set_time(ctx.get(), 0, Clock::to_time_t(now));
  if (X509_verify_cert(ctx.get()) != 1) {
    const std::string why = Describe(X509_STORE_CTX_get_error(ctx.get()));
    ERR_clear_error();
    throw SecurityError("certificate '" + CertificateSubject(cert_pem) +
                        "' is not valid under CA '" + CertificateSubject(ca_pem) + "': " + why);
  }
  if (key_pem.empty()) return;
  Key key = ReadKey(key_pem);
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    throw SecurityError("the private key does not belong to certificate '" +
                        CertificateSubject(cert_pem) + "'");
  }
}

std::string CertificateSubject(const std::string& cert_pem) {
  Cert cert = ReadCert(cert_pem, "the certificate");
  Bio out(Must(BIO_new(BIO_s_mem()), "BIO_new"));
  // RFC 2253 would reverse the order; keep the certificate's order, comma separated.
  Must(X509_NAME_print_ex(out.get(), X509_get_subject_name(cert.get()), 0, XN_FLAG_SEP_COMMA_PLUS),
       "X509_NAME_print_ex");
  return Drain(out.get());
}

}  // namespace swarm::security
