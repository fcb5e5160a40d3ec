// The plan schema (idl/schema/kvp-plan-1.schema.json) and its one writer/reader
// (idl/schema/plan_json.h): seeded random documents round-trip and validate, bad documents are
// refused naming the field, and every kvp-plan output (KVP and PDDL, solved, limit, input
// error) validates. The client's producers (kvp plan/export/status) are validated in
// tests/client/cli_test.cc against a server process.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "idl/schema/plan_json.h"
#include "schema_check.h"

namespace kvp {
namespace {

using nlohmann::json;

// Text that stresses a JSON writer: quotes, backslashes, control characters, UTF-8.
std::string random_text(std::mt19937& rng) {
  static const std::array<std::string, 10> parts = {
      "c1", "source", "\"", "\\", "\n", "\t", "\x01", "\xc3\xa9", "\xe2\x9c\x93", "[f(a)]"};
  std::uniform_int_distribution<int> len(0, 5), pick(0, parts.size() - 1);
  std::string s;
  for (int i = len(rng); i > 0; --i) s += parts[pick(rng)];
  return s;
}

msg::Outcome random_outcome(std::mt19937& rng, bool allow_none) {
  std::uniform_int_distribution<int> kind(allow_none ? 0 : 1, 2);
  msg::Outcome o;
  o.kind = static_cast<msg::OutcomeKind>(kind(rng));
  if (o.kind == msg::OutcomeKind::kBool) o.flag = rng() % 2;
  if (o.kind == msg::OutcomeKind::kValue) o.value = random_text(rng) + "v";
  return o;
}

msg::Time random_time(std::mt19937& rng) {
  return {static_cast<int32_t>(rng() % 2000000000), static_cast<uint32_t>(rng() % 1000000000)};
}

// A well-formed tree: children after parents, the last node a goal.
msg::Plan random_plan(std::mt19937& rng) {
  msg::Plan p;
  p.request_id = "req/" + random_text(rng);
  p.client_id = rng() % 2 ? "" : "client-" + random_text(rng);
  p.revision = 1 + rng() % 5;
  p.status = static_cast<msg::PlanStatus>(rng() % (msg::kPlanStatusMax + 1));
  p.reason = random_text(rng);
  p.planning_time = std::uniform_real_distribution<double>(0, 100)(rng);
  if (rng() % 2) p.stamp = random_time(rng);
  const int n = 1 + rng() % 30;
  for (int i = 0; i < n; ++i) {
    msg::PlanNode node;
    node.step_id = static_cast<uint32_t>(i + 1 + rng() % 3);
    const bool last = i == n - 1;
    const int kind = last ? 1 : static_cast<int>(rng() % 3);
    node.kind = static_cast<msg::NodeKind>(kind);
    std::uniform_int_distribution<int> later(i + 1, n - 1);
    if (node.kind == msg::NodeKind::kAction) {
      node.action = "act" + random_text(rng);
      for (int a = rng() % 4; a > 0; --a) node.arguments.push_back(random_text(rng));
      node.robot_id = rng() % 2 ? "" : "lwr" + std::to_string(rng() % 9);
      node.role = static_cast<msg::Role>(rng() % (msg::kRoleMax + 1));
      if (rng() % 3 == 0) node.sensed = "isSpillable(" + random_text(rng) + ")";
      if (rng() % 4 == 0) {
        node.motion.joints.joint_names = {"j1", "j2"};
        node.motion.joints.points.push_back({0.5, {0.1, -0.2}, {0.0, 1e-9}});
        node.motion.base.push_back({1.25, {1.0, -2.0, 3.14159}});
      }
      node.edges.push_back({{}, static_cast<uint32_t>(later(rng))});
    } else if (node.kind == msg::NodeKind::kBranch) {
      node.sensed = "f(" + random_text(rng) + ")";
      for (int e = 1 + rng() % 3; e > 0; --e) {
        node.edges.push_back({random_outcome(rng, false), static_cast<uint32_t>(later(rng))});
      }
    }
    p.nodes.push_back(std::move(node));
  }
  for (int o = rng() % 3; o > 0; --o) {
    p.world_overrides.push_back(
        {"on(" + random_text(rng) + ", ?)", random_text(rng), random_text(rng)});
  }
  return p;
}

msg::ExecutionStatus random_execution(std::mt19937& rng, const msg::Plan& plan) {
  msg::ExecutionStatus s;
  s.request_id = plan.request_id;
  s.client_id = plan.client_id;
  s.revision = plan.revision;
  s.state = static_cast<msg::RequestState>(rng() % (msg::kRequestStateMax + 1));
  s.reason = random_text(rng);
  s.progress = std::uniform_real_distribution<float>(0, 1)(rng);
  s.stamp = random_time(rng);
  for (const auto& n : plan.nodes) {
    s.nodes.push_back({n.step_id, static_cast<msg::NodeState>(rng() % (msg::kNodeStateMax + 1))});
    if (rng() % 5 == 0) s.active_steps.push_back(n.step_id);
  }
  for (int b = rng() % 4; b > 0; --b) {
    s.branches.push_back({static_cast<uint32_t>(rng() % 20), random_outcome(rng, false),
                          1 + static_cast<uint32_t>(rng() % plan.revision)});
  }
  for (int e = rng() % 5; e > 0; --e) {
    msg::ExecutedStep x;
    x.revision = 1 + rng() % plan.revision;
    x.step_id = rng() % 20;
    x.action = "act" + random_text(rng);
    x.arguments = {random_text(rng)};
    x.robot_id = "lwr1";
    x.role = static_cast<msg::Role>(rng() % (msg::kRoleMax + 1));
    x.start = random_time(rng);
    if (rng() % 2) x.end = random_time(rng);
    x.state = static_cast<msg::NodeState>(1 + rng() % 3);  // active, done, failed
    if (rng() % 2) x.outcome = random_outcome(rng, false);
    s.executed.push_back(std::move(x));
  }
  return s;
}

schema::PlanDocument random_document(std::mt19937& rng) {
  schema::PlanDocument d;
  d.producer = "test " + random_text(rng);
  d.plan = random_plan(rng);
  if (rng() % 2) d.execution = random_execution(rng, d.plan);
  if (rng() % 4 == 0) d.error = schema::InputError{"my.kvp", 11, 12, random_text(rng)};
  if (rng() % 2) d.details = {{"stats", {{"expanded", 12}}}};
  return d;
}

TEST(StepRef, NamesTheRevisionAndParsesBack) {
  EXPECT_EQ(schema::step_ref(2, 3), "r2:3");
  EXPECT_EQ(schema::parse_step_ref("r2:3"), (std::pair<uint32_t, uint32_t>{2, 3}));
  for (const char* bad : {"", "r", "r2", "r2:", "r:3", "2:3", "r2:3x", "rx:3", "r-1:3"}) {
    EXPECT_FALSE(schema::parse_step_ref(bad)) << bad;
  }
}

TEST(PlanJson, RandomDocumentsRoundTrip) {
  for (uint32_t seed = 1; seed <= 300; ++seed) {
    std::mt19937 rng(seed);
    const auto doc = random_document(rng);
    const std::string text = schema::to_json(doc).dump();
    auto back = schema::from_json(json::parse(text));
    ASSERT_TRUE(back) << "seed " << seed << ": " << back.error();
    EXPECT_EQ(back->producer, doc.producer) << seed;
    EXPECT_EQ(back->plan, doc.plan) << "seed " << seed;
    ASSERT_EQ(back->execution.has_value(), doc.execution.has_value()) << seed;
    if (doc.execution) {
      EXPECT_EQ(*back->execution, *doc.execution) << "seed " << seed;
    }
    EXPECT_EQ(back->error, doc.error) << seed;
    EXPECT_EQ(back->details, doc.details) << seed;
  }
}

TEST(PlanJson, RandomDocumentsValidateAgainstTheSchemaFile) {
  std::string lines;
  for (uint32_t seed = 1; seed <= 300; ++seed) {
    std::mt19937 rng(seed);
    lines += schema::to_json(random_document(rng)).dump() + "\n";
  }
  const auto r = test::validate_plan_documents({lines}, true);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("300 documents, 0 errors"), std::string::npos) << r.output;
}

// The validator must be able to fail: documents broken in the ways a hand-written writer breaks
// them are refused, by the schema file and by the reader.
TEST(PlanJson, BrokenDocumentsAreRefusedByTheSchemaAndTheReader) {
  std::mt19937 rng(7);
  schema::PlanDocument doc;
  doc.producer = "test";
  doc.plan = random_plan(rng);
  doc.plan.nodes.resize(2);
  doc.plan.nodes[0] = {};
  doc.plan.nodes[0].kind = msg::NodeKind::kAction;
  doc.plan.nodes[0].step_id = 1;
  doc.plan.nodes[0].action = "grasp";
  doc.plan.nodes[0].edges = {{{}, 1}};
  doc.plan.nodes[1] = {};
  doc.plan.nodes[1].kind = msg::NodeKind::kGoal;
  doc.plan.nodes[1].step_id = 2;
  const json good = schema::to_json(doc);
  ASSERT_TRUE(schema::from_json(good));
  struct Case {
    const char* what;
    std::function<void(json&)> edit;
    const char* reader_says;
    // JSON Schema cannot compare a ref with the document's revision: only the reader can.
    bool schema_can_tell = true;
  };
  const std::vector<Case> cases = {
      {"another schema", [](json& j) { j["schema"] = "kvp-plan-0"; }, "plan.schema"},
      {"a ref of another revision", [](json& j) { j["nodes"][0]["ref"] = "r99:1"; }, ".ref", false},
      {"a ref that is no ref", [](json& j) { j["nodes"][0]["ref"] = "1"; }, ".ref"},
      {"an edge backwards", [](json& j) { j["nodes"][0]["edges"][0]["child"] = 0; }, ".child"},
      {"an unknown kind", [](json& j) { j["nodes"][1]["kind"] = "step"; }, ".kind"},
      {"an unknown role", [](json& j) { j["nodes"][0]["role"] = "wheel"; }, ".role"},
      {"the old 'type'", [](json& j) { j["nodes"][0]["type"] = "step"; }, nullptr},
      {"no status", [](json& j) { j.erase("status"); }, "plan.status"},
      {"a bool outcome without flag",
       [](json& j) {
         j["nodes"][0]["edges"][0]["outcome"] = {{"kind", "bool"}};
       },
       "flag"},
  };
  std::vector<std::string> broken;
  for (const auto& c : cases) {
    json j = good;
    c.edit(j);
    broken.push_back(j.dump());
    if (c.reader_says) {
      auto r = schema::from_json(j);
      ASSERT_FALSE(r) << c.what;
      EXPECT_NE(r.error().find(c.reader_says), std::string::npos) << c.what << ": " << r.error();
    }
  }
  // Each broken document alone: the schema refuses every one.
  for (size_t i = 0; i < broken.size(); ++i) {
    if (!cases[i].schema_can_tell) continue;
    const auto r = test::validate_plan_documents({broken[i]});
    EXPECT_EQ(r.exit_code, 1) << cases[i].what << "\n" << r.output;
  }
  EXPECT_EQ(test::validate_plan_documents({good.dump()}).exit_code, 0);
}

struct Run {
  int exit_code = -1;
  std::string out;
};

Run run_kvp_plan(const std::string& args) {
  Run r;
  const std::string command = std::string(KVP_PLAN_BIN) + " " + args + " 2>/dev/null";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    r.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Every kind of kvp-plan JSON output, KVP and PDDL, is a kvp-plan-1 document.
TEST(Producers, EveryKvpPlanOutputValidates) {
  const std::string d = KVP_DOMAINS_DIR, p = KVP_PDDL_DATA;
  struct Case {
    std::string args;
    int exit_code;
    const char* status;
  };
  const std::vector<Case> cases = {
      {d + "/force_sensing.kvp " + d + "/problems/force-02.kvp --validate", 0, "solved"},
      {d + "/mobile_manipulation.kvp " + d + "/problems/stacking-02.kvp --geometry", 0, "solved"},
      {d + "/mobile_manipulation.kvp " + d + "/problems/stacking-10.kvp --time-limit 0.000001", 1,
       "limit"},
      {d + "/force_sensing.kvp " + d + "/mobile_manipulation.kvp", 2, "invalid"},
      {p + "/bombs_domain.pddl " + p + "/bombs_problem.pddl", 0, "solved"},
      {p + "/bad_arity.pddl " + p + "/bombs_problem.pddl", 2, "invalid"},
  };
  std::vector<std::string> outputs;
  for (const auto& c : cases) {
    const auto r = run_kvp_plan(c.args + " --format json");
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.out;
    auto j = json::parse(r.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << c.args << "\n" << r.out;
    EXPECT_EQ(j.value("status", ""), c.status) << c.args;
    auto doc = schema::from_json(j);
    EXPECT_TRUE(doc) << c.args << ": " << (doc ? "" : doc.error());
    if (doc && std::string(c.status) == "solved") {
      EXPECT_FALSE(doc->plan.nodes.empty()) << c.args;
    }
    if (doc && std::string(c.status) == "invalid") {
      ASSERT_TRUE(doc->error) << c.args;
      EXPECT_GT(doc->error->line, 0) << c.args;
    }
    outputs.push_back(r.out);
  }
  const auto v = test::validate_plan_documents(outputs);
  EXPECT_EQ(v.exit_code, 0) << v.output;
}

}  // namespace
}  // namespace kvp
