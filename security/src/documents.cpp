#include "swarm/security/documents.hpp"

#include <ctime>
#include <sstream>

namespace swarm::security {
namespace {

constexpr const char* kXsi = "http://www.w3.org/2001/XMLSchema-instance";
constexpr const char* kSchemaBase = "http://www.omg.org/spec/DDS-SECURITY/20170901/";

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Domains() {
  return "<domains><id_range><min>0</min><max>" + std::to_string(kMaxSecuredDomain) +
         "</max></id_range></domains>";
}

/// "2026-12-15T16:00:00", UTC (how DDS Security dates read without a zone).
std::string IsoUtc(Clock::time_point t) {
  const std::time_t tt = Clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

void WriteRules(std::ostringstream& x, const char* kind, const std::vector<TopicGrant>& grants) {
  for (const TopicGrant& g : grants) {
    x << "      <" << kind << "><topics>";
    for (const std::string& t : g.topics) x << "<topic>" << Escape(t) << "</topic>";
    x << "</topics><partitions>";
    for (const std::string& p : g.partitions) x << "<partition>" << Escape(p) << "</partition>";
    x << "</partitions></" << kind << ">\n";
  }
}

}  // namespace

const char* ToString(DataProtection protection) {
  return protection == DataProtection::kSign ? "SIGN" : "ENCRYPT";
}

DataProtection ParseDataProtection(const std::string& text) {
  if (text == "sign" || text == "SIGN") return DataProtection::kSign;
  if (text == "encrypt" || text == "ENCRYPT") return DataProtection::kEncrypt;
  throw SecurityError("data protection '" + text + "': expected sign or encrypt");
}

std::string GovernanceXml(DataProtection data) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<dds xmlns:xsi=\"" << kXsi << "\" xsi:noNamespaceSchemaLocation=\"" << kSchemaBase
    << "omg_shared_ca_governance.xsd\">\n"
    << "  <domain_access_rules>\n    <domain_rule>\n      " << Domains() << "\n"
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n        <topic_rule>\n"
    << "          <topic_expression>*</topic_expression>\n"
    << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
    << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
    << "          <enable_read_access_control>true</enable_read_access_control>\n"
    << "          <enable_write_access_control>true</enable_write_access_control>\n"
    // Submessages are already covered by the signed RTPS message.
    << "          <metadata_protection_kind>NONE</metadata_protection_kind>\n"
    << "          <data_protection_kind>" << ToString(data) << "</data_protection_kind>\n"
    << "        </topic_rule>\n      </topic_access_rules>\n"
    << "    </domain_rule>\n  </domain_access_rules>\n</dds>\n";
  return x.str();
}

std::string PermissionsXml(const std::string& name, const std::string& subject,
                           const Grants& grants, const Validity& validity) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<dds xmlns:xsi=\"" << kXsi << "\" xsi:noNamespaceSchemaLocation=\"" << kSchemaBase
    << "omg_shared_ca_permissions.xsd\">\n"
    << "  <permissions>\n  <grant name=\"" << Escape(name) << "\">\n"
    << "    <subject_name>" << Escape(subject) << "</subject_name>\n"
    << "    <validity><not_before>" << IsoUtc(validity.not_before) << "</not_before><not_after>"
    << IsoUtc(validity.not_after) << "</not_after></validity>\n"
    << "    <allow_rule>\n      " << Domains() << "\n";
  WriteRules(x, "publish", grants.publish);
  WriteRules(x, "subscribe", grants.subscribe);
  x << "    </allow_rule>\n    <default>DENY</default>\n  </grant>\n  </permissions>\n</dds>\n";
  return x.str();
}

std::string CycloneSecurityXml(const SecurityFiles& f, const std::string& plugin_dir) {
  auto library = [&](const char* name, const char* init, const char* fini) {
    return "<Library path=\"" + Escape(plugin_dir + "/libdds_security_" + name + ".so") +
           "\" initFunction=\"" + init + "\" finalizeFunction=\"" + fini + "\"/>";
  };
  auto file = [](const char* tag, const std::string& path) {
    return std::string("<") + tag + ">file:" + Escape(path) + "</" + tag + ">";
  };
  return "<CycloneDDS><Domain id=\"any\"><Security><Authentication>" +
         library("auth", "init_authentication", "finalize_authentication") +
         file("IdentityCA", f.identity_ca) + file("IdentityCertificate", f.certificate) +
         file("PrivateKey", f.private_key) + "</Authentication><AccessControl>" +
         library("ac", "init_access_control", "finalize_access_control") +
         file("PermissionsCA", f.permissions_ca) + file("Governance", f.governance) +
         file("Permissions", f.permissions) + "</AccessControl><Cryptographic>" +
         library("crypto", "init_crypto", "finalize_crypto") +
         "</Cryptographic></Security></Domain></CycloneDDS>";
}

std::vector<std::pair<std::string, std::string>> ParticipantProperties(
    const SecurityFiles& f, const std::string& plugin_dir) {
  auto lib = [&](const char* name) { return plugin_dir + "/libdds_security_" + name + ".so"; };
  return {{"dds.sec.auth.library.path", lib("auth")},
          {"dds.sec.auth.library.init", "init_authentication"},
          {"dds.sec.auth.library.finalize", "finalize_authentication"},
          {"dds.sec.auth.identity_ca", "file:" + f.identity_ca},
          {"dds.sec.auth.identity_certificate", "file:" + f.certificate},
          {"dds.sec.auth.private_key", "file:" + f.private_key},
          {"dds.sec.access.library.path", lib("ac")},
          {"dds.sec.access.library.init", "init_access_control"},
          {"dds.sec.access.library.finalize", "finalize_access_control"},
          {"dds.sec.access.permissions_ca", "file:" + f.permissions_ca},
          {"dds.sec.access.governance", "file:" + f.governance},
          {"dds.sec.access.permissions", "file:" + f.permissions},
          {"dds.sec.crypto.library.path", lib("crypto")},
          {"dds.sec.crypto.library.init", "init_crypto"},
          {"dds.sec.crypto.library.finalize", "finalize_crypto"}};
}

std::string DefaultPluginDir() { return SWARM_DDS_SECURITY_PLUGIN_DIR; }

}  // namespace swarm::security
