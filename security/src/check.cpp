#include "swarm/security/check.hpp"

#include <ctime>
#include <optional>
#include <regex>

#include "swarm/security/keystore.hpp"

namespace swarm::security {
namespace {

/// The text of the first <tag>...</tag> in `xml`, or "".
std::string Element(const std::string& xml, const std::string& tag) {
  const std::regex re("<" + tag + ">\\s*([^<]*?)\\s*</" + tag + ">");
  std::smatch m;
  return std::regex_search(xml, m, re) ? m[1].str() : std::string();
}

/// "2026-12-15T16:00:00" (UTC) as a time point; nullopt when malformed.
std::optional<Clock::time_point> ParseIsoUtc(const std::string& text) {
  std::tm tm{};
  const char* end = strptime(text.c_str(), "%Y-%m-%dT%H:%M:%S", &tm);
  if (end == nullptr) return std::nullopt;
  return Clock::from_time_t(timegm(&tm));
}

/// "CN=a,O=b" and "CN = a, O = b" compare equal.
std::string WithoutSpaces(std::string s) {
  std::erase(s, ' ');
  return s;
}

/// Runs `f`, prefixing a SecurityError with what and which file.
template <class F>
auto About(const std::string& what, const std::string& path, F&& f) {
  try {
    return f();
  } catch (const SecurityError& e) {
    throw SecurityError(what + " '" + path + "': " + e.what());
  }
}

}  // namespace

CheckedIdentity CheckSecurityFiles(const SecurityFiles& f, Clock::time_point now) {
  const std::string identity_ca = ReadTextFile(f.identity_ca, "identity CA certificate");
  const std::string cert = ReadTextFile(f.certificate, "identity certificate");
  const std::string key = ReadTextFile(f.private_key, "private key");
  const std::string permissions_ca = ReadTextFile(f.permissions_ca, "permissions CA certificate");
  const std::string governance = ReadTextFile(f.governance, "governance document");
  const std::string permissions = ReadTextFile(f.permissions, "permissions document");

  About("identity certificate", f.certificate,
        [&] { VerifyCertificate(identity_ca, cert, key, now); });
  const std::string governance_xml = About("governance document", f.governance,
                                           [&] { return VerifySmime(permissions_ca, governance); });
  const std::string permissions_xml = About("permissions document", f.permissions, [&] {
    return VerifySmime(permissions_ca, permissions);
  });

  CheckedIdentity id{CertificateSubject(cert), Element(governance_xml, "data_protection_kind")};
  const std::string granted = Element(permissions_xml, "subject_name");
  if (WithoutSpaces(granted) != WithoutSpaces(id.subject)) {
    throw SecurityError("permissions document '" + f.permissions + "' is for '" + granted +
                        "', not for this certificate's subject '" + id.subject + "'");
  }
  const auto not_before = ParseIsoUtc(Element(permissions_xml, "not_before"));
  const auto not_after = ParseIsoUtc(Element(permissions_xml, "not_after"));
  if (!not_before || !not_after) {
    throw SecurityError("permissions document '" + f.permissions +
                        "': validity not_before/not_after missing or malformed");
  }
  if (now < *not_before || now > *not_after) {
    throw SecurityError("permissions document '" + f.permissions + "': " +
                        (now > *not_after
                             ? "expired on " + Element(permissions_xml, "not_after")
                             : "not valid before " + Element(permissions_xml, "not_before")) +
                        " (UTC)");
  }
  return id;
}

}  // namespace swarm::security
