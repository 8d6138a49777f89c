#include "common/security_files.hpp"

#include <gtest/gtest.h>

namespace hfc {
namespace {

TEST(SecurityFiles, SharedFilesInTheDirectoryOwnFilesInTheParticipantsSubdirectory) {
  // Given hfc_credentials' layout for participant agent-3
  const SecurityFiles f = security_files("/creds", "agent-3");
  // Then the CA and governance are the swarm's, the rest agent-3's own
  EXPECT_EQ(f.ca, "/creds/ca.pem");
  EXPECT_EQ(f.governance, "/creds/governance.p7s");
  EXPECT_EQ(f.cert, "/creds/agent-3/cert.pem");
  EXPECT_EQ(f.key, "/creds/agent-3/key.pem");
  EXPECT_EQ(f.permissions, "/creds/agent-3/permissions.p7s");
  // And all() lists those five, in that order
  const auto all = f.all();
  ASSERT_EQ(all.size(), 5u);
  EXPECT_EQ(*all[0], f.ca);
  EXPECT_EQ(*all[4], f.permissions);
}

TEST(SecurityFiles, ATrailingSlashOrARelativeDirectoryChangesNothingElse) {
  EXPECT_EQ(security_files("/creds/", "plant").cert, "/creds/plant/cert.pem");
  EXPECT_EQ(security_files("run/creds", "monitor").ca, "run/creds/ca.pem");
  EXPECT_EQ(security_files("run/creds", "monitor").key, "run/creds/monitor/key.pem");
}

TEST(SecurityFiles, TheEnvironmentOverridesTheScenarioUnlessEmpty) {
  EXPECT_STREQ(kSecurityEnv, "HFC_DDS_SECURITY");
  EXPECT_EQ(security_dir("/env/creds", "cfg/creds"), "/env/creds");
  EXPECT_EQ(security_dir("", "cfg/creds"), "cfg/creds");  // set but empty: as unset
  EXPECT_EQ(security_dir(nullptr, "cfg/creds"), "cfg/creds");
  EXPECT_EQ(security_dir(nullptr, ""), "");  // no DDS Security
}

}  // namespace
}  // namespace hfc
