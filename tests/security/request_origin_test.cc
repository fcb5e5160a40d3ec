// RequestOrigins without DDS: reading the identities file of make-deployment.sh, the plain and
// secured rules for cancels whose writer or request origin is unknown, and the subject lookup.

#include "server/shell/request_origin.h"

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

using namespace kvp;

namespace {

struct EnvFile {
  std::string path;
  explicit EnvFile(const std::string& text) {
    path =
        (std::filesystem::temp_directory_path() / ("kvp-ids-" + std::to_string(getpid()))).string();
    std::ofstream(path) << text;
    setenv("KVP_SECURITY_IDENTITIES", path.c_str(), 1);
  }
  ~EnvFile() {
    unsetenv("KVP_SECURITY_IDENTITIES");
    std::filesystem::remove(path);
  }
};

msg::Cancel cancel_of(const std::string& id) {
  msg::Cancel c;
  c.request_id = id;
  return c;
}

}  // namespace

TEST(RequestOrigins, WithoutAnIdentitiesFileCancelsAreHonouredAsBefore) {
  unsetenv("KVP_SECURITY_IDENTITIES");
  auto origins = server::RequestOrigins::from_environment();
  ASSERT_TRUE(origins);
  EXPECT_FALSE(origins->secured());
  EXPECT_TRUE(origins->allow_cancel(cancel_of("anyone/1"), 0, 0));
}

TEST(RequestOrigins, SecuredRefusesACancelWhoseOriginIsUnknown) {
  EnvFile f(
      "a548c4ac9190 client-alice client CN=client-alice,O=KVP deployment 44acc4cf\n"
      "ebb6ae2f0958 client-bob client CN=client-bob,O=KVP deployment 44acc4cf\n");
  auto origins = server::RequestOrigins::from_environment();
  ASSERT_TRUE(origins);
  EXPECT_TRUE(origins->secured());
  // No request seen, no writer known (publication handle 0): refused.
  EXPECT_FALSE(origins->allow_cancel(cancel_of("alice/1"), 0, 0));
  // A request whose writer cannot be looked up is not bound, so its cancel is refused too.
  msg::PlanRequest r;
  r.request_id = "alice/1";
  origins->on_request(r, 0, 0);
  EXPECT_FALSE(origins->allow_cancel(cancel_of("alice/1"), 0, 0));
}

TEST(RequestOrigins, NamesAWriterBySubjectFromItsGuidPrefix) {
  server::RequestOrigins origins(server::RequestOrigins::Subjects{
      {"a548c4ac9190", "CN=client-alice,O=KVP deployment 44acc4cf"}});
  dds::ParticipantGuid alice;
  const uint8_t prefix[] = {0xa5, 0x48, 0xc4, 0xac, 0x91, 0x90};
  std::copy(std::begin(prefix), std::end(prefix), alice.bytes.begin());
  EXPECT_EQ(alice.identity_prefix(), "a548c4ac9190");
  EXPECT_EQ(origins.describe(alice),
            "\"CN=client-alice,O=KVP deployment 44acc4cf\" (participant " + alice.hex() + ")");
  dds::ParticipantGuid stranger;
  stranger.bytes[0] = 0x80;
  EXPECT_EQ(origins.describe(stranger), "participant " + stranger.hex());
  EXPECT_EQ(origins.describe(std::nullopt), "an unknown writer");
}

TEST(RequestOrigins, AnUnreadableOrEmptyIdentitiesFileFailsInsteadOfRunningUnsecured) {
  {
    EnvFile f("garbage\n");
    EXPECT_FALSE(server::RequestOrigins::from_environment());
  }
  setenv("KVP_SECURITY_IDENTITIES", "/nonexistent/identities.txt", 1);
  EXPECT_FALSE(server::RequestOrigins::from_environment());
  unsetenv("KVP_SECURITY_IDENTITIES");
}
