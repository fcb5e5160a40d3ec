// kvp-plan: plans from files and prints the plan.
//
//   kvp-plan DOMAIN PROBLEM [--format text|json|dot] [--time-limit S] [--memory-limit MB]
//            [--stats] [--validate] [--explain] [--geometry] [--world WORLD.yaml]
//            [--robot URDF] [--gltf OUT.glb]
//
// DOMAIN/PROBLEM in the KVP language (deploy/domains/) or contingent PDDL (CLG dialect: a .pddl
// file or one starting with "(define"). KVP externs are answered by the problem's `oracle:`
// rules, or with --geometry / --world by the geometric oracle of the stacking world
// (server/core/geometric_oracle.h): IK, collision, viewing cones and swept-checked arm
// motions for the robot model (--robot, default deploy/models/katana_robotino.urdf), on the
// generated layout or on the location poses of a world file (a scenario file's `locations:`).
// The text form then lists each step's motion; --gltf writes the scene and the plan's swept
// volumes. Exit status: 0 solved (and valid when checked), 1 no plan, 2 bad input; for PDDL
// (knowledge/pddl/README.md, "kvp-plan on PDDL"): 0 solved, 1 proven unsolvable, 2 bad input,
// 3 no plan found (incomplete translation, or a time/memory/node limit), 4 rejected or
// invalid plan.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include "knowledge/compile.h"
#include "knowledge/parser.h"
#include "knowledge/pddl/solve.h"
#include "knowledge/pddl/watchdog.h"
#include "knowledge/planner.h"
#include "knowledge/validator.h"
#include "kvp/version.h"
#include "server/core/geometric_oracle.h"
#include "server/core/motion_payload.h"
#include "server/core/plan_export.h"
#include "server/core/swept_export.h"
#include "server/shell/world_file.h"
#include "server/tools/plan_documents.h"
#include "server/tools/process_age.h"
#include "server/tools/world_robot.h"

namespace k = kvp::knowledge;
namespace core = kvp::server::core;

namespace {

// The shipped robot model: beside an installed binary (PREFIX/bin/kvp-plan ->
// PREFIX/share/kvp/models, deploy/cmake/install.cmake), else in the source tree it was built from.
std::string default_robot() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed =
        exe.parent_path().parent_path() / "share" / "kvp" / "models" / "katana_robotino.urdf";
    if (std::filesystem::exists(installed, ec)) return installed.string();
  }
  return std::string(KVP_MODELS_DIR) + "/katana_robotino.urdf";
}

struct Options {
  std::string domain, problem, format = "text";
  double time_limit = 60;
  std::size_t memory_limit_mb = 4096;  // PDDL only
  bool stats = false, validate = false, geometry = false, explain = false;
  std::string world, robot = default_robot(), gltf;
};

// --format json: one kvp-plan-1 document (idl/schema/kvp-plan-1.schema.json) on stdout.
void print_document(const kvp::schema::PlanDocument& doc) {
  fmt::print("{}\n", kvp::schema::to_json(doc).dump(2));
}

// PDDL exit statuses (knowledge/pddl/README.md).
constexpr int kPddlSolved = 0, kPddlUnsolvable = 1, kPddlBadInput = 2, kPddlNoPlanFound = 3,
              kPddlRejected = 4;

int pddl_exit_code(kvp::pddl::PddlStatus s) {
  using S = kvp::pddl::PddlStatus;
  switch (s) {
    case S::kSolved:
      return kPddlSolved;
    case S::kUnsolvable:
      return kPddlUnsolvable;
    case S::kNoPlanFound:
    case S::kLimit:
      return kPddlNoPlanFound;
    case S::kRejected:
    case S::kInvalidPlan:
      break;
  }
  return kPddlRejected;
}

int bad_input(const Options& o, const std::string& message) {
  std::fprintf(stderr, "%s\n", message.c_str());
  if (o.format == "json")
    print_document(kvp::server::tools::input_error_document("", 0, 0, message, message));
  return 2;
}

// An input error with its position (file:line:column).
int bad_input(const Options& o, const k::Error& e) {
  std::fprintf(stderr, "%s\n", e.to_string().c_str());
  if (o.format == "json") {
    print_document(kvp::server::tools::input_error_document(e.file, e.line, e.column, e.message,
                                                            e.to_string()));
  }
  return 2;
}

// PDDL input errors: the same one-line diagnostic on stderr, and in JSON the documented
// "input-error" status with the located error.
int pddl_bad_input(const Options& o, const kvp::pddl::Error& e) {
  std::fprintf(stderr, "%s\n", e.to_string().c_str());
  if (o.format == "json") {
    auto doc = kvp::server::tools::input_error_document(e.file, e.where.line, e.where.column,
                                                        e.message, e.to_string());
    doc.details = {{"pddl_status", "input-error"}};
    print_document(doc);
  }
  return kPddlBadInput;
}

