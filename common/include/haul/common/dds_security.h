#pragma once
// DDS Security for haul's participants (deploy/security/README.md): which files a role uses, and
// a check of them with OpenSSL before Fast DDS sees them, because Fast DDS rejects a bad file
// with a message that names neither the file nor the reason, and because Fast DDS 2.9.1 (as
// Debian ships it) accepts permissions signed by any certificate that chains to the permissions
// CA (CVE-2023-24010), which haul refuses.
//
//   const haul::dds::SecurityFiles files = haul::dds::SecurityFilesFor("/etc/haul/security",
//                                                                      haul::dds::AgentRole(3));
//   haul::dds::CheckSecurityFiles(files, std::time(nullptr));  // throws DdsError naming the file
//
// haul::dds::Participant does both when ParticipantOptions::security.enabled is set.

#include <cstdint>
#include <string>
#include <vector>

#include "haul/common/dds.h"  // the roles, DdsError

namespace haul::dds {

// One role's files in a security folder made by deploy/security/haul-security.
struct SecurityFiles {
  std::string identity_ca;     // DIR/identity_ca.cert.pem: signs every participant certificate
  std::string permissions_ca;  // DIR/permissions_ca.cert.pem: signs governance and permissions
  std::string governance;      // DIR/governance.p7s: the domain's rules, signed
  std::string certificate;     // DIR/ROLE/cert.pem: this participant's identity
  std::string private_key;     // DIR/ROLE/key.pem
  std::string permissions;     // DIR/ROLE/permissions.p7s: what this identity may do, signed
};
SecurityFiles SecurityFilesFor(const std::string& dir, const std::string& role);

// The files that every role of a security folder needs (checked when a team file is loaded).
std::vector<std::string> SharedSecurityFiles(const std::string& dir);

// DDS domain ids as a governance or permissions document lists them: single ids and ranges.
struct DomainRange {
  uint32_t min = 0;
  uint32_t max = 0;
};

// What a checked permissions document grants (from its first grant), and the domains its
// governance rules cover.
struct Grant {
  std::string subject_name;            // as written, e.g. "CN=agent-3,O=haul square4"
  std::vector<std::string> publish;    // topic expressions (fnmatch), e.g. "haul/robot/3/status"
  std::vector<std::string> subscribe;  // topic expressions
  std::vector<DomainRange> domains;    // of the grant's allow rules
  std::vector<DomainRange> governance_domains;  // of the governance's domain rules
};

// Checks `files` as Fast DDS would and more, at time `now_unix_s`, and returns the grant of the
// permissions document. Throws DdsError naming the file and what is wrong with it:
//   - missing or unreadable, not a PEM certificate or key, not an S/MIME signed document;
//   - a certificate (either CA's, or the participant's) not yet valid or expired;
//   - the participant's certificate not signed by the identity CA;
//   - the private key not the certificate's;
//   - governance or permissions not signed by the permissions CA itself (PKCS7_NOINTERN: the
//     CVE-2023-24010 fix that Fast DDS 2.9.1 lacks), or changed after they were signed;
//   - permissions whose grant is for another subject than the certificate's;
//   - one CA for both identities and permissions.
Grant CheckSecurityFiles(const SecurityFiles& files, int64_t now_unix_s);

// True when `topic` matches one of the topic expressions (fnmatch, as Fast DDS matches them).
bool GrantCovers(const std::vector<std::string>& expressions, const std::string& topic);
bool DomainsCover(const std::vector<DomainRange>& domains, uint32_t domain_id);

// Throws DdsError naming the file when the governance or the permissions of `grant` do not
// cover `domain_id` (they are made for one domain: haul-security ... --domain ID).
void CheckDomain(const SecurityFiles& files, const Grant& grant, uint32_t domain_id);

}  // namespace haul::dds
