// The checks of DDS Security files (haul/common/dds_security.h) on a team folder made by
// deploy/security/haul-security, and on copies of it broken one way each with openssl.
#include "haul/common/dds_security.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>

#include "haul/common/dds.h"

namespace haul::dds {
namespace {

std::string g_root;  // a temporary folder: good/ is the team's security folder

int Shell(const std::string& command) { return std::system(command.c_str()); }

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class DdsSecurity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char pattern[] = "/tmp/haul-security-test.XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    g_root = pattern;
    ASSERT_EQ(Shell("bash " HAUL_SECURITY_SCRIPT " team " + g_root +
                    "/good --domain 5 --robots 1,3 --team t >/dev/null"),
              0);
  }
  static void TearDownTestSuite() { Shell("rm -rf " + g_root); }

  // A copy of the good folder to break.
  static std::string Copy(const std::string& name) {
    const std::string dir = g_root + "/" + name;
    EXPECT_EQ(Shell("rm -rf " + dir + " && cp -r " + g_root + "/good " + dir), 0);
    return dir;
  }
  static std::string ErrorOf(const std::string& dir, const std::string& role,
                             int64_t now = std::time(nullptr)) {
    try {
      CheckSecurityFiles(SecurityFilesFor(dir, role), now);
    } catch (const DdsError& e) {
      return e.what();
    }
    return "(no error)";
  }
};

TEST_F(DdsSecurity, TheFilesOfARoleFollowOneNamingConvention) {
  const SecurityFiles f = SecurityFilesFor("/etc/haul/security", AgentRole(3));
  EXPECT_EQ(f.identity_ca, "/etc/haul/security/identity_ca.cert.pem");
  EXPECT_EQ(f.permissions_ca, "/etc/haul/security/permissions_ca.cert.pem");
  EXPECT_EQ(f.governance, "/etc/haul/security/governance.p7s");
  EXPECT_EQ(f.certificate, "/etc/haul/security/agent-3/cert.pem");
  EXPECT_EQ(f.private_key, "/etc/haul/security/agent-3/key.pem");
  EXPECT_EQ(f.permissions, "/etc/haul/security/agent-3/permissions.p7s");
}

// What haul-security grants: robot 3's agent reads robot 3's commands and writes its status.
TEST_F(DdsSecurity, AGoodFolderPassesAndItsGrantsAreThePerRobotTopics) {
  const Grant agent =
      CheckSecurityFiles(SecurityFilesFor(g_root + "/good", "agent-3"), std::time(nullptr));
  EXPECT_EQ(agent.subject_name, "CN=agent-3,O=haul-t");
  EXPECT_EQ(agent.publish, std::vector<std::string>{"haul/robot/3/status"});
  EXPECT_EQ(agent.subscribe, std::vector<std::string>{"haul/robot/3/command"});
  const Grant planner =
      CheckSecurityFiles(SecurityFilesFor(g_root + "/good", kPlannerRole), std::time(nullptr));
  EXPECT_TRUE(GrantCovers(planner.publish, "haul/robot/12/command"));
  EXPECT_FALSE(GrantCovers(planner.publish, "haul/mocap_frame"));
  const Grant bridge =
      CheckSecurityFiles(SecurityFilesFor(g_root + "/good", kBridgeRole), std::time(nullptr));
  EXPECT_EQ(bridge.publish, std::vector<std::string>{"haul/mocap_frame"});
  EXPECT_TRUE(bridge.subscribe.empty());
  EXPECT_FALSE(GrantCovers(agent.subscribe, "haul/robot/31/command"));
}

TEST_F(DdsSecurity, AMissingFileIsNamed) {
  EXPECT_EQ(ErrorOf(g_root + "/good", "agent-9"),
            "DDS Security: " + g_root +
                "/good/agent-9/cert.pem: cannot read this file (make the security folder with "
                "deploy/security/haul-security and install it; deploy/security/README.md)");
}