// PDDL: the front end's one call (knowledge/pddl/solve.h) does plan and validation.
int plan_pddl(const Options& o) {
  kvp::pddl::PddlSolveOptions opt;
  opt.time_limit_s = o.time_limit;
  opt.elapsed_before_s = kvp::server::tools::process_age_s();  // from the command's start
  opt.memory_limit_mb = o.memory_limit_mb;
  // A limit reached while solve_pddl cannot return promptly (a phase that cannot be
  // interrupted, such as a huge grounding, or the planner releasing millions of states): report
  // it and exit rather than overshoot. Runs on the watchdog thread while solve_pddl is busy, so
  // nothing else prints concurrently (the main thread prints only after solve_pddl returned,
  // which joins this thread first).
  opt.on_unresponsive = [&o](const std::string& reason, std::size_t peak_rss_bytes) {
    const std::string why = "no plan found (" + reason + "; stopped by the watchdog)";
    if (o.format == "json") {
      kvp::schema::PlanDocument doc;
      doc.producer = "kvp-plan";
      doc.plan.status = kvp::msg::PlanStatus::kLimit;
      doc.plan.reason = why;
      doc.details = {{"pddl_status", "limit"}, {"stats", {{"peak_rss_bytes", peak_rss_bytes}}}};
      print_document(doc);
    } else {
      fmt::print(stderr, "limit: {}\n", why);
    }
    std::fflush(stdout);
    std::fflush(stderr);
    std::_Exit(kPddlNoPlanFound);
  };
  auto s = kvp::pddl::solve_pddl(o.domain, o.problem, opt);
  if (!s) return pddl_bad_input(o, s.error());
  const bool solved = s->status == kvp::pddl::PddlStatus::kSolved;
  if (o.format == "json") {
    print_document(kvp::server::tools::pddl_document(*s));
  } else if (o.format == "dot" && solved) {
    fmt::print("{}", kvp::pddl::to_dot(*s));
  } else if (solved) {
    // One line per node, indented by depth; shared sub-plans are printed once and referred to.
    std::vector<int> printed(s->plan.nodes.size(), 0);
    std::function<void(int, int)> print = [&](int n, int depth) {
      const std::string pad(2 * depth, ' ');
      if (n < 0) return;
      if (printed[n] && s->plan.nodes[n].kind != kvp::pddl::PlanNode::Kind::kGoal) {
        fmt::print("{}(see {})\n", pad, s->plan.nodes[n].label());
        return;
      }
      printed[n] = 1;
      const auto& node = s->plan.nodes[n];
      if (node.kind == kvp::pddl::PlanNode::Kind::kObserve) {
        fmt::print("{}if {} is true:\n", pad, node.label());
        print(node.if_true, depth + 1);
        fmt::print("{}if {} is false:\n", pad, node.label());
        print(node.if_false, depth + 1);
      } else if (node.kind == kvp::pddl::PlanNode::Kind::kAction) {
        fmt::print("{}{}\n", pad, node.label());
        print(node.next, depth);
      } else {
        fmt::print("{}goal\n", pad);
      }
    };
    print(s->plan.root, 0);
  } else {
    std::fprintf(stderr, "%s: %s\n", std::string(kvp::pddl::to_string(s->status)).c_str(),
                 s->reason.c_str());
  }
  if (o.stats && o.format != "json") {
    std::fprintf(stderr,
                 "status %s, total %.3f s (plan %.3f s, validate %.3f s), expanded %ld, plan "
                 "nodes %zu, branch points %zu, depth %d, ground actions %zu, peak resident "
                 "memory %zu bytes\n",
                 std::string(kvp::pddl::to_string(s->status)).c_str(), s->times.total_s,
                 s->times.plan_s, s->times.validate_s, s->expanded, s->size.nodes,
                 s->size.branch_points, s->size.depth, s->task.actions, s->peak_rss_bytes);
  }
  return pddl_exit_code(s->status);
}

// The motions of a plan's steps, in node order: for the text form and --gltf.
std::vector<std::pair<std::string, core::MotionPayload>> motions_of(const k::Task& task,
                                                                    const k::PlanTree& plan) {
  std::vector<std::pair<std::string, core::MotionPayload>> out;
  for (const auto& n : plan.nodes()) {
    if (n.kind != k::PlanNode::Kind::kStep) continue;
    for (const auto& payload : n.payloads) {
      if (!core::is_motion_payload(payload)) continue;
      auto m = core::decode_motion(payload);
      if (m) out.emplace_back(task.action_name(n.action), std::move(*m));
    }
  }
  return out;
}

