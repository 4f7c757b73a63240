// DDS Security for ARL participants (docs/DEPLOY.md "DDS Security"): one directory per identity,
// made by deploy/security/make-pki.sh, checked here before Fast DDS sees it. Fast DDS 2.9 answers
// most bad security material with only "Cannot create participant due to initialization error",
// so every file is checked first and a problem is reported by file and cause.
#pragma once

#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace arl::dds {

// The files of a --security DIR (one identity).
struct SecurityFiles {
  std::string dir;
  std::string ca() const { return dir + "/ca.pem"; }  // identity CA and permissions CA
  std::string governance() const { return dir + "/governance.smime"; }
  std::string certificate() const { return dir + "/cert.pem"; }
  std::string key() const { return dir + "/key.pem"; }
  std::string permissions() const { return dir + "/permissions.smime"; }
};

// What the checks found: the identity a participant will authenticate as.
struct SecurityIdentity {
  std::string subject;  // RFC 2253, e.g. "CN=worker-1,O=ARL"
  std::string not_after;
};

// Checks DIR's files: each present and readable; ca.pem a CA certificate in its validity period;
// cert.pem signed by it and valid now (the dates are named otherwise); key.pem its private key;
// governance.smime and permissions.smime signed by the CA; the grant's subject_name the
// certificate's subject and its validity covering now. Throws std::runtime_error naming the
// file and the problem.
SecurityIdentity checkSecurityFiles(const std::string& dir);

// Adds the builtin PKI-DH, Access-Permissions and AES-GCM-GMAC plugins with DIR's files to `qos`
// (after checkSecurityFiles). The property names are case-sensitive; see
// ../shared/reference/fast-dds-2.9-notes.md §1.8.
void addSecurityProperties(eprosima::fastdds::dds::DomainParticipantQos& qos,
                           const std::string& dir);

// The help text of --security DIR.
inline constexpr const char* kSecurityOptionHelp =
    "DDS Security: DIR holds ca.pem, governance.smime, cert.pem, key.pem and permissions.smime "
    "of this process's identity (deploy/security/make-pki.sh OUT ROLE makes OUT/ROLE)";

}  // namespace arl::dds
