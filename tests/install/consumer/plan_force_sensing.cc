// Plans the FORCE SENSING problem force-03 with the installed planning core, no DDS:
//   plan_force_sensing            -> prints the plan, exit 0 when solved
#include <cstdio>
#include <fstream>
#include <sstream>

#include "kvp/version.h"
#include "server/core/planning_core.h"

namespace core = kvp::server::core;

int main() {
  const std::string data = KVP_DATA_DIR;
  core::CoreConfig config;
  core::DomainSpec domain;
  domain.name = "force_sensing";
  domain.file = data + "/domains/force_sensing.kvp";
  domain.roles = {{"grasp", core::Role::kArm},
                  {"lift", core::Role::kForceSensor},
                  {"transferFast", core::Role::kArm},
                  {"transferUpright", core::Role::kArm},
                  {"putDown", core::Role::kArm}};
  config.domains.push_back(domain);
  auto planner = core::PlanningCore::create(config);
  if (!planner) {
    std::fprintf(stderr, "create: %s\n", planner.error().c_str());
    return 2;
  }
  std::ifstream in(data + "/domains/problems/force-03.kvp");
  std::stringstream problem;
  problem << in.rdbuf();
  const core::Plan plan = planner->plan(
      {.request_id = "install-test", .domain = "force_sensing", .problem = problem.str()});
  std::printf("kvp %s: %zu nodes\n%s", KVP_VERSION, plan.nodes.size(), plan.text.c_str());
  if (plan.status != core::Status::kSolved) {
    std::fprintf(stderr, "not solved: %s\n", plan.reason.c_str());
    return 1;
  }
  return 0;
}