std::string summary(const core::MotionPayload& m) {
  std::string s = fmt::format("base to ({:.3f}, {:.3f}, {:.3f} rad)", m.base_goal.x, m.base_goal.y,
                              m.base_goal.yaw);
  if (!m.arm.empty()) {
    s += fmt::format(", arm {} joints, {} points, {:.2f} s", m.joint_names.size(), m.arm.size(),
                     m.arm.back().t);
  }
  return s;
}

// --explain: every item of the failure explanation, one list per line.
std::string explanation_text(const k::FailureExplanation& e) {
  auto line = [](const char* what, const std::vector<std::string>& v) {
    std::string s = fmt::format("  {}:", what);
    if (v.empty()) s += " none";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : " ") + v[i];
    return s + "\n";
  };
  std::string out = "explanation:\n";
  out += e.search_complete ? "  search: complete (every reachable knowledge state was searched)\n"
                           : "  search: incomplete (stopped by a limit)\n";
  out += line("goals no relaxed plan reaches", e.unreachable_goals);
  out += line("initial knowledge that would make them reachable", e.missing);
  out += line("goals blocked by extern checks that never held", e.blocked_goals);
  out += line("failed extern checks", e.failed_externs);
  return out;
}

nlohmann::json explanation_json(const k::FailureExplanation& e) {
  return {{"search_complete", e.search_complete},
          {"unreachable_goals", e.unreachable_goals},
          {"missing", e.missing},
          {"blocked_goals", e.blocked_goals},
          {"failed_externs", e.failed_externs}};
}