TEST_F(DdsSecurity, PermissionsSignedByAnotherCaAreRejected) {
  const std::string dir = Copy("other_ca");
  ASSERT_EQ(Shell("bash " HAUL_SECURITY_SCRIPT " init " + g_root + "/rogue >/dev/null"), 0);
  ASSERT_EQ(
      Shell("openssl smime -sign -text -in " + dir + "/agent-3/permissions.xml -out " + dir +
            "/agent-3/permissions.p7s -signer " + g_root +
            "/rogue/permissions_ca.cert.pem -inkey " + g_root + "/rogue/ca/permissions_ca.key.pem"),
      0);
  EXPECT_EQ(ErrorOf(dir, "agent-3"),
            "DDS Security: " + dir + "/agent-3/permissions.p7s: signature does not verify " +
                "against the permissions CA " + dir +
                "/permissions_ca.cert.pem: it was not signed by that CA (signer certificate not "
                "found)");
}

// The attack CVE-2023-24010 is about: a participant signs permissions with its own key.
TEST_F(DdsSecurity, PermissionsSignedByTheParticipantItselfAreRejected) {
  const std::string dir = Copy("self_signed");
  ASSERT_EQ(Shell("openssl smime -sign -text -in " + dir + "/agent-3/permissions.xml -out " + dir +
                  "/agent-3/permissions.p7s -signer " + dir + "/agent-3/cert.pem -inkey " + dir +
                  "/agent-3/key.pem"),
            0);
  EXPECT_NE(ErrorOf(dir, "agent-3")
                .find("/agent-3/permissions.p7s: signature does not verify "
                      "against the permissions CA"),
            std::string::npos)
      << ErrorOf(dir, "agent-3");
}

TEST_F(DdsSecurity, AGovernanceChangedAfterSigningIsRejected) {
  const std::string dir = Copy("tampered");
  // Turn encryption off in the signed text, leaving the signature as it was.
  ASSERT_EQ(Shell("sed -i 's|<allow_unauthenticated_participants>false<|"
                  "<allow_unauthenticated_participants>true<|' " +
                  dir + "/governance.p7s"),
            0);
  ASSERT_NE(Read(dir + "/governance.p7s"), Read(g_root + "/good/governance.p7s"));
  EXPECT_EQ(ErrorOf(dir, "agent-3"),
            "DDS Security: " + dir +
                "/governance.p7s: signature does not verify against the permissions CA " + dir +
                "/permissions_ca.cert.pem: the document was changed after it was signed (digest "
                "failure)");
}

TEST_F(DdsSecurity, AnExpiredCertificateIsRejected) {
  const std::string dir = Copy("expired");
  const std::string a = dir + "/agent-3";
  ASSERT_EQ(
      Shell("openssl req -new -key " + a + "/key.pem -subj /O=haul-t/CN=agent-3 -out " + a +
            "/c.csr && openssl x509 -req -in " + a + "/c.csr -CA " + dir +
            "/identity_ca.cert.pem -CAkey " + dir +
            "/ca/identity_ca.key.pem -set_serial 77 -days -1 -out " + a + "/cert.pem 2>/dev/null"),
      0);
  const std::string error = ErrorOf(dir, "agent-3");
  EXPECT_EQ(error.rfind("DDS Security: " + a + "/cert.pem: certificate expired on ", 0), 0u)
      << error;
  EXPECT_NE(error.find("(issue a new one: haul-security issue)"), std::string::npos) << error;
}

TEST_F(DdsSecurity, ACertificateBeforeItsTimeIsRejected) {
  const std::string error = ErrorOf(g_root + "/good", "agent-3", 1000000000);  // 2001
  EXPECT_EQ(error.rfind("DDS Security: " + g_root +
                            "/good/identity_ca.cert.pem: certificate "
                            "not valid before ",
                        0),
            0u)
      << error;
}

TEST_F(DdsSecurity, ACertificateOfAnotherIdentityCaIsRejected) {
  const std::string dir = Copy("foreign_cert");
  ASSERT_EQ(Shell("bash " HAUL_SECURITY_SCRIPT " team " + g_root +
                  "/foreign --domain 5 --robots 3 --team t >/dev/null"),
            0);
  ASSERT_EQ(Shell("cp " + g_root + "/foreign/agent-3/cert.pem " + g_root +
                  "/foreign/agent-3/key.pem " + dir + "/agent-3/"),
            0);
  EXPECT_EQ(ErrorOf(dir, "agent-3"),
            "DDS Security: " + dir + "/agent-3/cert.pem: not a certificate of the identity CA " +
                dir + "/identity_ca.cert.pem: unable to get local issuer certificate");
}

