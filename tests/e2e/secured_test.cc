// The end-to-end scenarios with DDS Security on: a deployment made by
// deploy/security/make-deployment.sh (tests/security/secured_deployment.h), the server, the
// simulator and each agent under its own identity, the client as "alice". The same outcomes as
// the plain tests in e2e_test.cc. DDS domains 146 and 147 (tests/security uses 140..145).

#include <gtest/gtest.h>

#include "force_sensing_expect.h"
#include "secured_deployment.h"

using namespace kvp;
using test::security::Credentials;
using test::security::SecuredDeployment;

namespace {

const Credentials& credentials() {
  static const Credentials c = Credentials::make(
      "--client alice --agent robotino1:base --agent robotino1:arm --agent lwr1:arm "
      "--agent lwr1:force");
  return c;
}

struct RemoveCredentials : ::testing::Environment {
  void TearDown() override { credentials().remove(); }
};
[[maybe_unused]] const auto* const kRemove =
    ::testing::AddGlobalTestEnvironment(new RemoveCredentials);

}  // namespace

TEST(EndToEndSecured, MobileManipulationSucceeds) {
  ASSERT_TRUE(credentials().ok) << credentials().make_output;
  SecuredDeployment d(146, credentials(), "mobile_manipulation", "robotino1", {"base", "arm"});
  ASSERT_TRUE(d.ready());
  auto outcome = d.run(d.request("mm", "mobile_manipulation", "stacking-03.kvp", "robotino1"));
  ASSERT_TRUE(outcome && outcome->succeeded())
      << (outcome ? outcome->reason : outcome.error().message);
  ASSERT_TRUE(outcome->plan);
  int pickups = 0;
  for (const auto& n : outcome->plan->nodes) pickups += n.action == "pickUp";
  EXPECT_EQ(pickups, 5);
  EXPECT_FLOAT_EQ(outcome->status.progress, 1.0f);
}

TEST(EndToEndSecured, ForceSensingTakesTheBranchesTheTruthSelects) {
  ASSERT_TRUE(credentials().ok) << credentials().make_output;
  SecuredDeployment d(147, credentials());
  ASSERT_TRUE(d.ready());
  test::expect_truthful_force_sensing(d.run("fs"));
}