int plan_kvp(const Options& o) {
  auto domain_text = k::read_text_file(o.domain);
  if (!domain_text) return bad_input(o, domain_text.error());
  auto problem_text = k::read_text_file(o.problem);
  if (!problem_text) return bad_input(o, problem_text.error());
  auto domain = k::parse_domain(*domain_text, o.domain);
  if (!domain) return bad_input(o, domain.error());
  auto problem = k::parse_problem(*problem_text, o.problem);
  if (!problem) return bad_input(o, problem.error());
  auto compiled = k::compile(*domain, *problem);
  if (!compiled) return bad_input(o, compiled.error());
  const k::Task& task = compiled->task;

  // The oracle: the problem's rules, or geometry.
  std::unique_ptr<k::ExternOracle> oracle;
  std::shared_ptr<const core::GeometricRobot> robot;
  std::unique_ptr<core::StackingWorld> world;
  core::GeometricOracle* geometric = nullptr;
  if (o.geometry || !o.world.empty()) {
    auto loaded = core::GeometricRobot::load(o.robot);
    if (!loaded) return bad_input(o, fmt::format("{}: {}", o.robot, loaded.error()));
    robot = *loaded;
    std::expected<core::StackingWorld, std::string> made = std::unexpected("");
    if (o.world.empty()) {
      made = core::StackingWorld::create(task, *problem);
    } else {
      auto locations = kvp::server::load_world_locations(o.world);
      if (!locations) return bad_input(o, locations.error());
      made = core::StackingWorld::create(task, *problem, {}, *locations);
    }
    if (!made) return bad_input(o, fmt::format("{}: {}", o.world, made.error()));
    world = std::make_unique<core::StackingWorld>(std::move(*made));
    auto g = std::make_unique<core::GeometricOracle>(robot, *world);
    geometric = g.get();
    oracle = std::move(g);
  } else {
    oracle = std::make_unique<k::SymbolicOracle>(compiled->oracle);
  }

  k::PlannerOptions opt;
  // The limit counts from the command's start (process_age.h), not from here.
  opt.time_limit_s = std::max(1e-3, o.time_limit - kvp::server::tools::process_age_s());
  k::PlanResult r = k::plan(task, *oracle, opt);
  const bool solved = r.status == k::PlanStatus::kSolved;
  std::string validation;
  if (o.validate && solved) {
    k::ValidationResult v = k::validate(task, r.plan, *oracle);
    validation = v.ok ? "valid" : "INVALID: " + v.message;
  }
  const auto motions = solved ? motions_of(task, r.plan)
                              : std::vector<std::pair<std::string, core::MotionPayload>>{};
  int rc = solved ? (validation.rfind("INVALID", 0) == 0 ? 1 : 0)
                  : (r.status == k::PlanStatus::kInvalidInput ? 2 : 1);
  if (solved && !o.gltf.empty()) {
    // Swept volumes named after the steps of the exported plan (revision 1: no replanning here),
    // the robot where the world file's first robot stands (else parked at the origin).
    auto m = core::plan_motions(core::export_plan(task, r.plan, {}), 1);
    std::expected<std::optional<core::RobotPlacement>, std::string> placed = std::nullopt;
    if (!o.world.empty()) placed = kvp::server::tools::load_world_robot(o.world);
    std::expected<void, std::string> written;
    if (!m) {
      written = std::unexpected(m.error());
    } else if (!placed) {
      written = std::unexpected(placed.error());
    } else {
      written = core::write_plan_volumes(*robot, *world, task.initial_state(), *m,
                                         placed->value_or(core::RobotPlacement{}), o.gltf);
    }
    if (!written) {
      std::fprintf(stderr, "%s: %s\n", o.gltf.c_str(), written.error().c_str());
      rc = 2;
    }
  }

  if (o.format == "json") {
    auto doc = kvp::server::tools::kvp_document(task, r);
    if (!validation.empty()) doc.details["validation"] = validation;
    if (o.explain && !solved && r.status != k::PlanStatus::kInvalidInput)
      doc.details["explanation"] = explanation_json(r.explanation);
    print_document(doc);
    return rc;
  }
  if (solved) {
    fmt::print("{}", o.format == "dot" ? k::to_dot(task, r.plan) : k::to_text(task, r.plan));
    if (o.format == "text" && geometric) {
      fmt::print("motions ({}):\n", motions.size());
      for (const auto& [step, motion] : motions) fmt::print("  {}: {}\n", step, summary(motion));
    }
  } else {
    std::fprintf(stderr, "%s: %s\n", std::string(k::to_string(r.status)).c_str(), r.reason.c_str());
    if (o.explain && r.status != k::PlanStatus::kInvalidInput)
      std::fprintf(stderr, "%s", explanation_text(r.explanation).c_str());
  }
  if (!validation.empty()) std::fprintf(stderr, "validation: %s\n", validation.c_str());
  if (o.stats) {
    const auto& s = r.stats;
    std::fprintf(stderr,
                 "status %s, search %.3f s, expanded %ld, generated %ld, evaluated %ld, "
                 "plan steps %ld, branch points %ld, unfolded tree %.0f steps / %.0f leaves, "
                 "goal tiers %d, ground actions %zu, peak memory %zu bytes\n",
                 std::string(k::to_string(r.status)).c_str(), s.search_time_s, s.expanded,
                 s.generated, s.evaluated, s.plan_steps, s.branch_points, s.tree_steps,
                 s.tree_leaves, s.goal_tiers, task.actions().size(), s.peak_memory_bytes);
    if (geometric) {
      const auto& g = geometric->stats();
      std::fprintf(stderr,
                   "geometry: %ld evaluations, IK %ld calls %.3f s, paths %ld calls %.3f s, "
                   "collision checks %ld, %.3f s in all\n",
                   g.evaluations, g.ik_calls, g.ik_time(), g.path_calls, g.path_time(),
                   g.collision_checks, g.total_time);
    }
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kvp-plan: knowledge-level contingent planner (PKS semantics), KVP or PDDL"};
  app.set_version_flag("--version", "kvp-plan " KVP_VERSION);
  Options o;
  app.add_option("DOMAIN", o.domain, "domain file (.kvp or PDDL)")->required();
  app.add_option("PROBLEM", o.problem, "problem file (.kvp or PDDL)")->required();
  app.add_option("--format", o.format, "output format")
      ->check(CLI::IsMember({"text", "json", "dot"}));
  app.add_option("--time-limit", o.time_limit, "time limit in seconds")->check(CLI::PositiveNumber);
  app.add_option("--memory-limit", o.memory_limit_mb,
                 "PDDL: stop when the resident memory exceeds this many MB (default 4096, 0: no "
                 "limit)");
  app.add_flag("--stats", o.stats, "print search statistics (text: on stderr)");
  app.add_flag("--validate", o.validate, "validate the plan over all branches");
  app.add_flag("--explain", o.explain,
               "when no plan is found, say why (search complete or not, goals no relaxed plan "
               "reaches, missing initial knowledge, failing extern checks)");
  app.add_flag("--geometry", o.geometry,
               "answer the externs with the geometric oracle on the generated world layout");
  app.add_option("--world", o.world,
                 "world file (a scenario's locations:): geometry on these location poses");
  app.add_option("--robot", o.robot, "robot model (URDF) for geometry");
  app.add_option("--gltf", o.gltf, "write the scene and the plan's swept volumes (.glb/.gltf)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  const bool pddl = kvp::pddl::looks_like_pddl(o.domain);
  if (pddl && (o.geometry || !o.world.empty() || !o.gltf.empty())) {
    return pddl_bad_input(
        o, kvp::pddl::make_error(
               o.domain, {}, "--geometry, --world and --gltf apply to KVP domains, not to PDDL"));
  }
  if (!o.gltf.empty() && !o.geometry && o.world.empty()) {
    return bad_input(o, "--gltf needs --geometry or --world (the motions come from geometry)");
  }
  // PDDL plans are always validated (solve_pddl), so --validate changes nothing there.
  return pddl ? plan_pddl(o) : plan_kvp(o);
}