TEST_F(DdsSecurity, AnotherRolesKeyOrPermissionsAreRejected) {
  const std::string dir = Copy("mixed");
  ASSERT_EQ(Shell("cp " + dir + "/agent-1/key.pem " + dir + "/agent-3/key.pem"), 0);
  EXPECT_EQ(ErrorOf(dir, "agent-3"), "DDS Security: " + dir + "/agent-3/key.pem: not the private " +
                                         "key of " + dir + "/agent-3/cert.pem");
  ASSERT_EQ(Shell("cp " + g_root + "/good/agent-3/key.pem " + dir + "/agent-3/key.pem && cp " +
                  dir + "/agent-1/permissions.p7s " + dir + "/agent-3/permissions.p7s"),
            0);
  EXPECT_EQ(ErrorOf(dir, "agent-3"),
            "DDS Security: " + dir +
                "/agent-3/permissions.p7s: grants subject 'CN=agent-1,O=haul-t', but " + dir +
                "/agent-3/cert.pem is 'CN=agent-3,O=haul-t' (permissions of another role?)");
}

TEST_F(DdsSecurity, OneCaForIdentitiesAndPermissionsIsRefused) {
  const std::string dir = Copy("one_ca");
  ASSERT_EQ(Shell("cp " + dir + "/identity_ca.cert.pem " + dir + "/permissions_ca.cert.pem"), 0);
  EXPECT_EQ(ErrorOf(dir, "agent-3"),
            "DDS Security: " + dir + "/permissions_ca.cert.pem: the same CA as " + dir +
                "/identity_ca.cert.pem: with one CA, Fast DDS 2.9.1 accepts permissions that any "
                "participant signs for itself (CVE-2023-24010); use two CAs (haul-security init "
                "makes them)");
}

// The folder is made for one domain; a team file on another is told so, file named.
TEST_F(DdsSecurity, FilesOfAnotherDomainAreNamed) {
  const SecurityFiles f = SecurityFilesFor(g_root + "/good", "agent-3");
  const Grant g = CheckSecurityFiles(f, std::time(nullptr));
  EXPECT_TRUE(DomainsCover(g.domains, 5));
  EXPECT_TRUE(DomainsCover(g.governance_domains, 5));
  EXPECT_FALSE(DomainsCover(g.domains, 6));
  EXPECT_NO_THROW(CheckDomain(f, g, 5));
  try {
    CheckDomain(f, g, 7);
    FAIL() << "expected an error";
  } catch (const DdsError& e) {
    EXPECT_EQ(std::string(e.what()),
              "DDS Security: " + f.governance +
                  ": has rules for domain 5, not 7 (make it for this domain: haul-security ... "
                  "--domain 7)");
  }
  Grant ranged = g;
  ranged.governance_domains = {{0, 10}};
  try {
    CheckDomain(f, ranged, 7);
    FAIL() << "expected an error";
  } catch (const DdsError& e) {
    EXPECT_EQ(std::string(e.what()), "DDS Security: " + f.permissions +
                                         ": grants domain 5, not 7 (make it for this domain: "
                                         "haul-security ... --domain 7)");
  }
}

// The Participant runs the checks before Fast DDS sees the files; good files make a secure
// participant.
TEST_F(DdsSecurity, TheParticipantChecksTheFilesFirst) {
  ParticipantOptions o;
  o.profiles_file = HAUL_DDS_PROFILES_FILE;
  o.domain_id = 5;
  o.security = {true, Copy("participant_one_ca"), "agent-3"};
  ASSERT_EQ(Shell("cp " + o.security.dir + "/identity_ca.cert.pem " + o.security.dir +
                  "/permissions_ca.cert.pem"),
            0);
  try {
    Participant p(o);
    FAIL() << "expected an error";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("CVE-2023-24010"), std::string::npos) << e.what();
  }
  o.security.dir = g_root + "/good";
  o.domain_id = 6;
  EXPECT_THROW(Participant{o}, DdsError) << "the folder is made for domain 5";
  o.domain_id = 5;
  Participant p(o);
  EXPECT_TRUE(p.security().enabled);
  EXPECT_EQ(p.security().role, "agent-3");
}

}  // namespace
}  // namespace haul::dds
