#pragma once
// Helpers of the client's integration tests: the FAKE server process (fake_server.cc, a stand-in
// for server/ in these tests only) and a Client on a test's own domain.

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "client/client.h"
#include "process.h"

namespace kvp::client::testing {

using namespace std::chrono_literals;

/// Starts the fake server on `domain`, one execution step every `step_ms`.
inline std::optional<kvp::test::ChildProcess> start_fake_server(uint32_t domain, int step_ms = 50,
                                                                const std::string& config = "") {
  std::vector<std::string> argv = {KVP_FAKE_SERVER,         std::to_string(domain), "--step-ms",
                                   std::to_string(step_ms), "--lifetime-s",         "90"};
  if (!config.empty()) {
    argv.push_back("--dds-config");
    argv.push_back(config);
  }
  auto child = kvp::test::ChildProcess::spawn(argv);
  if (!child || !child->wait_for_line("fake-server ready", 10s)) return std::nullopt;
  return child;
}

inline std::unique_ptr<Client> make_client(uint32_t domain, Timeouts timeouts = {},
                                           const std::string& config = "") {
  ClientOptions options;
  options.domain_id = domain;
  options.dds_config = config;
  options.timeouts = timeouts;
  auto client = Client::create(options);
  if (!client) ADD_FAILURE() << client.error().message;
  return client ? std::move(*client) : nullptr;
}

inline msg::PlanRequest plan_request(const std::string& domain, bool execute,
                                     const std::string& goal = "(poured cup1 bowl)") {
  msg::PlanRequest r;
  r.domain = domain;
  r.goal = goal;
  r.robot_ids = {"robot1"};
  r.options.mode = execute ? msg::Mode::kPlanAndExecute : msg::Mode::kPlanOnly;
  return r;
}

}  // namespace kvp::client::testing
