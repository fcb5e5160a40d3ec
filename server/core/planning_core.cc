#include "server/core/planning_core.h"

#include <algorithm>
#include <chrono>
#include <list>
#include <mutex>

#include <fmt/format.h>

#include "knowledge/compile.h"
#include "knowledge/parser.h"
#include "knowledge/planner.h"
#include "knowledge/semantics.h"
#include "knowledge/validator.h"
#include "server/core/plan_export.h"

namespace kvp::server::core {

namespace k = kvp::knowledge;

std::expected<Role, std::string> parse_role(const std::string& name) {
  if (name == "base") return Role::kBase;
  if (name == "arm") return Role::kArm;
  if (name == "force" || name == "force_sensor") return Role::kForceSensor;
  return std::unexpected(fmt::format("unknown role '{}' (base, arm, force)", name));
}

namespace {
struct LoadedProblem {
  k::ast::Problem problem;
  std::unique_ptr<k::CompiledProblem> compiled;  // heap: the task is referred to by address
};
}  // namespace

struct PlanningCore::Impl {
  struct LoadedDomain {
    DomainSpec spec;
    k::ast::Domain ast;
    std::optional<k::ast::Problem> standing;  ///< spec.standing_problem, parsed at create()
  };
  CoreConfig config;
  std::map<std::string, LoadedDomain> domains;

  // The world check runs before every step of an executing request, with the same problem
  // each time: compiling it dominated (28 ms of 29 for stacking-20, world_check_bench), so the
  // last few requests' compiled problems are kept. Shared, immutable; guarded by the mutex.
  static constexpr size_t kCompiledKept = 16;
  std::mutex compiled_mutex;
  std::list<std::pair<std::string, std::shared_ptr<const LoadedProblem>>> compiled;  // MRU first
};

PlanningCore::PlanningCore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PlanningCore::PlanningCore(PlanningCore&&) noexcept = default;
PlanningCore& PlanningCore::operator=(PlanningCore&&) noexcept = default;
PlanningCore::~PlanningCore() = default;

std::expected<PlanningCore, std::string> PlanningCore::create(const CoreConfig& config) {
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  for (const auto& spec : config.domains) {
    auto text = k::read_text_file(spec.file);
    if (!text) return std::unexpected(text.error().to_string());
    auto ast = k::parse_domain(*text, spec.file);
    if (!ast) return std::unexpected(ast.error().to_string());
    if (auto ok = k::check_domain(*ast); !ok) return std::unexpected(ok.error().to_string());
    for (const auto& action : ast->actions) {
      if (!spec.roles.contains(action.name)) {
        return std::unexpected(fmt::format("domain '{}' ({}): action '{}' has no agent role",
                                           spec.name, spec.file, action.name));
      }
    }
    std::optional<k::ast::Problem> standing;
    if (!spec.standing_problem.empty()) {
      auto parsed = k::parse_problem(spec.standing_problem, spec.standing_problem_file);
      if (!parsed) return std::unexpected(parsed.error().to_string());
      if (auto ok = k::compile(*ast, *parsed); !ok) {
        return std::unexpected(ok.error().to_string());
      }
      standing = std::move(*parsed);
    }
    impl->domains[spec.name] = {spec, std::move(*ast), std::move(standing)};
  }
  return PlanningCore(std::move(impl));
}

bool PlanningCore::has_domain(const std::string& name) const {
  return impl_->domains.contains(name);
}

const DomainSpec* PlanningCore::domain(const std::string& name) const {
  auto it = impl_->domains.find(name);
  return it == impl_->domains.end() ? nullptr : &it->second.spec;
}

std::vector<std::string> PlanningCore::domain_names() const {
  std::vector<std::string> out;
  for (const auto& [name, d] : impl_->domains) out.push_back(name);
  return out;
}

namespace {

Plan invalid(std::string reason) {
  Plan p;
  p.status = Status::kInvalid;
  p.reason = std::move(reason);
  return p;
}

// The ground action a history step names: same schema and arguments, where an argument of the
// ground action may be a run-time variable (its value is the one the step ran with).
std::optional<k::ActionId> find_action(const k::Task& task, const ExecutedStep& step) {
  for (k::ActionId a = 0; a < static_cast<k::ActionId>(task.actions().size()); ++a) {
    const auto& ga = task.actions()[a];
    if (ga.name != step.action || ga.args.size() != step.arguments.size()) continue;
    bool match = true;
    for (size_t i = 0; i < ga.args.size() && match; ++i) {
      const auto& obj = task.objects()[ga.args[i]];
      match = obj.runtime_of.has_value() || obj.name == step.arguments[i];
    }
    if (match) return a;
  }
  return std::nullopt;
}

// The knowledge after the executed steps: each action applied, each sensing outcome known.
std::expected<k::KnowledgeState, std::string> replay(const k::Task& task,
                                                     const std::vector<ExecutedStep>& history,
                                                     k::ExternCache& cache) {
  k::KnowledgeState s = task.initial_state();
  for (size_t i = 0; i < history.size(); ++i) {
    const auto& step = history[i];
    auto a = find_action(task, step);
    if (!a)
      return std::unexpected(
          fmt::format("executed step {} {} is not an action of the problem", i, step.action));
    s = k::apply(task, *a, s, &cache);
    for (const auto& e : task.actions()[*a].effects) {
      if (e.kind == k::EffectKind::kAddKw && step.outcome.kind == OutcomeKind::kBool &&
          k::can_branch(s, e.id)) {
        auto b = k::branch(task, s, e.id, step.outcome.flag);
        if (!b) {
          return std::unexpected(fmt::format("the sensed value of {} contradicts the knowledge",
                                             task.atom_name(e.id)));
        }
        s = std::move(*b);
      }
      if (e.kind == k::EffectKind::kAddKv && step.outcome.kind == OutcomeKind::kValue) {
        for (k::ObjectId o = 0; o < static_cast<k::ObjectId>(task.objects().size()); ++o) {
          if (task.objects()[o].name == step.outcome.value) s.set_value(e.id, o);
        }
      }
    }
  }
  return s;
}

// A goal-only request: the standing problem with the request's goal. The goal is parsed as the
// goal section of a one-line problem header (goal_position maps its errors back to the goal).
std::expected<k::ast::Problem, k::Error> standing_problem(
    const DomainSpec& spec, const std::optional<k::ast::Problem>& parsed, const Request& request) {
  const std::string goal_file = fmt::format("request:{}:goal", request.request_id);
  if (!parsed) {
    return std::unexpected(
        k::Error{goal_file, 0, 0,
                 fmt::format("domain '{}' has no standing problem: send a problem, not only a goal",
                             spec.name)});
  }
  if (request.goal.empty()) {
    return std::unexpected(k::Error{goal_file, 0, 0, "the request has neither problem nor goal"});
  }
  auto goal = k::parse_problem(
      fmt::format("problem goal for {} goal:\n{}", parsed->domain_name, request.goal), goal_file);
  if (!goal) return std::unexpected(goal.error());
  k::ast::Problem standing = *parsed;
  standing.goal = std::move(goal->goal);
  // The standing problem compiled at create(), so what fails now is the goal's: its errors name
  // the request's goal, never the server's file (a client must not learn server paths).
  standing.file = goal_file;
  return standing;
}

// A goal is parsed below a one-line header: its line L is line L+1 of what was parsed. The
// error then says request:ID:goal:L:C, L and C in the goal text as sent.
k::Error goal_position(k::Error e, const std::string& goal_file) {
  if (e.file == goal_file && e.line > 1) e.line -= 1;
  return e;
}

// The request's problem (its text, or the standing problem with its goal), compiled.
std::expected<LoadedProblem, std::string> load_problem(
    const DomainSpec& spec, const k::ast::Domain& domain,
    const std::optional<k::ast::Problem>& standing, const Request& request) {
  const std::string file = fmt::format("request:{}", request.request_id);
  const std::string goal_file = fmt::format("request:{}:goal", request.request_id);
  const bool goal_only = request.problem.empty();
  auto problem = goal_only ? standing_problem(spec, standing, request)
                           : k::parse_problem(request.problem, file);
  if (!problem) {
    return std::unexpected(
        (goal_only ? goal_position(problem.error(), goal_file) : problem.error()).to_string());
  }
  auto compiled = k::compile(domain, *problem);
  if (!compiled) {
    return std::unexpected(
        (goal_only ? goal_position(compiled.error(), goal_file) : compiled.error()).to_string());
  }
  return LoadedProblem{std::move(*problem),
                       std::make_unique<k::CompiledProblem>(std::move(*compiled))};
}

}  // namespace

std::optional<std::string> PlanningCore::contradiction(const Request& request) const {
  auto it = impl_->domains.find(request.domain);
  if (it == impl_->domains.end() || !it->second.spec.uses_world() || request.seen.empty()) {
    return std::nullopt;
  }
  const auto& d = it->second;
  // The request id is part of the key because compiled problems name their source
  // ("request:ID"); the texts because a request id may be reused for another problem.
  const std::string key = fmt::format("{}\n{}\n{}\n{}", request.domain, request.request_id,
                                      request.problem, request.goal);
  std::shared_ptr<const LoadedProblem> loaded;
  {
    std::lock_guard lock(impl_->compiled_mutex);
    auto& kept = impl_->compiled;
    auto hit =
        std::find_if(kept.begin(), kept.end(), [&](const auto& e) { return e.first == key; });
    if (hit != kept.end()) {
      kept.splice(kept.begin(), kept, hit);
      loaded = hit->second;
    }
  }
  if (!loaded) {
    auto made = load_problem(d.spec, d.ast, d.standing, request);
    if (!made) return std::nullopt;  // plan() reports bad requests; nothing to compare here
    loaded = std::make_shared<const LoadedProblem>(std::move(*made));
    std::lock_guard lock(impl_->compiled_mutex);
    impl_->compiled.emplace_front(key, loaded);
    if (impl_->compiled.size() > Impl::kCompiledKept) impl_->compiled.pop_back();
  }
  const k::Task& task = loaded->compiled->task;
  k::SymbolicOracle oracle(loaded->compiled->oracle);
  k::ExternCache cache(task, oracle);
  auto s = replay(task, request.history, cache);
  if (!s) return std::nullopt;
  const auto& spec = it->second.spec;
  auto changes = apply_world(task, {spec.object_at, spec.held, spec.hand_empty, request.robot_id},
                             request.seen, *s);
  if (changes.empty()) return std::nullopt;
  std::string out;
  for (const auto& c : changes) out += (out.empty() ? "" : "; ") + c.text;
  return out;
}

Plan PlanningCore::plan(const Request& request) const {
  const auto started = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  auto it = impl_->domains.find(request.domain);
  if (it == impl_->domains.end()) {
    return invalid(fmt::format("unknown domain '{}'", request.domain));
  }
  const auto& domain = it->second;
  auto loaded = load_problem(domain.spec, domain.ast, domain.standing, request);
  if (!loaded) return invalid(loaded.error());
  auto& [problem, compiled] = *loaded;
  const k::Task& task = compiled->task;

  std::unique_ptr<k::ExternOracle> owned_oracle;
  if (domain.spec.oracle) {
    auto made = domain.spec.oracle(task, problem);
    if (!made) return invalid(fmt::format("the world of the problem: {}", made.error()));
    owned_oracle = std::move(*made);
  } else {
    owned_oracle = std::make_unique<k::SymbolicOracle>(compiled->oracle);
  }
  k::ExternOracle& oracle = *owned_oracle;
  std::optional<k::KnowledgeState> start;
  if (!request.history.empty()) {
    k::ExternCache replay_cache(task, oracle);
    auto s = replay(task, request.history, replay_cache);
    if (!s) return invalid("cannot replan: " + s.error());
    start = std::move(*s);
  }
  std::vector<WorldOverride> corrections;
  if (domain.spec.uses_world() && !request.seen.empty()) {
    k::KnowledgeState s = start ? *start : task.initial_state();
    const auto& spec = domain.spec;
    corrections = apply_world(task, {spec.object_at, spec.held, spec.hand_empty, request.robot_id},
                              request.seen, s);
    if (!corrections.empty()) start = std::move(s);
  }

  k::PlannerOptions options;
  options.time_limit_s =
      request.time_limit > 0 ? request.time_limit : impl_->config.default_time_limit;
  options.node_limit = impl_->config.node_limit;
  options.cancel = request.cancel;
  options.start = start ? &*start : nullptr;
  k::PlanResult result = k::plan(task, oracle, options);

  Plan out;
  out.world_corrections = std::move(corrections);
  out.expanded = result.stats.expanded;
  out.reason = result.reason;
  switch (result.status) {
    case k::PlanStatus::kSolved:
      out.status = Status::kSolved;
      break;
    case k::PlanStatus::kUnsolvable:
      out.status = Status::kUnsolvable;
      break;
    case k::PlanStatus::kLimitReached:
      out.status =
          request.cancel != nullptr && request.cancel->load() ? Status::kCanceled : Status::kLimit;
      break;
    case k::PlanStatus::kInvalidInput:
      out.status = Status::kInvalid;
      break;
  }
  if (out.status == Status::kSolved) {
    if (impl_->config.validate) {
      k::ValidatorOptions vopt;
      vopt.start = options.start;
      auto v = k::validate(task, result.plan, oracle, vopt);
      if (!v.ok) {
        // A planner bug must not reach a robot: report it instead of executing.
        out.status = Status::kInvalid;
        out.reason = "internal error: the plan failed validation: " + v.message;
        out.planning_time = seconds();
        return out;
      }
    }
    out.nodes = export_plan(task, result.plan, domain.spec.roles);
    out.text = k::to_text(task, result.plan);
    out.dot = k::to_dot(task, result.plan);
  }
  out.planning_time = seconds();
  return out;
}

}  // namespace kvp::server::core
